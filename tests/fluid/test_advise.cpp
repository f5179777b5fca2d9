// grainlab advise on shipped experiments (docs/speed-accuracy.md): every stage probed
// without a step, its time scales and the rules of the stability map; a time step past the
// guard is reported as unstable (exit 1) instead of stopping the probe.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <regex>
#include <string>

namespace {
struct Result {
  int code;
  std::string out;
};

Result advise(const std::string& args) {
  const std::string cmd = "GRAINLAB_PLUGIN_PATH=" GRAINLAB_TEST_PLUGIN_DIR " " GRAINLAB_BINARY_DIR "/bin/grainlab advise " +
                          args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (std::size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

double scale(const std::string& out, const std::string& stage, const std::string& name) {
  const auto at = out.find("stage '" + stage + "'");
  std::smatch m;
  const std::string rest = out.substr(at == std::string::npos ? 0 : at);
  if (!std::regex_search(rest, m, std::regex("  " + std::regex_replace(name, std::regex("\\."), "\\.") + " +([0-9.e+-]+) +s ")))
    return NAN;
  return std::stod(m[1]);
}
#define EXPECT_HAS(text, part) EXPECT_NE((text).find(part), std::string::npos) << (text)
const std::string kExperiments = GRAINLAB_SOURCE_DIR "/apps/experiments/";
}  // namespace

TEST(Advise, ThePisoDefaultGetsItsScalesAndItsCouplingLimit) {
  // The shear's rate given (the servo takes it from p' otherwise, which the generated,
  // unconsolidated packing does not carry): the rate the consolidated sample would get.
  const auto r = advise(kExperiments + "default_undrained_small_piso.json --set /components/6/params/strain_rate=2.6");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_HAS(r.out, "stage 'shear' (1000 particles)");
  // The coupling interval is 5 steps of the stage's dt; PISO's limit is 2 h/c (the map's
  // default), printed as a whole number of steps, floor(2 h / c / dt).
  const double dt = scale(r.out, "shear", "dem.time_step"), T = scale(r.out, "shear", "fluid.coupling_interval");
  const double cell = scale(r.out, "shear", "fluid.acoustic_cell");
  EXPECT_NEAR(T / dt, 5.0, 5.0 * 2e-3);  // 3 printed digits
  const int every = int(std::floor(2 * cell / dt));
  auto says = [&](int n) { return r.out.find("(limit 2: every " + std::to_string(n) + " steps)") != std::string::npos; };
  const bool either = says(every) || says(every - 1) || says(every + 1);
  EXPECT_TRUE(either) << "expected about " << every << " steps\n" << r.out;
  EXPECT_HAS(r.out, "1000 grains: the early response");
  EXPECT_HAS(r.out, "advice: dt = 0.2 x the Rayleigh step");  // the contact model's verdict
  // every 5 where the acoustic limit allows about 32: the fluid warns that it costs more
  EXPECT_HAS(r.out, "warning: pore (fluid/piso_compressible): needlessly costly: coupled every 5 steps");
}

TEST(Advise, TheLumpedDefaultIsTheCheapestSetAndADtPastTheGuardIsUnstable) {
  auto r = advise(kExperiments + "default_undrained_small.json");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_HAS(r.out, "not judged: shear: ");  // the servo needs a stress the loose packing has not
  r = advise(kExperiments + "default_undrained_small.json --set /components/5/params/strain_rate=2.6");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_HAS(r.out, "cheapest model set: stage 'shear': dt_fraction 0.2 (of the Rayleigh step); fluid/lumped_undrained");
  r = advise(kExperiments + "default_undrained_small.json --set /dem/dt_fraction=0.5 --set /components/5/params/strain_rate=2.6");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_HAS(r.out, "UNSTABLE: /dem/dt_fraction: dt = ");
  EXPECT_HAS(r.out, "0.5 x the Rayleigh step");
}

// A sealed field fluid coupled past max_servo_hold (2) servo correction times dt / alpha:
// advise lists it as unstable (exit 1) and run refuses to start the stage (exit 2) with the
// fix, where the stability map saw the servo chase a held pore pressure (docs/speed-accuracy.md).
TEST(Advise, ACouplingPastTheServoHoldIsUnstableAndRunRefusesIt) {
  const std::string doc = kExperiments + "default_undrained_small_piso.json --set /components/6/params/strain_rate=2.6" +
                          " --set /components/5/every/steps=30";
  auto r = advise(doc);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_HAS(r.out, "UNSTABLE: /components/5/every: coupling interval ");
  EXPECT_HAS(r.out, "= 3 x the servo's correction time");  // 30 steps / (dt / 0.1)
  EXPECT_HAS(r.out, "couple every 20 steps or fewer");
  const std::string cmd = "GRAINLAB_PLUGIN_PATH=" GRAINLAB_TEST_PLUGIN_DIR " " GRAINLAB_BINARY_DIR "/bin/grainlab run " +
                          doc + " --set '/stages/1/until={\"steps\":0}' -q --out " +
                          (std::string(::testing::TempDir()) + "advise_servo_hold") + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (std::size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int status = pclose(p);
  EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 2) << out;
  EXPECT_HAS(out, "default_undrained_small_piso.json: /components/5/every: coupling interval");  // the file, then the place
}
