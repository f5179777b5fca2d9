// Coupling intervals (the Stepper's pre_force phase): a fluid's loads live in the particles'
// external-force field and act on every step until its next coupling, so coupling every
// 10 steps must give the walls the impulse coupling every step gives; and a run resumed
// between two couplings continues bit-identically.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>

#include "../../framework/src/scheduler/checkpoint.hpp"
#include "../engine/engine_fixture.hpp"
#include "permeameter.hpp"
#include "grainlab/errors.hpp"
#include "grainlab/experiment.hpp"
#include "grainlab/scheduler.hpp"

using namespace grainlab;
namespace fs = std::filesystem;

namespace {

// The shared permeameter (permeameter.hpp) with Ergun's drag, coupling every `every` steps
// (0: no `every`, every step).
json permeameter(const fs::path& csv, int every, double U, int steps) {
  json doc = test::permeameter(csv, "drag/ergun", U, steps);
  if (every > 0) doc["components"][3]["every"] = {{"steps", every}};
  return doc;
}

fs::path fresh(const std::string& tag) {
  auto p = fs::temp_directory_path() / ("grainlab_coupling_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}

void run(const json& doc, const fs::path& out, const std::string& resume = "",
         std::vector<std::int64_t> at = {}) {
  test::run_into(doc, out.string(), resume, std::move(at));
}

json final_state(const fs::path& out) {
  return detail::read_checkpoint((out / "checkpoint_0_flow.cbor").string());
}

double z_impulse(const json& c) {
  const auto& m = c.at("metrics");
  return m.at("wall_impulse_z_lo_z").get<double>() + m.at("wall_impulse_z_hi_z").get<double>();
}

}  // namespace

TEST(Coupling, ImpulseOnTheWallsDoesNotDependOnTheCouplingInterval) {
  // 4,000 steps (8 ms) from rest, U = 5 cm/s. The fluid's force is set from the grains'
  // velocities at each coupling and held for the interval; the grains barely move (they
  // touch the walls), so the held force differs from the every-step one by the change of
  // the slip over 10 steps, orders below 1e-3 of the drag. Before the force persisted the
  // walls got 0.0985 of it with every = 10. Tolerance 1e-4 of the impulse.
  const fs::path csv = fs::temp_directory_path() / ("grainlab_coupling_" + std::to_string(::getpid()) + ".csv");
  const fs::path one = fresh("one"), ten = fresh("ten");
  run(permeameter(csv, 0, 0.05, 4000), one);
  run(permeameter(csv, 10, 0.05, 4000), ten);
  const json a = final_state(one), b = final_state(ten);
  const double J1 = z_impulse(a), J10 = z_impulse(b);
  // What the water pushed over the stage (its force is steady at rest): F t.
  const double F = a.at("metrics").at("fluid_force_z").get<double>();
  const double t = a.at("time").get<double>();
  std::cout << "wall impulse: every step " << J1 << " N s, every 10 steps " << J10
            << " N s (ratio " << J10 / J1 << "), fluid force x time " << F * t << " N s\n";
  ASSERT_GT(J1, 0);
  EXPECT_NEAR(J10 / J1, 1.0, 1e-4);
  // The walls took the water's push less what the lattice still holds as momentum and
  // what its springs store: 2 % at 8 ms (the columns ring, test_uniform_flow.cpp).
  EXPECT_NEAR(J1 / (F * t), 1.0, 0.02);
}

TEST(Coupling, ResumedBetweenTwoCouplingsContinuesBitIdentically) {
  // Checkpoint at step 1,005: five steps after the coupling at step 1,000, five before the
  // next. The resumed run must hold the same loads (the particle field from the
  // checkpoint) and couple at the same steps (the interval marks from it).
  const fs::path csv = fs::temp_directory_path() / ("grainlab_coupling_r_" + std::to_string(::getpid()) + ".csv");
  const json doc = permeameter(csv, 10, 0.05, 2000);
  const fs::path full = fresh("full"), part = fresh("part");
  run(doc, full, "", {1005});
  ASSERT_TRUE(fs::exists(full / "checkpoint_step1005.cbor"));
  fs::create_directories(part);
  fs::copy_file(full / "results.h5", part / "results.h5");
  run(doc, part, (full / "checkpoint_step1005.cbor").string());
  const json a = final_state(full), b = final_state(part);
  for (const char* k : {"x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz", "fx", "fy", "fz"})
    EXPECT_EQ(a.at("particles").at(k), b.at("particles").at(k)) << k;
  EXPECT_EQ(a.at("particles").at("fields"), b.at("particles").at("fields"));
  EXPECT_EQ(z_impulse(a), z_impulse(b));
}

TEST(Coupling, IntervalAboveTheFluidsLimitIsRefused) {
  // uniform_flow's explicit drag: the coupling interval must stay below the grains' drag
  // relaxation time m / (V_p beta / (1 - a_f)) (~16 ms here: a 10,000-step interval of
  // 20 ms is past it). Caught at the first coupling after the start, naming /every.
  const fs::path csv = fs::temp_directory_path() / ("grainlab_coupling_l_" + std::to_string(::getpid()) + ".csv");
  const json doc = permeameter(csv, 10000, 0.05, 20000);
  try {
    run(doc, fresh("limit"));
    FAIL() << "an interval above the fluid's limit ran";
  } catch (const RunError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("/components/3/every"), std::string::npos) << m;
    EXPECT_NE(m.find("above the fluid's limit"), std::string::npos) << m;
  }
}
