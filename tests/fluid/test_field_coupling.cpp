// The particle side of the field solvers (grainlab/fluid/field_coupling.hpp): what the
// grains hand the solver and what the solver's cells put back on them must balance, since
// the fluid feels exactly the opposite of the drag it exerts (Eq. 20) and the pressure
// gradient pushes the solids by -grad p over their volume (Eq. 23).
#include <gtest/gtest.h>

#include <omp.h>

#include <cmath>
#include <tuple>

#include "../engine/engine_fixture.hpp"
#include "grainlab/errors.hpp"
#include "grainlab/fluid/field_coupling.hpp"

using namespace grainlab;

namespace {

struct Scene {
  SimState s;
  std::unique_ptr<Component> drag;
  Scene() {
    test::add_sand(s);
    test::random_cloud(s, 300, 0.01, 0.0006, 0.05, 7);  // random velocities up to 5 cm/s
    test::cube_walls(s, 0.01);
    drag = test::make_component("drag/gidaspow", json::object(), s);
  }
  const DragLaw& law() const { return *dynamic_cast<const DragLaw*>(drag.get()); }
};

fluid::FluidCells uniform(std::size_t nc, std::array<double, 3> u, std::array<double, 3> g) {
  fluid::FluidCells f;
  f.resize(nc);
  for (int d = 0; d < 3; ++d) {
    std::fill(f.u[d].begin(), f.u[d].end(), u[d]);
    std::fill(f.gradp[d].begin(), f.gradp[d].end(), g[d]);
  }
  return f;
}

}  // namespace

TEST(FieldCoupling, DragOnTheGrainsIsWhatTheFluidLoses) {
  // sum over grains of the drag = sum over cells of (B u_f - S) V: the two sums regroup
  // the same ~10^3 piece terms, so they agree to round-off (1e-12 of the total's scale).
  Scene sc;
  fluid::FieldCoupling fc({5, 5, 5}, "/components/3");
  const auto& solid = fc.gather(sc.s, sc.law(), 1000, 1.5e-3, nullptr);
  const auto f = uniform(fc.mesh().cells(), {0.01, -0.02, 0.03}, {0, 0, 0});
  const auto total = fc.apply(sc.s, f, true);
  std::array<double, 3> cells{0, 0, 0};
  double scale = 0;
  for (std::size_t c = 0; c < fc.mesh().cells(); ++c)
    for (int d = 0; d < 3; ++d) {
      const double r = (solid.B[c] * f.u[d][c] - solid.S[d][c]) * fc.mesh().volumes()[c];
      cells[d] += r;
      scale += std::abs(r);
    }
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(total[d], cells[d], 1e-12 * scale) << "axis " << d;
  // The grains are slower than the fluid on average along z: the drag pushes them up.
  EXPECT_GT(total[2], 0.0);
}

TEST(FieldCoupling, UniformGradientPushesTheSolidVolume) {
  // Fluid moving with each grain exerts no drag (slip 0 for a grain alone in its cells
  // is not exact with cell means, so here u_f = 0 and grains at rest): the force is then
  // -grad p times the solid volume inside the mesh, to round-off (1e-12).
  Scene sc;
  for (std::size_t i = 0; i < sc.s.particles.size(); ++i)
    sc.s.particles.vx[i] = sc.s.particles.vy[i] = sc.s.particles.vz[i] = 0;
  fluid::FieldCoupling fc({4, 6, 5}, "/components/3");
  fc.gather(sc.s, sc.law(), 1000, 1.5e-3, nullptr);
  const std::array<double, 3> g{1e5, -2e5, 3e4};
  const auto total = fc.apply(sc.s, uniform(fc.mesh().cells(), {0, 0, 0}, g), true);
  double vs = 0;
  for (std::size_t c = 0; c < fc.mesh().cells(); ++c)
    vs += (1 - fc.solid().af[c]) * fc.mesh().volumes()[c];
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(total[d], -g[d] * vs, 1e-12 * std::abs(g[d]) * vs);
  // Without the gradient force, nothing.
  const auto none = fc.apply(sc.s, uniform(fc.mesh().cells(), {0, 0, 0}, g), false);
  for (int d = 0; d < 3; ++d) EXPECT_EQ(none[d], 0.0);
}

TEST(FieldCoupling, TheLastFluidFractionStartsTheNextInterval) {
  Scene sc;
  fluid::FieldCoupling fc({5, 5, 5}, "/components/3");
  fc.gather(sc.s, sc.law(), 1000, 1.5e-3, nullptr);
  const std::vector<double> before = fc.solid().af;
  EXPECT_EQ(fc.solid().af_old, before);  // first coupling: no earlier state
  // The walls close in by 1 %: the cells shrink, the same grains fill more of them.
  for (auto& w : sc.s.walls.list) w.offset += 1e-4;
  fc.gather(sc.s, sc.law(), 1000, 1.5e-3, nullptr);
  EXPECT_EQ(fc.solid().af_old, before);
  double mean_new = 0, mean_old = 0;
  for (std::size_t c = 0; c < before.size(); ++c) mean_new += fc.solid().af[c], mean_old += before[c];
  EXPECT_LT(mean_new, mean_old);
  // A checkpoint restores the mesh and that state exactly: the next gather is the same.
  const json saved = fc.save();
  for (auto& w : sc.s.walls.list) w.offset += 1e-4;
  fluid::FieldCoupling resumed({5, 5, 5}, "/components/3");
  resumed.load(saved);
  const auto& a = fc.gather(sc.s, sc.law(), 1000, 1.5e-3, nullptr);
  const auto& b = resumed.gather(sc.s, sc.law(), 1000, 1.5e-3, nullptr);
  EXPECT_EQ(a.af_old, b.af_old);
  EXPECT_EQ(a.af, b.af);
  EXPECT_EQ(a.B, b.B);
  EXPECT_EQ(fc.mesh().swept(2), resumed.mesh().swept(2));
}

TEST(FieldCoupling, CellsSmallerThanTheGrainsAreRefusedWithTheFix) {
  // 40^3 cells of 0.25 mm: a 1.2 mm grain wholly covers some of them (a_f = 0).
  Scene sc;
  fluid::FieldCoupling fc({40, 40, 40}, "/components/3");
  try {
    fc.gather(sc.s, sc.law(), 1000, 1.5e-3, nullptr);
    FAIL() << "expected a RunError";
  } catch (const RunError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("/components/3/params/cells"), std::string::npos) << m;
    EXPECT_NE(m.find("fewer, larger cells"), std::string::npos) << m;
  }
}

TEST(FieldCoupling, OneAndTwoThreadsGiveTheSameBits) {
  // Every loop writes its own piece, cell or grain from a fixed-order sum, and the total
  // force is summed in particle order afterwards: the thread count changes no bit.
  auto once = [](int threads) {
    omp_set_num_threads(threads);
    Scene sc;
    fluid::FieldCoupling fc({5, 5, 5}, "/components/3");
    fc.gather(sc.s, sc.law(), 1000, 1.5e-3, nullptr);
    const auto total = fc.apply(sc.s, uniform(fc.mesh().cells(), {0.01, -0.02, 0.03}, {1e4, 2e4, -3e4}), true);
    const auto& ext = *sc.s.particles.find_field(kExternalForce);
    return std::make_tuple(fc.solid().B, fc.solid().S[2], ext.columns[2], total);
  };
  const auto one = once(1), two = once(2);
  omp_set_num_threads(1);
  EXPECT_EQ(std::get<0>(one), std::get<0>(two));
  EXPECT_EQ(std::get<1>(one), std::get<1>(two));
  EXPECT_EQ(std::get<2>(one), std::get<2>(two));
  EXPECT_EQ(std::get<3>(one), std::get<3>(two));
}
