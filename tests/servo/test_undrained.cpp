// The shear servo with a pore fluid in its loop, on the shared consolidated sample (400
// spheres at 100 kPa): fluid/lumped_undrained (water, K_f = 2.27 GPa, about 100 x the
// skeleton's bulk stiffness here) and fluid/constant_volume (its limit K_f -> inf).
// Before the fluid's stiffness entered the gain the walls fell into a period-2 oscillation
// (du changing sign every step, sigma_3 swinging by +-30 %); these tests hold the servo to
// the targets of docs/servos.md, "With a pore fluid in the loop".
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "rig.hpp"

using namespace grainlab;

namespace {

struct Undrained {
  double s3_err_mean = 0, s3_err_max = 0;  // |sigma_3 / target - 1| per step, after from_eps
  double b_err_mean = 0, b_err_max = 0;    // |b - b_set| per step once q > 0.2 sigma_3
  double du_sign_changes = 0;              // fraction of steps where du changes sign
  double ev_max = 0;                       // |volumetric strain| (constant volume: round-off)
  std::vector<double> eps, q, u;           // every 100 steps
  long steps = 0;
};

Undrained shear(const std::string& fluid_plugin, double b, double eps_end,
                double from_eps = 0.002) {
  const rig::Consolidated& c = rig::consolidated();
  SimState s = c.state;
  rig::Runner r(s, {rig::hertz()}, &c.history);
  auto fluid = rig::make(fluid_plugin, json::object(), s);
  auto servo = rig::make("servo/true_triaxial",
                         {{"b", b}, {"sigma3", rig::kP}, {"inertial_number", 2e-4}}, s);
  auto* f = dynamic_cast<FluidSolver*>(fluid.get());
  s.fluid = f;
  r.fluid = f;
  fluid->stage_begin(s);
  servo->stage_begin(s);
  // The scheduler's stage-start coupling (dt = 0), after every stage_begin and before the
  // first step: fluid/constant_volume once counted it as a step the servo had not
  // reported, and a run stopped at its first step ("no servo enforces the constant volume")
  f->advance(s, 0.0);
  Undrained out;
  long n = 0, nb = 0, nd = 0, flips = 0;
  double u_prev = s.pore_pressure(), du_prev = 0;
  out.steps = r.run(
      dynamic_cast<Servo*>(servo.get()), nullptr, 200000,
      [&] { return s.metric("axial_strain") >= eps_end; },
      [&] {
        const double u = s.pore_pressure(), du = u - u_prev;
        u_prev = u;
        if (s.stage_step % 100 == 0) {
          out.eps.push_back(s.metric("axial_strain"));
          out.q.push_back(s.metric("q"));
          out.u.push_back(u);
        }
        out.ev_max = std::max(out.ev_max, std::abs(s.metric("volumetric_strain")));
        if (s.metric("axial_strain") < from_eps) { du_prev = du; return; }
        const double e3 = std::abs(s.metric("servo_error_sigma3"));
        out.s3_err_mean += e3;
        out.s3_err_max = std::max(out.s3_err_max, e3);
        ++n;
        if (du != 0 && du_prev != 0) {
          ++nd;
          if ((du > 0) != (du_prev > 0)) ++flips;
        }
        du_prev = du;
        if (s.metric("q") > 0.2 * rig::kP) {
          const double eb = std::abs(s.metric("servo_error_b"));
          out.b_err_mean += eb;
          out.b_err_max = std::max(out.b_err_max, eb);
          ++nb;
        }
      });
  out.s3_err_mean /= std::max(1L, n);
  out.b_err_mean /= std::max(1L, nb);
  out.du_sign_changes = nd ? double(flips) / double(nd) : 0.0;
  std::printf("  %s b %.2f: eps1 %.4f q %.0f u %.0f | s3 err mean %.5f max %.4f | b err mean "
              "%.4f max %.4f | du sign changes %.3f | |ev| max %.2e | %ld steps\n",
              fluid_plugin.c_str(), b, s.metric("axial_strain"), s.metric("q"),
              s.pore_pressure(), out.s3_err_mean, out.s3_err_max, out.b_err_mean, out.b_err_max,
              out.du_sign_changes, out.ev_max, out.steps);
  return out;
}

}  // namespace

class LumpedInTheLoop : public ::testing::TestWithParam<double> {};

// Targets (issue "undrained tests you can trust"): after the first 0.2 % of strain the total
// sigma_3 within 0.5 % of target (mean over steps; per step the 400-sphere wall stress
// fluctuates, bound 5 %), b within 0.01 (mean; 0.05 per step), and no sign-alternating
// oscillation: a period-2 oscillation flips du every step (fraction 1); a smooth wall motion
// flips it only where u turns (bound 0.2).
TEST_P(LumpedInTheLoop, HoldsSigma3AndBWithoutOscillation) {
  const double b = GetParam();
  const Undrained r = shear("fluid/lumped_undrained", b, 0.01);
  EXPECT_LT(r.s3_err_mean, 0.005);
  EXPECT_LT(r.s3_err_max, 0.05);
  EXPECT_LT(r.b_err_mean, 0.01);
  EXPECT_LT(r.b_err_max, 0.05);
  EXPECT_LT(r.du_sign_changes, 0.2);
}
INSTANTIATE_TEST_SUITE_P(Servo, LumpedInTheLoop, ::testing::Values(0.0, 0.5, 1.0));

// Constant volume: the volume is the constraint, so it stays at its sealed value to
// round-off (1e-9), sigma_3 is held by the reaction u exactly, b as above.
TEST(ConstantVolume, KeepsVolumeAndB) {
  const Undrained r = shear("fluid/constant_volume", 0.5, 0.01);
  EXPECT_LT(r.ev_max, 1e-9);
  EXPECT_LT(r.s3_err_max, 1e-9);
  EXPECT_LT(r.b_err_mean, 0.01);
}

// A very stiff fluid (water here: K_f / n ~ 6 GPa against a skeleton of tens of MPa) is
// nearly a constant-volume test: lumped_undrained and constant_volume must give the same q
// and u curves. Tolerance: 1 % of sigma_3 (measured 0.1 % in q, 0.3 % in u; the lumped
// sample still changes volume by u / (K_f / n) ~ 1e-5, which moves its skeleton, and the
// two runs' contact networks drift apart).
TEST(ConstantVolume, AgreesWithAStiffLumpedFluid) {
  const Undrained cv = shear("fluid/constant_volume", 0.0, 0.01);
  const Undrained lu = shear("fluid/lumped_undrained", 0.0, 0.01);
  const std::size_t n = std::min(cv.eps.size(), lu.eps.size());
  ASSERT_GT(n, 10u);
  double dq = 0, du = 0;
  for (std::size_t k = 0; k < n; ++k) {
    dq = std::max(dq, std::abs(cv.q[k] - lu.q[k]));
    du = std::max(du, std::abs(cv.u[k] - lu.u[k]));
  }
  std::printf("  max |q_cv - q_lumped| %.0f Pa, max |u_cv - u_lumped| %.0f Pa\n", dq, du);
  EXPECT_LT(dq, 0.01 * rig::kP);
  EXPECT_LT(du, 0.01 * rig::kP);
}
