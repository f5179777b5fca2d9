// What a resume refuses before it uses a checkpoint (docs/reliability.md): an experiment
// whose physics differs from the checkpoint's, named pointer by pointer with the flag that
// accepts it; and a results folder that holds another run's results.h5.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace fs = std::filesystem;

namespace {

const char* kDoc = R"({"experiment": "resume_checks",
  "materials": {"sand": {"E": 1e7, "nu": 0.22, "density": 2670, "restitution": 0.5, "mu_s": 0.5}},
  "walls": {"cuboid": {"lo": [0, 0, 0], "hi": [0.008, 0.008, 0.008], "material": "sand"}},
  "gravity": [0, 0, -9.81],
  "dem": {"dt": 2e-6},
  "components": [{"id": "gen", "plugin": "generator/random_loose", "params": {"count": 60, "psd": "uniform_1mm", "seed": 2}},
                 {"id": "hertz", "plugin": "contact/hertz_mindlin", "params": {}},
                 {"id": "macro", "plugin": "sink/macro_stress", "every": {"steps": 50}}],
  "outputs": {"flush_every_steps": 20000},
  "stages": [{"name": "fall", "components": ["gen", "hertz", "macro"], "until": {"steps": 300}},
             {"name": "rest", "components": ["hertz", "macro"], "until": {"steps": 200}}]})";

struct Result {
  int code = -1;
  std::string out;
};

// grainlab run DOC ARGS, stdout and stderr together.
Result grainlab(const fs::path& doc, const std::string& args) {
  const std::string cmd = std::string(GRAINLAB_BINARY_DIR "/bin/grainlab run ") + doc.string() + " -q -j1 " + args + " 2>&1";
  Result r;
  FILE* p = ::popen(cmd.c_str(), "r");
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) r.out.append(buf, n);
  const int st = ::pclose(p);
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  return r;
}

struct Scene {
  fs::path dir, doc, out, mid, end;
  explicit Scene(const std::string& name) {
    dir = fs::temp_directory_path() / ("grainlab_resume_checks_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    doc = dir / "doc.json";
    std::ofstream(doc) << kDoc;
    out = dir / "out";
    const Result r = grainlab(doc, "--out " + out.string() + " --checkpoint-at 120");
    EXPECT_EQ(r.code, 0) << r.out;
    mid = out / "checkpoint_step120.cbor";  // inside stage 'fall'
    end = out / "checkpoint_0_fall.cbor";
  }
  ~Scene() { fs::remove_all(dir); }
  // A resume into a copy of the run's folder (its own results.h5).
  Result resume(const fs::path& ck, const std::string& args, const std::string& folder = "again") {
    const fs::path to = dir / folder;
    fs::remove_all(to);
    fs::create_directories(to);
    fs::copy_file(out / "results.h5", to / "results.h5");
    return grainlab(doc, "--out " + to.string() + " --resume " + ck.string() + " " + args);
  }
};

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace

TEST(ResumeChecks, AChangedPhysicsIsRefusedByNameWithTheFlagThatAcceptsIt) {
  Scene sc("physics");
  Result r = sc.resume(sc.mid, "--set /dem/dt=1e-6");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(has(r.out, "/dem/dt: 2e-06 in the checkpoint, 1e-06 now")) << r.out;
  EXPECT_TRUE(has(r.out, "--allow-changed /dem/dt")) << r.out;
  r = sc.resume(sc.end, "--set /components/1/plugin=contact/linear_spring_dashpot --set /components/1/params/kn=1000");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(has(r.out, "/components/1/plugin: contact/hertz_mindlin in the checkpoint, "
                         "contact/linear_spring_dashpot now")) << r.out;
  EXPECT_TRUE(has(r.out, "--allow-changed /components/1 ")) << r.out;  // the whole component
  r = sc.resume(sc.end, "--set /materials/sand/mu_s=0.3");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(has(r.out, "/materials/sand/mu_s: 0.5 in the checkpoint, 0.3 now")) << r.out;
  r = sc.resume(sc.end, "--set /components/0/params/seed=5");  // the generator made the grains
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(has(r.out, "/components/0/params/seed: 2 in the checkpoint, 5 now")) << r.out;
  // The flags accept a deliberate change, named or any.
  r = sc.resume(sc.mid, "--set /dem/dt=1e-6 --allow-changed /dem/dt");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(has(r.out, "warning: resuming with a changed physics, as allowed: /dem/dt")) << r.out;
  r = sc.resume(sc.mid, "--set /dem/dt=1e-6 --set /materials/sand/mu_s=0.3 --allow-changed /dem");
  EXPECT_EQ(r.code, 2) << r.out;  // /dem allows the dem block, not the materials
  EXPECT_TRUE(has(r.out, "/materials/sand/mu_s")) << r.out;
  EXPECT_FALSE(has(r.out, "--allow-changed /dem/dt")) << r.out;
  r = sc.resume(sc.mid, "--set /dem/dt=1e-6 --set /materials/sand/mu_s=0.3 --allow-changes");
  EXPECT_EQ(r.code, 0) << r.out;
}

TEST(ResumeChecks, EndConditionsLaterStagesAndSinksNeedNoFlag) {
  Scene sc("deliberate");
  // the current stage's end, a later stage, a sink's interval, the outputs
  const std::string changes = "--set /stages/0/until/steps=400 --set /stages/1/until/steps=50 "
                              "--set /components/2/every/steps=25 --set /outputs/flush_every_steps=100";
  Result r = sc.resume(sc.mid, changes);
  EXPECT_EQ(r.code, 0) << r.out;
  r = sc.resume(sc.end, "--set /stages/1/until/steps=50 --set /components/2/every/steps=25 "
                        "--set /outputs/flush_every_steps=100 --set '/stages/1/components=[\"hertz\"]'");
  EXPECT_EQ(r.code, 0) << r.out;
  // a completed stage's end condition made the state: refused
  r = sc.resume(sc.end, "--set /stages/0/until/steps=400");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(has(r.out, "/stages/0/until/steps: 300 in the checkpoint, 400 now")) << r.out;
}

TEST(ResumeChecks, AFolderHoldingAnotherRunsResultsIsRefused) {
  Scene sc("folder");
  // another run of the same experiment wrote results into the folder: a different run id
  const fs::path other = sc.dir / "other";
  ASSERT_EQ(grainlab(sc.doc, "--out " + other.string()).code, 0);
  const auto rows_before = fs::file_size(other / "results.h5");
  Result r = grainlab(sc.doc, "--out " + other.string() + " --resume " + sc.mid.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(has(r.out, "holds the results of another run")) << r.out;
  EXPECT_TRUE(has(r.out, "into a new --out")) << r.out;
  EXPECT_EQ(fs::file_size(other / "results.h5"), rows_before);  // left as it was
  // its own folder, and a new one, are accepted
  EXPECT_EQ(grainlab(sc.doc, "--out " + sc.out.string() + " --resume " + sc.mid.string()).code, 0);
  EXPECT_EQ(grainlab(sc.doc, "--out " + (sc.dir / "new").string() + " --resume " + sc.mid.string()).code, 0);
}
