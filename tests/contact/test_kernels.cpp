// Contact kernels on hand-made batches (no engine): exact values of one evaluation,
// history rotation, error messages, slicing independence, time-step estimates,
// and the linear spring-dashpot's restitution and duration.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "contact_fixture.hpp"
#include "grainlab/simd.hpp"

namespace {

using grainlab::ContactBatch;

// Flat arrays behind a ContactBatch.
struct Owned {
  std::size_t n;
  std::vector<std::uint32_t> i, j;
  std::vector<std::uint16_t> pt;
  std::vector<double> nx, ny, nz, ov, reff, meff, vx, vy, vz, wx, wy, wz;
  std::vector<double> fn, ftx, fty, ftz, mx, my, mz, kn;
  std::vector<std::vector<double>> hist;
  explicit Owned(std::size_t n_, std::size_t cols = 6)
      : n(n_), i(n_), j(n_), pt(n_, 0), nx(n_), ny(n_), nz(n_, 1), ov(n_), reff(n_, 5e-4),
        meff(n_, 1e-5), vx(n_), vy(n_), vz(n_), wx(n_), wy(n_), wz(n_), fn(n_), ftx(n_),
        fty(n_), ftz(n_), mx(n_), my(n_), mz(n_), kn(n_), hist(cols, std::vector<double>(n_)) {}
  ContactBatch bind(const grainlab::Particles* p, double dt, std::size_t nmat = 1) {
    ContactBatch b;
    b.n = n; b.dt = dt; b.n_materials = nmat; b.particles = p;
    b.i = i; b.j = j; b.pair_type = pt;
    b.nx = nx; b.ny = ny; b.nz = nz; b.overlap = ov; b.reff = reff; b.meff = meff;
    b.vx = vx; b.vy = vy; b.vz = vz; b.wrx = wx; b.wry = wy; b.wrz = wz;
    b.fn = fn; b.ftx = ftx; b.fty = fty; b.ftz = ftz; b.mx = mx; b.my = my; b.mz = mz; b.kn = kn;
    for (auto& h : hist) b.history.emplace_back(h);
    return b;
  }
  void zero_outputs() {
    for (auto* v : {&fn, &ftx, &fty, &ftz, &mx, &my, &mz, &kn}) std::fill(v->begin(), v->end(), 0.0);
  }
};

// n touching pairs (particles 2k, 2k + 1) in random directions, speeds and spins, with
// random springs: some stick, some slide, some roll on their cap.
Owned random_batch(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  Owned o(n);
  for (std::size_t k = 0; k < n; ++k) {
    o.i[k] = 2 * k; o.j[k] = 2 * k + 1;
    double x = u(rng), y = u(rng), z = u(rng), l = std::sqrt(x * x + y * y + z * z);
    o.nx[k] = x / l; o.ny[k] = y / l; o.nz[k] = z / l;
    o.ov[k] = 1e-6 * (1.01 + u(rng));  // all touching, as the engine hands them
    o.vx[k] = u(rng); o.vy[k] = u(rng); o.vz[k] = u(rng);
    o.wx[k] = 100 * u(rng); o.wy[k] = 100 * u(rng); o.wz[k] = 100 * u(rng);
    for (auto& h : o.hist) h[k] = 1e-7 * u(rng);
  }
  return o;
}

const ct::json kSand = {{"E", 1e8}, {"nu", 0.3}, {"restitution", 0.5}, {"mu_s", 0.4},
                        {"mu_r", 0.3}, {"eta_r", 0.2}, {"beta_r", 0.3}};

TEST(Kernels, OneHertzEvaluationIsExact) {
  ct::Scene sc;
  sc.material("sand", kSand);
  sc.material("wall", {{"E", 2e8}, {"nu", 0.25}, {"restitution", 0.8}, {"mu_s", 0.0},
                       {"mu_r", 0.0}, {"eta_r", 0.0}});
  auto hm = ct::make_model("contact/hertz_mindlin", ct::json::object(), sc.s);
  hm.m->materials_changed(sc.s.materials, sc.s.walls);
  Owned o(2);
  o.pt = {0, 1};  // sand-sand, sand-wall
  o.ov = {1e-6, 1e-6};
  o.vz = {-0.1, -0.1};
  o.vx = {1e-3, 1e-3};
  auto b = o.bind(&sc.s.particles, 1e-7, 2);
  hm.m->compute(b, 0);
  const double Es = ct::e_star(1e8, 0.3, 1e8, 0.3);
  const double knx = 4.0 / 3.0 * Es * std::sqrt(5e-4 * 1e-6);
  EXPECT_DOUBLE_EQ(o.kn[0], knx);
  const double le = std::log(0.5), beta = le / std::sqrt(le * le + M_PI * M_PI);
  const double gn = -2 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(2 * Es * std::sqrt(5e-4 * 1e-6) * 1e-5);
  EXPECT_NEAR(o.fn[0], knx * 1e-6 + gn * 0.1, 1e-12 * o.fn[0]);
  // sand-wall: mu_s = sqrt(0.4 * 0) = 0, so no tangential force; E* from both materials
  EXPECT_DOUBLE_EQ(o.kn[1], 4.0 / 3.0 * ct::e_star(1e8, 0.3, 2e8, 0.25) * std::sqrt(5e-10));
  EXPECT_EQ(o.ftx[1], 0.0);
  EXPECT_NE(o.ftx[0], 0.0);
}

TEST(Kernels, HistoryRotationProjectOrRescale) {
  // A spring of 1e-8 m along x, the contact plane tilted by 30 degrees, no sliding
  // (mu large), no relative motion: LIGGGHTS projects (length x cos 30), the rescale
  // option keeps the length.
  for (const char* mode : {"project", "project_rescale"}) {
    ct::Scene sc;
    ct::json sand = kSand;
    sand["mu_s"] = 10.0;
    sc.material("sand", sand);
    auto hm = ct::make_model("contact/hertz_mindlin", {{"history_rotation", mode}}, sc.s);
    hm.m->materials_changed(sc.s.materials, sc.s.walls);
    Owned o(1);
    const double th = M_PI / 6;
    o.nx = {std::sin(th)}; o.nz = {std::cos(th)}; o.ov = {1e-6};
    o.hist[0][0] = 1e-8;
    auto b = o.bind(&sc.s.particles, 1e-7);
    hm.m->compute(b, 0);
    const double len = std::hypot(o.hist[0][0], o.hist[1][0], o.hist[2][0]);
    const double dot = o.hist[0][0] * o.nx[0] + o.hist[2][0] * o.nz[0];
    EXPECT_NEAR(dot, 0.0, 1e-22);  // in the tangent plane
    EXPECT_NEAR(len, std::string(mode) == "project" ? 1e-8 * std::cos(th) : 1e-8, 1e-20) << mode;
  }
}

TEST(Kernels, MaterialErrorsNameThePointer) {
  ct::Scene sc;
  sc.material("sand", {{"E", 1e8}, {"nu", 0.3}, {"restitution", 0.5}});
  auto hm = ct::make_model("contact/hertz_mindlin", ct::json::object(), sc.s);
  try {
    hm.m->materials_changed(sc.s.materials, sc.s.walls);
    FAIL();
  } catch (const grainlab::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/materials/sand/mu_s"), std::string::npos) << e.what();
  }
  sc.s.materials.props[0]["mu_s"] = 0.5;
  sc.s.materials.props[0]["restitution"] = 0.0;  // the perfectly plastic limit: allowed
  EXPECT_NO_THROW(hm.m->materials_changed(sc.s.materials, sc.s.walls));
  sc.s.materials.props[0]["restitution"] = 1.0000001;  // numbers as given, not to_string's
  try {
    hm.m->materials_changed(sc.s.materials, sc.s.walls);
    FAIL();
  } catch (const grainlab::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/materials/sand/restitution: 1.0000001 is outside [0, 1]"), std::string::npos)
        << e.what();
  }
  sc.s.materials.props[0]["restitution"] = 0.5;
  sc.s.materials.props[0]["mu_s"] = -1e-9;
  try {
    hm.m->materials_changed(sc.s.materials, sc.s.walls);
    FAIL();
  } catch (const grainlab::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/materials/sand/mu_s: -1e-09 is outside [0, inf)"), std::string::npos)
        << e.what();
  }
  sc.s.materials.props[0]["mu_s"] = 0.5;
  auto ep = ct::make_model("contact/epsd_rolling", {{"stiffness", "epsd3"}}, sc.s);
  sc.s.materials.props[0]["restitution"] = 0.5;
  sc.s.materials.props[0]["mu_r"] = 0.3;
  sc.s.materials.props[0]["eta_r"] = 0.1;
  try {  // epsd3 needs beta_r
    ep.m->materials_changed(sc.s.materials, sc.s.walls);
    FAIL();
  } catch (const grainlab::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/materials/sand/beta_r"), std::string::npos);
  }
}

TEST(Kernels, RollingStiffnessSettings) {
  // k_r / (k_n R*^2): epsd 2.25 mu_r^2, epsd3 beta_r mu_r^2, coefficient c_r. Recovered from
  // one step of the spring: M = k_r w dt.
  ct::Scene sc;
  sc.material("sand", kSand);
  sc.sphere(0, {0, 0, 0}, 1e-3, 2500, 0);
  sc.sphere(1, {2e-3, 0, 0}, 1e-3, 2500, 0);
  auto ratio = [&](ct::json p) {
    auto ep = ct::make_model("contact/epsd_rolling", p, sc.s);
    ep.m->materials_changed(sc.s.materials, sc.s.walls);
    Owned o(1);
    o.i = {0}; o.j = {1}; o.ov = {1e-6}; o.reff = {5e-4};
    o.kn = {1000.0}; o.fn = {1.0};  // as if written by a normal model
    o.wx = {1e-3};                   // rolling, tiny: below mobilisation
    auto b = o.bind(&sc.s.particles, 1e-6);
    ep.m->compute(b, 0);
    return o.hist[0][0] / (1e-3 * 1e-6) / (1000.0 * 5e-4 * 5e-4);
  };
  EXPECT_NEAR(ratio({{"stiffness", "epsd"}}), 2.25 * 0.09, 1e-12);
  EXPECT_NEAR(ratio({{"stiffness", "epsd3"}}), 0.3 * 0.09, 1e-12);
  EXPECT_NEAR(ratio({{"stiffness", "coefficient"}, {"c_r", 0.3}}), 0.3, 1e-12);
}

TEST(Kernels, SlicedBatchGivesTheSameResults) {
  // The engine calls each model on consecutive slices of a step's contacts (from several
  // threads). Each contact is independent, so the whole batch at once and the batch in
  // slices of 37 pairs must agree bitwise, three steps running (history included).
  ct::Scene sc;
  sc.material("sand", kSand);
  const std::size_t n = 20000;
  for (std::size_t a = 0; a < 2 * n; ++a) sc.sphere(a, {0, 0, 0}, 1e-3, 2500, 0);
  auto hm = ct::make_model("contact/hertz_mindlin", ct::json::object(), sc.s);
  auto ep = ct::make_model("contact/epsd_rolling", ct::json::object(), sc.s);
  hm.m->materials_changed(sc.s.materials, sc.s.walls);
  ep.m->materials_changed(sc.s.materials, sc.s.walls);
  auto run = [&](std::size_t slice) {
    Owned o = random_batch(n, 3);
    const ContactBatch whole = o.bind(&sc.s.particles, 1e-6);
    for (int s = 0; s < 3; ++s) {
      o.zero_outputs();
      for (std::size_t q0 = 0; q0 < n; q0 += slice) {
        const std::size_t m = std::min(slice, n - q0);
        ContactBatch b = whole;
        b.n = m;
        b.i = whole.i.subspan(q0, m); b.j = whole.j.subspan(q0, m);
        b.pair_type = whole.pair_type.subspan(q0, m);
        for (auto* f : {&b.nx, &b.ny, &b.nz, &b.overlap, &b.reff, &b.meff, &b.vx, &b.vy, &b.vz,
                        &b.wrx, &b.wry, &b.wrz})
          *f = f->subspan(q0, m);
        for (auto* f : {&b.fn, &b.ftx, &b.fty, &b.ftz, &b.mx, &b.my, &b.mz, &b.kn})
          *f = f->subspan(q0, m);
        for (auto& h : b.history) h = h.subspan(q0, m);
        hm.m->compute(b, 0);
        ep.m->compute(b, 3);
      }
    }
    return o;
  };
  const Owned a = run(n), c = run(37);
  EXPECT_EQ(a.fn, c.fn);
  EXPECT_EQ(a.ftx, c.ftx);
  EXPECT_EQ(a.mz, c.mz);
  EXPECT_EQ(a.hist, c.hist);
  EXPECT_NE(a.mz[5], 0.0);
}

TEST(Kernels, EveryVectorLevelGivesTheSameBits) {
  // The kernels run at the widest vector level the CPU has (grainlab/simd.hpp; a model
  // reads GRAINLAB_SIMD when it is made). Each lane does the scalar operations and nothing
  // is contracted into FMA, so every level must give the baseline's bits: all eight
  // Hertz-Mindlin variants and EPSD rolling, 1,003 pairs (the odd tail takes the
  // remainder loops), two steps. Levels above this CPU's are refused, by name.
  using grainlab::SimdLevel;
  ct::Scene sc;
  sc.material("sand", kSand);
  const std::size_t n = 1003;
  for (std::size_t a = 0; a < 2 * n; ++a) sc.sphere(a, {0, 0, 0}, 1e-3, 2500, 0);
  const SimdLevel best = grainlab::simd_level_supported();
  std::printf("  this CPU: %s\n", grainlab::simd_name(best));
  auto run = [&](SimdLevel level, const ct::json& params) {
    setenv("GRAINLAB_SIMD", grainlab::simd_name(level), 1);
    auto hm = ct::make_model("contact/hertz_mindlin", params, sc.s);
    auto ep = ct::make_model("contact/epsd_rolling", ct::json::object(), sc.s);
    unsetenv("GRAINLAB_SIMD");
    hm.m->materials_changed(sc.s.materials, sc.s.walls);
    ep.m->materials_changed(sc.s.materials, sc.s.walls);
    Owned o = random_batch(n, 11);
    ContactBatch b = o.bind(&sc.s.particles, 1e-6);
    for (int s = 0; s < 2; ++s) {
      o.zero_outputs();
      hm.m->compute(b, 0);
      ep.m->compute(b, 3);
    }
    return o;
  };
  int compared = 0;
  for (bool limit : {false, true})
    for (const char* rotation : {"project", "project_rescale"})
      for (const char* cap : {"elastic", "total"}) {
        const ct::json params = {{"limit_force", limit}, {"history_rotation", rotation},
                                 {"coulomb_cap", cap}};
        const Owned base = run(SimdLevel::baseline, params);
        for (SimdLevel level : {SimdLevel::avx2, SimdLevel::avx512}) {
          if (int(level) > int(best)) continue;
          const Owned o = run(level, params);
          SCOPED_TRACE(std::string(grainlab::simd_name(level)) + " " + params.dump());
          EXPECT_EQ(o.fn, base.fn);
          EXPECT_EQ(o.ftx, base.ftx); EXPECT_EQ(o.fty, base.fty); EXPECT_EQ(o.ftz, base.ftz);
          EXPECT_EQ(o.mx, base.mx); EXPECT_EQ(o.my, base.my); EXPECT_EQ(o.mz, base.mz);
          EXPECT_EQ(o.kn, base.kn);
          EXPECT_EQ(o.hist, base.hist);
          ++compared;
        }
      }
  std::printf("  %d level-variant pairs compared bitwise\n", compared);
  if (best == SimdLevel::baseline) GTEST_SKIP() << "this CPU has no AVX2: one level only";
  // a level the CPU lacks is an error naming the variable
  if (best != SimdLevel::avx512) {
    setenv("GRAINLAB_SIMD", "avx512", 1);
    EXPECT_THROW(grainlab::simd_level(), grainlab::InputError);
  }
  setenv("GRAINLAB_SIMD", "sse5", 1);
  try {
    grainlab::simd_level();
    ADD_FAILURE() << "GRAINLAB_SIMD=sse5 accepted";
  } catch (const grainlab::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("GRAINLAB_SIMD=sse5"), std::string::npos) << e.what();
  }
  unsetenv("GRAINLAB_SIMD");
}

TEST(Kernels, CriticalTimeSteps) {
  // The paper's smallest grain (Table 1): d = 0.75 mm, 2670 kg/m^3, E = 40 GPa, nu = 0.22.
  ct::Scene sc;
  sc.material("sand", {{"E", 4e10}, {"nu", 0.22}, {"restitution", 0.87}, {"mu_s", 0.6}});
  const double r = 0.375e-3, rho = 2670;
  sc.sphere(0, {0, 0, 0}, r, rho, 0);
  sc.sphere(1, {0.01, 0, 0}, 1.25e-3, rho, 0, {0.5, 0, 0});
  auto hm = ct::make_model("contact/hertz_mindlin", ct::json::object(), sc.s);
  hm.m->materials_changed(sc.s.materials, sc.s.walls);
  const auto est = hm.m->critical_time_steps(sc.s);
  ASSERT_EQ(est.size(), 2u);
  const double G = 4e10 / (2 * 1.22);
  const double ray = M_PI * r * std::sqrt(rho / G) / (0.1631 * 0.22 + 0.8766);
  EXPECT_EQ(est[0].name, "Rayleigh");
  EXPECT_NEAR(est[0].dt / ray, 1.0, 1e-12);
  EXPECT_NEAR(est[0].dt, 5.2e-7, 0.05e-7);  // the paper's dt = 1e-7 s is 0.19 of it
  // Hertz: two smallest grains head-on at 2 x 0.5 m/s (the floor, 1 m/s, is not binding)
  const double m = ct::sphere_mass(r, rho), Es = ct::e_star(4e10, 0.22, 4e10, 0.22);
  const double th = 2.87 * std::pow((m / 2) * (m / 2) / (r / 2 * Es * Es * 1.0), 0.2);
  EXPECT_EQ(est[1].name, "Hertz");
  EXPECT_NEAR(est[1].dt / th, 1.0, 1e-12);
  // consistent with the analytic duration (2.87 is its rounded constant)
  EXPECT_NEAR(est[1].dt / ct::hertz_impact(m / 2, r / 2, Es, 1.0).t_c, 1.0, 2e-3);
}

TEST(LinearSpringDashpot, RestitutionAndDurationAreExact) {
  // Linear oscillator: t_c = pi / (w0 sqrt(1 - zeta^2)), e = exp(-pi zeta / sqrt(1-zeta^2))
  // with w0 = sqrt(k / m*), zeta = -beta. Tolerance 2e-3 at 2000 steps per contact.
  for (double e : {0.3, 0.87}) {
    ct::Scene sc;
    const auto sand = sc.material("sand", {{"E", 1e8}, {"nu", 0.3}, {"restitution", e},
                                           {"mu_s", 0.3}});
    const double R = 1e-3, v = 0.5, kn = 2e3;
    sc.sphere(1, {0, 0, R + 1e-6}, R, 2500, sand, {0.0, 0, -v});
    sc.wall("floor", {0, 0, 1}, 0.0, sand);
    sc.add_model("contact/linear_spring_dashpot", {{"kn", kn}});
    const double m = ct::sphere_mass(R, 2500);
    const double le = std::log(e), zeta = -le / std::sqrt(le * le + M_PI * M_PI);
    const double tc = M_PI / (std::sqrt(kn / m) * std::sqrt(1 - zeta * zeta));
    sc.start(tc / 2000);
    const auto est = sc.models[0].m->critical_time_steps(sc.s);
    ASSERT_EQ(est.size(), 1u);
    EXPECT_NEAR(est[0].dt, std::sqrt(m / kn), 1e-15);
    auto& P = sc.s.particles;
    const auto c = ct::collide(sc, [&] { return R - P.z[0]; }, [&] { return 0.0; }, 20000);
    ASSERT_TRUE(c.ended);
    std::printf("linear e %.2f: achieved %.5f, t_c %.4e vs %.4e\n", e, P.vz[0] / v, c.t_c, tc);
    EXPECT_NEAR(P.vz[0] / v, e, 2e-3);
    EXPECT_NEAR(c.t_c / tc, 1.0, 2e-3);
  }
}

}  // namespace
