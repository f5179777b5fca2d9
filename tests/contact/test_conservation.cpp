// Conservation: pair forces sum to zero (momentum), and with e = 1 and no friction the
// total energy (kinetic + Hertz elastic 2/5 k_n d^2) of spheres bouncing in a box of six
// walls stays constant over 10^5 steps.
#include <cmath>
#include <cstdio>
#include <random>

#include "contact_fixture.hpp"

namespace {

constexpr double R = 1e-3, rho = 2500;

void lattice(ct::Scene& sc, std::uint16_t mat, double speed, bool spin, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  int id = 0;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      for (int c = 0; c < 3; ++c) {
        const double s = 2.6 * R;
        sc.sphere(id++, {s * a + 0.1 * R * u(rng), s * b + 0.1 * R * u(rng), s * c},
                  R * (1 + 0.2 * u(rng)), rho, mat,
                  {speed * u(rng), speed * u(rng), speed * u(rng)},
                  spin ? std::array<double, 3>{300 * u(rng), 300 * u(rng), 300 * u(rng)}
                       : std::array<double, 3>{0, 0, 0});
      }
}

TEST(Conservation, PairForcesSumToZero) {
  ct::Scene sc;
  const auto sand = sc.material("sand", {{"E", 1e8}, {"nu", 0.3}, {"restitution", 0.5},
                                         {"mu_s", 0.5}, {"mu_r", 0.3}, {"eta_r", 0.2}});
  lattice(sc, sand, 1.0, true, 7);
  // converge on the centre so that many contacts form (friction and rolling active)
  auto& P = sc.s.particles;
  for (std::size_t a = 0; a < P.size(); ++a) {
    P.vx[a] += -600 * (P.x[a] - 2.6 * R);
    P.vy[a] += -600 * (P.y[a] - 2.6 * R);
    P.vz[a] += -600 * (P.z[a] - 2.6 * R);
  }
  sc.add_model("contact/hertz_mindlin");
  sc.add_model("contact/epsd_rolling");
  sc.start(5e-7);
  auto momentum = [&](int d) {
    double s = 0;
    const auto& v = d == 0 ? P.vx : d == 1 ? P.vy : P.vz;
    for (std::size_t a = 0; a < P.size(); ++a) s += P.mass[a] * v[a];
    return s;
  };
  const double p0[3] = {momentum(0), momentum(1), momentum(2)};
  double scale = 0;
  for (std::size_t a = 0; a < P.size(); ++a) scale += P.mass[a] * 1.0;
  std::size_t max_contacts = 0;
  double worst = 0;
  for (int k = 0; k < 6000; ++k) {
    sc.step();
    double sum[3] = {0, 0, 0}, mag = 0;
    for (std::size_t a = 0; a < P.size(); ++a) {
      sum[0] += P.fx[a]; sum[1] += P.fy[a]; sum[2] += P.fz[a];
      mag += std::fabs(P.fx[a]) + std::fabs(P.fy[a]) + std::fabs(P.fz[a]);
    }
    if (mag > 0) worst = std::max(worst, (std::fabs(sum[0]) + std::fabs(sum[1]) + std::fabs(sum[2])) / mag);
    max_contacts = std::max(max_contacts, sc.engine->stats().contacts);
  }
  std::printf("max contacts %zu, worst |sum F| / sum |F| = %.2e\n", max_contacts, worst);
  EXPECT_GT(max_contacts, 10u);  // the test must have exercised contacts
  EXPECT_LT(worst, 1e-13);       // round-off only
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(momentum(d), p0[d], 1e-12 * scale);
}

TEST(Conservation, EnergyWithElasticFrictionlessContacts) {
  ct::Scene sc;
  const auto sand = sc.material("sand", {{"E", 1e8}, {"nu", 0.3}, {"restitution", 1.0},
                                         {"mu_s", 0.0}});
  lattice(sc, sand, 0.5, false, 11);
  const double lo = -1.5 * R, hi = 2 * 2.6 * R + 1.5 * R;
  sc.wall("x0", {1, 0, 0}, lo, sand);
  sc.wall("x1", {-1, 0, 0}, -hi, sand);
  sc.wall("y0", {0, 1, 0}, lo, sand);
  sc.wall("y1", {0, -1, 0}, -hi, sand);
  sc.wall("z0", {0, 0, 1}, lo, sand);
  sc.wall("z1", {0, 0, -1}, -hi, sand);
  sc.add_model("contact/hertz_mindlin");
  sc.start(1e-6);  // ~50 steps per contact at these speeds
  auto energy = [&] {
    double e = sc.engine->kinetic_energy();
    for (const auto* b : {&sc.s.pp, &sc.s.pw})
      for (std::size_t k = 0; k < b->n; ++k)
        if (b->overlap[k] > 0) e += 0.4 * b->kn[k] * b->overlap[k] * b->overlap[k];
    return e;
  };
  const double e0 = energy();
  double worst = 0;
  std::int64_t contacts = 0;
  for (int k = 0; k < 100000; ++k) {
    sc.step();
    if (k % 10 == 0) worst = std::max(worst, std::fabs(energy() / e0 - 1));
    contacts += static_cast<std::int64_t>(sc.engine->stats().contacts + sc.engine->stats().wall_contacts);
  }
  const double drift = energy() / e0 - 1;
  std::printf("energy: drift %.2e, worst excursion %.2e over 1e5 steps, %lld contact-steps\n",
              drift, worst, static_cast<long long>(contacts));
  EXPECT_GT(contacts, 10000);  // many collisions happened
  // 5e-4 (measured ~2e-6 drift, 7e-5 excursion): velocity Verlet is symplectic for this
  // conservative force, so the error is the O(dt^2) fluctuation during contacts, not a
  // secular drift; a non-conservative term (damping left on, a history leak) breaks it
  EXPECT_LT(std::fabs(drift), 5e-4);
  EXPECT_LT(worst, 5e-4);
}

}  // namespace
