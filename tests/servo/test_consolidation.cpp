// servo/isotropic_consolidation on the shared 400-sphere sample, and the macro sink's
// Love-Weber stress against the wall stresses in that equilibrium state.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "grainlab/cell_test/interior.hpp"
#include "grainlab/cell_test/quasi_static.hpp"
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

TEST(Consolidation, InteriorDenserThanCell) {
  // Both void ratios the servo published at the deciding check; the grain layer at the
  // walls is looser than the bulk (a flat wall leaves wedge-shaped voids), so the interior
  // (1 d50 inside every face) is denser than the cell.
  const rig::Consolidated& c = rig::consolidated();
  const SimState& s = c.state;
  const double e_cell = s.metric("e0_reached_cell", -1), e_in = s.metric("e0_reached_interior", -1);
  std::printf("  e cell %.4f, e interior %.4f\n", e_cell, e_in);
  ASSERT_GT(e_cell, 0);
  ASSERT_GT(e_in, 0);
  EXPECT_DOUBLE_EQ(e_cell, c.e_reached);  // the rig compares the cell's e (e0_volume cell)
  EXPECT_LT(e_in, e_cell - 0.02);
  // The servo publishes neither I_uf nor the void ratios: sink/macro_stress is their one
  // writer (docs/results.md, "Metrics"), u is the fluid's.
  for (const char* k : {"I_uf", "void_ratio", "void_ratio_interior", "porosity_interior",
                        "coordination_interior", "u"})
    EXPECT_EQ(s.metrics.count(k), 0u) << k;
  // The shared function called directly on the final state gives the void ratio the servo
  // measured (the state is the one of the deciding check, the servo's last call). The
  // copy's contact batch pointed into the rig's engine, gone: emptied (coordination is
  // checked through the macro sink below). Its cost, for the record (it runs at checks and
  // sink intervals, not every step).
  SimState copy = s;
  copy.pp = ContactBatch{};
  const double d50 = cell_test::mass_median_diameter(copy.particles);
  cell_test::InteriorState in;
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < 20; ++k) in = cell_test::interior_state(copy, d50);
  const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() / 20;
  std::printf("  interior_state: %zu of %zu particles inside, %.0f us per call\n", in.particles,
              s.particles.size(), us);
  EXPECT_DOUBLE_EQ(in.void_ratio, e_in);
  // n = e / (1 + e) of the same volume (one division: round-off)
  EXPECT_NEAR(in.porosity, e_in / (1 + e_in), 1e-14);
}

TEST(Consolidation, ReachesInteriorTarget) {
  // The loose rig sample consolidated towards an interior e0 (the default e0_volume):
  // 0.64 lies on the path of the shared consolidation (interior 0.669 at mu_s 0.3, 0.618 at
  // 0.07), so the servo has to lower mu_s a few times and stop within e_tol (0.005) above
  // the target; and not denser than e0 - e_tol (the servo's "denser than e0" warning).
  // This 400-grain sample collapses between mu_s 0.14 and 0.13 (e drops 0.016-0.027 in
  // one cut); with cuts of 15 % where the cut lands depends on the round-off of the force
  // sums (an 0.137 -> 0.117 cut reached 0.626), so the test cuts by 10 %.
  SimState s = rig::loose_sample(400, 7);
  constexpr double kTarget = 0.64;
  std::vector<std::string> log;
  auto servo = rig::make("servo/isotropic_consolidation",
                         {{"p", rig::kP}, {"e0", kTarget}, {"mu_start", 0.3}, {"mu_factor", 0.9}},
                         s, {{"contact", rig::hertz()}}, &log);
  rig::Runner r(s, {rig::hertz()});
  servo->stage_begin(s);
  const long steps = r.run(dynamic_cast<Servo*>(servo.get()), nullptr, 400000,
                           [&] { return s.metric("consolidated") > 0.5; }, [] {});
  servo->stage_end(s);
  for (const auto& line : log) std::printf("  log: %s\n", line.c_str());
  std::printf("  interior target %.3f: reached %.4f (cell %.4f) in %ld steps\n", kTarget,
              s.metric("e0_reached"), s.metric("e0_reached_cell"), steps);
  ASSERT_GT(s.metric("consolidated"), 0.5);
  EXPECT_DOUBLE_EQ(s.metric("e0_reached"), s.metric("e0_reached_interior"));
  EXPECT_LE(s.metric("e0_reached"), kTarget + 0.005);
  EXPECT_GE(s.metric("e0_reached"), kTarget - 0.005);
  EXPECT_GT(s.metric("e0_reached_cell"), s.metric("e0_reached") + 0.05);  // the wall layer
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
  // The interior columns: the sink's own measurement (1 d50 margin, as the servo's default).
  std::printf("  macro: void_ratio %.4f, void_ratio_interior %.4f, Z %.2f, Z interior %.2f\n",
              rec.last("macro", "void_ratio"), rec.last("macro", "void_ratio_interior"),
              rec.last("macro", "coordination"), rec.last("macro", "coordination_interior"));
  EXPECT_LT(rec.last("macro", "void_ratio_interior"), rec.last("macro", "void_ratio"));
  EXPECT_NEAR(rec.last("macro", "porosity_interior"),
              1 - 1 / (1 + rec.last("macro", "void_ratio_interior")), 1e-12);
  EXPECT_LT(rec.last("macro", "I_uf"), 0.01);
  // The sink is the one writer of the sample's measures as metrics (every metrics_every
  // steps, stage step 0 included), the same values as its row; a dry scene has no u metric
  // (readers use s.pore_pressure()), though the row records u = 0.
  s.metrics.clear();
  s.stage_step = 0;
  dynamic_cast<Sink*>(sink.get())->every_step(s);
  for (const char* k : {"I_uf", "coordination", "void_ratio", "void_ratio_interior",
                        "porosity_interior", "coordination_interior"})
    EXPECT_DOUBLE_EQ(s.metric(k, -1), rec.last("macro", k)) << k;
  EXPECT_EQ(s.metrics.count("u"), 0u);
  EXPECT_EQ(rec.last("macro", "u"), 0.0);
}
