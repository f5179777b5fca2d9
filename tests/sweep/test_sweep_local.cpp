// `grainlab sweep` with the local pool on the tiny undrained scene (tiny_drag_fluid.json:
// 2 field solvers x 2 drag laws): every variant runs and differs where physics says it must;
// a rerun skips what is done and reruns what is missing, failed or changed; an interrupted sweep
// resumes with only the unfinished variants. Also: run refuses a sweep document, validate
// checks every variant, --dry-run runs nothing, --status reports, SIGTERM is forwarded as SIGINT.
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <grainlab/params.hpp>
#include <thread>

#include "../results/h5_read.hpp"

namespace fs = std::filesystem;
using grainlab::json;

extern char** environ;

namespace {

const std::string kExe = GRAINLAB_BINARY_DIR "/bin/grainlab";
const std::string kDoc = GRAINLAB_SOURCE_DIR "/tests/sweep/tiny_drag_fluid.json";
const std::string kCsv = " --set /components/0/params/file=" GRAINLAB_SOURCE_DIR "/tests/sweep/tiny_lattice.csv";
const char* kFolders[4] = {"000_fluid=piso_compressible-drag=gidaspow", "001_fluid=piso_compressible-drag=ergun",
                           "002_fluid=cvode_compressible-drag=gidaspow", "003_fluid=cvode_compressible-drag=ergun"};

struct Result {
  int code;
  std::string out;
};

Result cli(const std::string& args) {
  FILE* p = popen((kExe + " " + args + " 2>&1").c_str(), "r");
  std::string out;
  char buf[4096];
  while (std::size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  int st = pclose(p);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}

json read_json(const fs::path& p) {
  std::ifstream in(p);
  return json::parse(in);
}

fs::path fresh(const std::string& tag) {
  fs::path p = fs::path(GRAINLAB_BINARY_DIR) / "tests/sweep" / ("work_" + tag);
  fs::remove_all(p);
  return p;
}

std::string sweep_args(const fs::path& out, int jobs) {
  return "sweep " + kDoc + kCsv + " --out " + out.string() + " --jobs " + std::to_string(jobs) + " --threads 1";
}

// Mean vertical velocity of the grains in the last snapshot of a results.h5.
double mean_vz(const fs::path& h5) {
  rt::File f(h5.string());
  std::string last;
  for (int i = 0; i < 100; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "/snapshots/%05d", i);
    if (rt::exists(f.id, name)) last = name;
  }
  if (last.empty()) return NAN;
  auto v = rt::read<double>(f.id, last + "/velocity");  // n x 3
  double s = 0;
  for (std::size_t i = 2; i < v.size(); i += 3) s += v[i];
  return s / double(v.size() / 3);
}

fs::file_time_type mtime(const fs::path& p) { return fs::last_write_time(p); }

#define EXPECT_HAS(text, part) EXPECT_NE((text).find(part), std::string::npos) << (text)

}  // namespace

TEST(SweepLocal, DocumentChecksAndDryRun) {
  auto r = cli("run " + kDoc + " --out " + fresh("refused").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_HAS(r.out, "/sweep: this document declares a sweep; run its variants with `grainlab sweep");
  r = cli("validate " + kDoc + kCsv);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_HAS(r.out, "valid sweep (4 variants: fluid=piso_compressible,drag=gidaspow; ");
  r = cli("validate " + kDoc + kCsv + " --set /sweep/axes/1/values/1/plugin=drag/nope");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_HAS(r.out, kDoc + ": /sweep/axes/1/values/1/plugin:");
  const fs::path dry = fresh("dry");
  r = cli(sweep_args(dry, 2) + " --dry-run");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_HAS(r.out, kFolders[3]);
  const json m = read_json(dry / "sweep.json");
  EXPECT_EQ(m["variants"].size(), 4u);
  EXPECT_EQ(m["reference"], "fluid=cvode_compressible,drag=gidaspow");
  const json v = read_json(dry / kFolders[1] / "experiment.json");
  EXPECT_EQ(v["experiment"], "tiny_drag_fluid[fluid=piso_compressible,drag=ergun]");
  EXPECT_FALSE(v.contains("sweep"));
  EXPECT_EQ(read_json(dry / kFolders[1] / "variant.json")["changes"], json({{"fluid", "piso_compressible"}, {"drag", "ergun"}}));
  EXPECT_FALSE(fs::exists(dry / kFolders[0] / "results.h5"));
  r = cli("sweep " + dry.string() + " --status");
  EXPECT_EQ(r.code, 3) << r.out;  // nothing ran: all pending
  EXPECT_HAS(r.out, "pending/running");
}

TEST(SweepLocal, RunsEveryVariantThenResumesOnlyWhatIsNotDone) {
  const fs::path out = fresh("pool");
  auto t0 = std::chrono::steady_clock::now();
  auto r = cli(sweep_args(out, 2));
  const double first = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("first sweep: %.1f s\n%s", first, r.out.c_str());
  ASSERT_EQ(r.code, 0) << r.out;
  const json sum = read_json(out / "summary.json");
  ASSERT_EQ(sum["variants"].size(), 4u);
  double vz[4];
  for (int i = 0; i < 4; ++i) {
    const json& row = sum["variants"][i];
    const json st = read_json(out / kFolders[i] / "status.json");
    EXPECT_EQ(st["exit_code"], 0) << kFolders[i];
    EXPECT_GT(st["max_rss_bytes"].get<double>(), 1e6);
    EXPECT_EQ(st["doc_hash"], read_json(out / "sweep.json")["variants"][i]["doc_hash"]);
    EXPECT_EQ(row["state"], "done");
    EXPECT_EQ(row["steps"], 10000);
    for (const char* k : {"axial_strain", "q", "u"}) EXPECT_TRUE(row["end"].contains(k)) << row.dump();
    // 10000 steps of 2 us at 0.8 /s: axial strain 0.016 whatever the fluid (walls prescribed)
    EXPECT_NEAR(row["end"]["axial_strain"].get<double>(), 0.016, 0.016 * 0.05) << row.dump();
    vz[i] = mean_vz(out / kFolders[i] / "results.h5");
  }
  std::printf("mean vz at the end (m/s): piso gidaspow %.6g, piso ergun %.6g, cvode gidaspow %.6g, cvode ergun %.6g\n",
              vz[0], vz[1], vz[2], vz[3]);
  auto end = [&](int i, const char* k) { return sum["variants"][i]["end"][k].get<double>(); };
  // At a fluid fraction of 0.89 Gidaspow is Wen-Yu, far weaker than Ergun's dense-bed law:
  // with either field solver the drag law changes how the falling grains are braked, by more
  // than 1 % of their 5 cm/s start speed, and the deviator q the grains carry by > 1 %.
  for (int f : {0, 2}) {
    EXPECT_GT(std::abs(vz[f] - vz[f + 1]), 5e-4) << kFolders[f];
    EXPECT_GT(std::abs(end(f, "q") - end(f + 1, "q")), 0.01 * std::abs(end(f + 1, "q"))) << kFolders[f];
  }
  // What must not change: the cell is sealed, so u is the fluid's answer to the volume change
  // (K_f dV / V_pores, ~0.49 MPa), the same for every drag law and solver to 1e-3 (the
  // field's non-uniformity, measured 5e-5).
  for (int i = 1; i < 4; ++i) EXPECT_NEAR(end(i, "u"), end(0, "u"), 1e-3 * end(0, "u")) << kFolders[i];
  EXPECT_GT(end(0, "u"), 4e5);

  // The comparison report of the real sweep (docs/compare.md): every part, the manifest's
  // reference at error 0, the drag swap visible as an error, the cost from /series/stages.
  r = cli("compare " + out.string() + " --out " + (out / "report").string());
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream html_in(out / "report" / "index.html");
  const std::string html((std::istreambuf_iterator<char>(html_in)), std::istreambuf_iterator<char>());
  for (const char* png : {"curve_q.png", "curve_u.png", "curve_p_eff.png", "curve_sin_phi.png", "pareto.png"}) {
    EXPECT_TRUE(fs::exists(out / "report" / png)) << png;
    EXPECT_HAS(html, png);
  }
  const json cmp = read_json(out / "report" / "compare.json");
  ASSERT_EQ(cmp["variants"].size(), 4u);
  for (const auto& v : cmp["variants"]) {
    EXPECT_EQ(v["cost"]["source"], "/series/stages") << v.dump();
    EXPECT_GT(v["cost"]["fluid_share"].get<double>(), 0.0) << v.dump();  // a field solver in every variant
    if (v["label"] == "fluid=cvode_compressible,drag=gidaspow") EXPECT_EQ(v["error"]["err"], 0.0);
    if (v["label"] == "fluid=cvode_compressible,drag=ergun") EXPECT_GT(v["error"]["err_q"].get<double>(), 1e-3);
  }

  // Resume: variant 0 has no status, variant 1 failed; 2 and 3 are done and stay untouched.
  fs::remove(out / kFolders[0] / "status.json");
  json st1 = read_json(out / kFolders[1] / "status.json");
  st1["exit_code"] = 1;
  std::ofstream(out / kFolders[1] / "status.json") << st1.dump();
  const auto m2 = mtime(out / kFolders[2] / "results.h5"), m3 = mtime(out / kFolders[3] / "results.h5");
  const auto m0 = mtime(out / kFolders[0] / "results.h5");
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  r = cli(sweep_args(out, 2));
  std::printf("resumed sweep:\n%s", r.out.c_str());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_HAS(r.out, "fluid=cvode_compressible,drag=gidaspow: done, skipped");
  EXPECT_HAS(r.out, "fluid=cvode_compressible,drag=ergun: done, skipped");
  EXPECT_HAS(r.out, "fluid=piso_compressible,drag=gidaspow: done in");
  EXPECT_HAS(r.out, "fluid=piso_compressible,drag=ergun: done in");
  EXPECT_EQ(mtime(out / kFolders[2] / "results.h5"), m2);
  EXPECT_EQ(mtime(out / kFolders[3] / "results.h5"), m3);
  EXPECT_NE(mtime(out / kFolders[0] / "results.h5"), m0);
  EXPECT_EQ(read_json(out / kFolders[1] / "status.json")["exit_code"], 0);
  // the rerun reproduces the first run (same document, one thread)
  EXPECT_EQ(read_json(out / "summary.json")["variants"][1]["end"], sum["variants"][1]["end"]);
  r = cli("sweep " + out.string() + " --status");
  EXPECT_EQ(r.code, 0) << r.out;

  // A changed document runs again: atol of the CVODE swap changes variants 2 and 3 only.
  const auto p0 = mtime(out / kFolders[0] / "results.h5"), p1 = mtime(out / kFolders[1] / "results.h5");
  r = cli(sweep_args(out, 2) + " --set /sweep/axes/0/values/1/params/atol=50");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_HAS(r.out, "fluid=piso_compressible,drag=gidaspow: done, skipped");
  EXPECT_HAS(r.out, "fluid=piso_compressible,drag=ergun: done, skipped");
  EXPECT_HAS(r.out, "fluid=cvode_compressible,drag=gidaspow: done in");
  EXPECT_HAS(r.out, "fluid=cvode_compressible,drag=ergun: done in");
  EXPECT_EQ(mtime(out / kFolders[0] / "results.h5"), p0);
  EXPECT_EQ(mtime(out / kFolders[1] / "results.h5"), p1);
  EXPECT_EQ(read_json(out / kFolders[2] / "experiment.json")["components"][3]["params"]["atol"], 50);
}

namespace {

// Starts the sweep with one job, waits for the first variant's status.json and for the
// second variant's results.h5 (its run is stepping), sends `sig`; returns the exit status
// and the output.
std::pair<int, std::string> interrupt_sweep(const fs::path& out, int sig) {
  fs::create_directories(out);
  const std::string log = out.string() + "_log.txt";
  const std::string cmd = "exec " + kExe + " " + sweep_args(out, 1) + " > " + log + " 2>&1";
  const char* argv[] = {"/bin/sh", "-c", cmd.c_str(), nullptr};
  pid_t pid = 0;
  if (posix_spawn(&pid, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ) != 0) return {-1, "spawn failed"};
  const fs::path first_status = out / kFolders[0] / "status.json", second = out / kFolders[1] / "results.h5";
  for (int i = 0; i < 600 && !(fs::exists(first_status) && fs::exists(second)); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ::kill(pid, sig);
  int wst = 0;
  ::waitpid(pid, &wst, 0);
  std::ifstream lf(log);
  std::string text((std::istreambuf_iterator<char>(lf)), {});
  return {WIFEXITED(wst) ? WEXITSTATUS(wst) : -1, text};
}

}  // namespace

TEST(SweepLocal, AnInterruptedSweepResumesWithTheUnfinishedVariants) {
  const fs::path out = fresh("interrupt");
  auto [code, text] = interrupt_sweep(out, SIGINT);
  std::printf("interrupted sweep:\n%s", text.c_str());
  EXPECT_EQ(code, 1);
  EXPECT_HAS(text, "interrupted");
  const fs::path first_status = out / kFolders[0] / "status.json";
  // the running variant got the SIGINT: it checkpointed and stopped; no "done" status
  const json st1 = read_json(out / kFolders[1] / "status.json");
  EXPECT_EQ(st1["exit_code"], 1) << st1.dump();
  EXPECT_EQ(st1["interrupted"], true);
  EXPECT_HAS(st1["message"].get<std::string>(), "run failed: interrupted at step");
  bool checkpoint = false;
  for (auto& e : fs::directory_iterator(out / kFolders[1]))
    checkpoint = checkpoint || e.path().filename().string().rfind("checkpoint_step", 0) == 0;
  EXPECT_TRUE(checkpoint);
  EXPECT_EQ(read_json(first_status)["exit_code"], 0);
  int done = 0;
  for (int i = 1; i < 4; ++i) {
    const fs::path st = out / kFolders[i] / "status.json";
    if (fs::exists(st) && read_json(st)["exit_code"] == 0) ++done;
  }
  EXPECT_EQ(done, 0) << "only the first variant should be done";
  EXPECT_FALSE(fs::exists(out / kFolders[3] / "status.json"));  // never started
  const auto m0 = mtime(out / kFolders[0] / "results.h5");
  auto r = cli(sweep_args(out, 2));
  std::printf("resumed:\n%s", r.out.c_str());
  ASSERT_EQ(r.code, 0) << r.out;
  // the rerun started from an emptied folder: the interruption's checkpoint is gone
  for (auto& e : fs::directory_iterator(out / kFolders[1]))
    EXPECT_NE(e.path().filename().string().rfind("checkpoint_step", 0), 0u) << e.path();
  EXPECT_HAS(r.out, "fluid=piso_compressible,drag=gidaspow: done, skipped");
  for (const char* l : {"fluid=piso_compressible,drag=ergun: done in", "fluid=cvode_compressible,drag=gidaspow: done in",
                        "fluid=cvode_compressible,drag=ergun: done in"})
    EXPECT_HAS(r.out, l);
  EXPECT_EQ(mtime(out / kFolders[0] / "results.h5"), m0);
}

TEST(SweepLocal, SigtermIsForwardedLikeCtrlC) {
  const fs::path out = fresh("sigterm");
  auto [code, text] = interrupt_sweep(out, SIGTERM);
  EXPECT_EQ(code, 1) << text;
  const json st1 = read_json(out / kFolders[1] / "status.json");
  EXPECT_EQ(st1["exit_code"], 1) << st1.dump();  // the child got SIGINT: exit 1, not killed
  EXPECT_FALSE(st1.contains("signal"));
  EXPECT_FALSE(fs::exists(out / kFolders[2] / "status.json"));
}

// shared_stages: the generation runs once (shared/), every variant resumes from its
// stage-end checkpoint. A stage-end checkpoint continues bit for bit (docs/cli.md), so
// each variant's steps and end metrics equal those of the sweep without shared stages;
// a rerun skips the shared run with the variants.
TEST(SweepLocal, SharedStagesRunOnceAndTheVariantsResumeFromThem) {
  const fs::path plain = fresh("unshared"), shared = fresh("shared");
  auto r = cli(sweep_args(plain, 2));
  ASSERT_EQ(r.code, 0) << r.out;
  r = cli(sweep_args(shared, 2) + " --set /sweep/shared_stages=1");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(read_json(shared / "shared" / "status.json")["exit_code"], 0);
  EXPECT_TRUE(fs::exists(shared / "shared" / "checkpoint_0_generate.cbor"));
  const json m = read_json(shared / "sweep.json");
  EXPECT_EQ(m["shared"]["checkpoint"], "shared/checkpoint_0_generate.cbor");
  const json a = read_json(plain / "summary.json"), b = read_json(shared / "summary.json");
  ASSERT_EQ(a["variants"].size(), b["variants"].size());
  for (std::size_t i = 0; i < a["variants"].size(); ++i) {
    EXPECT_EQ(a["variants"][i]["steps"], b["variants"][i]["steps"]) << i;
    EXPECT_EQ(a["variants"][i]["end"], b["variants"][i]["end"]) << i;
  }
  r = cli(sweep_args(shared, 2) + " --set /sweep/shared_stages=1");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_HAS(r.out, "shared stages: done, skipped");
  r = cli("validate " + kDoc + kCsv + " --set /sweep/shared_stages=2");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_HAS(r.out, "/sweep/shared_stages: expected a whole number from 0 to 1");
}

// A variant may change what the shared stages used (here the grains' friction, which the
// generation stage's materials hold): the change is its axis, so the runner passes that
// pointer as --allow-changed and the resume accepts it; the manifest lists it.
TEST(SweepLocal, SharedStagesVariantsMayChangeWhatTheSharedStagesUsed) {
  const fs::path out = fresh("shared_physics");
  const std::string axis = R"( --set '/sweep/axes/1={"name": "mu", "pointer": "/materials/sand/mu_s", "values": [0.4]}')"
                           R"( --set '/sweep/reference={"fluid": "cvode_compressible", "mu": "0.4"}')";
  auto r = cli(sweep_args(out, 2) + " --set /sweep/shared_stages=1" + axis);
  ASSERT_EQ(r.code, 0) << r.out;
  const json m = read_json(out / "sweep.json");
  ASSERT_EQ(m["variants"].size(), 2u);
  for (const auto& v : m["variants"]) {
    EXPECT_EQ(v["allow_changed"], json::array({"/components/3", "/materials/sand/mu_s"})) << v.dump();
    EXPECT_EQ(read_json(out / v["folder"].get<std::string>() / "status.json")["exit_code"], 0) << v.dump();
  }
}
