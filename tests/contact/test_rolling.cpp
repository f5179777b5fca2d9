// EPSD rolling resistance on a sphere resting or rolling on a floor under gravity.
// Rolling without slip under the capped couple M = mu_r R F_n (R* = R for a wall) obeys
// (I + m R^2) dw/dt = -M, so the sphere decelerates at a = mu_r g / 1.4 and stops after
// t = v0 / a and s = v0^2 / (2a). Below mobilisation the sphere rocks about the contact
// point with inertia I + m R^2 = I_r: I_r theta'' = -k_r theta - C_r theta', whose damping
// ratio is C_r / (2 sqrt(I_r k_r)) = eta_r and angular frequency sqrt(k_r / I_r).
#include <cmath>
#include <cstdio>
#include <vector>

#include "contact_fixture.hpp"

namespace {

constexpr double R = 1e-3, rho = 2500, g = 9.81, E = 1e8, nu = 0.3;

struct Floor {
  ct::Scene sc;
  double m = ct::sphere_mass(R, rho);
  double kn_eq = 0;  // Hertz secant stiffness at rest
};

void floor_scene(Floor& f, double mu_r, double eta_r, ct::json rolling, std::array<double, 3> v,
                 std::array<double, 3> w) {
  auto& sc = f.sc;
  const auto sand = sc.material("sand", {{"E", E}, {"nu", nu}, {"restitution", 0.5},
                                         {"mu_s", 0.5}, {"mu_r", mu_r}, {"eta_r", eta_r}});
  sc.s.gravity = {0, 0, -g};
  // start at the static overlap, so the normal spring does not bounce
  const double K = 4.0 / 3.0 * ct::e_star(E, nu, E, nu) * std::sqrt(R);
  const double d = std::pow(f.m * g / K, 2.0 / 3.0);
  f.kn_eq = K * std::sqrt(d);
  sc.sphere(1, {0, 0, R - d}, R, rho, sand, v, w);
  sc.wall("floor", {0, 0, 1}, 0.0, sand);
  sc.add_model("contact/hertz_mindlin");
  sc.add_model("contact/epsd_rolling", std::move(rolling));
  sc.start(5e-6);
}

TEST(Rolling, SphereStopsAsTheCappedCouplePredicts) {
  const double mu_r = 0.35, v0 = 0.05;
  Floor f;
  floor_scene(f, mu_r, 0.13, {{"stiffness", "epsd"}}, {v0, 0, 0}, {0, v0 / R, 0});
  auto& sc = f.sc;
  auto& P = sc.s.particles;
  const double a = mu_r * g / 1.4, t_exp = v0 / a, s_exp = v0 * v0 / (2 * a);
  double t_stop = -1, s_stop = 0, worst_cap = 0;
  double t_prev = 0, v_prev = v0, x_prev = 0;
  for (int k = 0; k < 20000 && t_stop < 0; ++k) {
    sc.step();
    const auto& b = sc.s.pw;  // |M| <= mu_r R |F_n| on every touching contact
    for (std::size_t c = 0; c < b.n; ++c)
      if (b.overlap[c] > 0) {
        const double M = std::sqrt(b.mx[c] * b.mx[c] + b.my[c] * b.my[c] + b.mz[c] * b.mz[c]);
        const double spring_cap = mu_r * R * std::fabs(b.fn[c]);
        // the dashpot adds to the spring below the cap: compare on full mobilisation only
        if (M > spring_cap) worst_cap = std::max(worst_cap, M / spring_cap - 1);
      }
    const double vx = P.vx[0], t = sc.s.time;
    if (vx <= 0) {
      const double fr = v_prev / (v_prev - vx);
      t_stop = t_prev + fr * (t - t_prev);
      s_stop = x_prev + fr * (P.x[0] - x_prev);
    }
    t_prev = t; v_prev = vx; x_prev = P.x[0];
  }
  std::printf("rolling stop: t %.5f s vs %.5f, s %.4e m vs %.4e\n", t_stop, t_exp, s_stop, s_exp);
  ASSERT_GT(t_stop, 0);
  // 1 %: the spring phase before mobilisation lasts theta_mob = M_max / k_r ~ 2e-4 rad
  // (0.03 % of the path) and the step is t_stop / 4000; 1 % catches a wrong cap or I_r
  EXPECT_NEAR(t_stop / t_exp, 1.0, 0.01);
  EXPECT_NEAR(s_stop / s_exp, 1.0, 0.01);
  // the couple may exceed the spring cap only by the dashpot, which is off at the cap
  EXPECT_LT(worst_cap, 0.2);
}

// Damping ratio and frequency of the rocking mode from the angular velocity's peaks.
void rocking(double eta_r) {
  const double mu_r = 0.35, c_r = 0.01, w0 = 0.1;
  Floor f;
  floor_scene(f, mu_r, eta_r, {{"stiffness", "coefficient"}, {"c_r", c_r}}, {R * w0, 0, 0},
              {0, w0, 0});
  auto& sc = f.sc;
  auto& P = sc.s.particles;
  const double Ir = 1.4 * f.m * R * R, kr = c_r * f.kn_eq * R * R;
  const double Om = std::sqrt(kr / Ir);
  std::vector<double> peaks, times;
  double w_2 = 0, w_1 = P.wy[0];
  const long steps = static_cast<long>(4.5 * 2 * M_PI / Om / sc.s.dt);
  for (long k = 0; k < steps; ++k) {
    sc.step();
    const double w = P.wy[0];
    if (k >= 2 && w_1 > w_2 && w_1 >= w && w_1 > 0) {
      peaks.push_back(w_1);
      times.push_back(sc.s.time - sc.s.dt);
    }
    w_2 = w_1; w_1 = w;
  }
  ASSERT_GE(peaks.size(), 3u);
  const double Om_d = 2 * M_PI / (times[2] - times[1]);
  std::printf("rocking eta_r %.2f: omega %.2f rad/s vs %.2f (damped %.2f)", eta_r, Om_d, Om,
              Om * std::sqrt(1 - eta_r * eta_r));
  // 2 %: the tangential spring (k_t R^2 ~ 120 k_r) lets the contact point move a little
  EXPECT_NEAR(Om_d / (Om * std::sqrt(1 - eta_r * eta_r)), 1.0, 0.02);
  if (eta_r > 0) {
    const double delta = std::log(peaks[1] / peaks[2]);
    const double zeta = delta / std::sqrt(4 * M_PI * M_PI + delta * delta);
    std::printf(", damping ratio %.4f vs eta_r %.4f\n", zeta, eta_r);
    EXPECT_NEAR(zeta / eta_r, 1.0, 0.05);  // 5 %: same coupling, and peak sampling at dt
  } else {
    std::printf(", peaks %.5f -> %.5f\n", peaks[1], peaks[2]);
    EXPECT_NEAR(peaks[2] / peaks[1], 1.0, 0.02);  // no dashpot: no decay
  }
}

TEST(Rolling, SpringPhaseOscillationDampedByEtaR) {
  rocking(0.13);
  rocking(0.3);
  rocking(0.0);
}

TEST(Rolling, NeedsANormalModelBeforeIt) {
  ct::Scene sc;
  const auto sand = sc.material("sand", {{"E", E}, {"nu", nu}, {"restitution", 0.5},
                                         {"mu_s", 0.5}, {"mu_r", 0.3}, {"eta_r", 0.1}});
  sc.sphere(1, {0, 0, 0.99 * R}, R, rho, sand);
  sc.wall("floor", {0, 0, 1}, 0.0, sand);
  sc.add_model("contact/epsd_rolling");  // alone: nothing writes kn
  try {
    sc.start(1e-6);
    FAIL() << "expected a RunError";
  } catch (const grainlab::RunError& e) {
    EXPECT_NE(std::string(e.what()).find("normal contact model"), std::string::npos) << e.what();
  }
}

}  // namespace
