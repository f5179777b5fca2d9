// servo/isotropic_consolidation on the shared 400-sphere sample, and the macro sink's
// Love-Weber stress against the wall stresses in that equilibrium state.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "rig.hpp"

using namespace grainlab;

TEST(Consolidation, ReachesPressureAndVoidRatio) {
  const rig::Consolidated& c = rig::consolidated();
  for (const auto& line : c.log) std::printf("  log: %s\n", line.c_str());
  const SimState& s = c.state;
  ASSERT_GT(s.metric("consolidated"), 0.5) << "not consolidated after " << c.steps << " steps";
  // Every axis within the servo's p_tol (1 %) of p: the criterion the servo declared.
  for (int a = 0; a < 3; ++a) {
    const double sig = s.walls.contact_stress(a);
    std::printf("  sigma_%c = %.1f Pa (target %.0f)\n", "xyz"[a], sig, rig::kP);
    EXPECT_NEAR(sig / rig::kP, 1.0, 0.01);
  }
  // e0 within the accepted band: at most e_tol (0.005) above the target, and not more than
  // one friction step's densification (0.02) below it.
  std::printf("  e reached %.4f (target %.3f), I_uf %.2e, %ld steps\n", c.e_reached, rig::kE0,
              c.iuf, c.steps);
  EXPECT_LE(c.e_reached, rig::kE0 + 0.005);
  EXPECT_GE(c.e_reached, rig::kE0 - 0.02);
  // Equilibrium: I_uf below the servo's iuf_tol (0.01) at the deciding check.
  EXPECT_LT(c.iuf, 0.01);
  // The servo restores the particles' friction it lowered.
  EXPECT_DOUBLE_EQ(s.materials.get(0, "mu_s"), 0.5);
}

TEST(MacroSink, LoveWeberEqualsWallStressInEquilibrium) {
  const rig::Consolidated& c = rig::consolidated();
  SimState s = c.state;
  rig::Runner r(s, {rig::hertz()}, &c.history);
  // Restoring mu_s = 0.5 switches the tangential dashpots back on: let the fixed-wall
  // sample settle before calling it static.
  r.run(nullptr, nullptr, 1500, [] { return false; }, [] {});
  auto sink = rig::make("sink/macro_stress", json::object(), s);
  sink->stage_begin(s);
  rig::MemRecorder rec;
  dynamic_cast<Sink*>(sink.get())->observe(s, rec);
  // Love-Weber with wall contacts included equals the boundary stress exactly in static
  // equilibrium; the residual I_uf < 0.01 of this state allows ~1 % (tolerance 2 %).
  const char* diag[3] = {"lw_11", "lw_22", "lw_33"};
  const char* wall[3] = {"sigma_1", "sigma_2", "sigma_3"};
  for (int k = 0; k < 3; ++k) {
    const double lw = rec.last("macro", diag[k]), w = rec.last("macro", wall[k]);
    std::printf("  %s = %.1f Pa, wall %s = %.1f Pa\n", diag[k], lw, wall[k], w);
    EXPECT_NEAR(lw / w, 1.0, 0.02);
  }
  // Off-diagonal terms are not zero even against frictionless walls: the pressure on a face
  // of a 400-sphere sample is not uniform (its centre is off the face centre). A few % of p.
  EXPECT_LT(std::abs(rec.last("macro", "lw_12")) / rig::kP, 0.05);
  EXPECT_NEAR(rec.last("macro", "void_ratio"), c.e_reached, 1e-9);
  EXPECT_GT(rec.last("macro", "coordination"), 4.0);  // a jammed frictional packing: Z > 4
  EXPECT_LT(rec.last("macro", "I_uf"), 0.01);
}
