// generator/lattice: the counts, the nearest-neighbour distance, the placement in the cell,
// the seeded jitter, the errors, and the contacts the engine finds (12 per interior sphere
// of an fcc lattice whose neighbours overlap).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "../engine/engine_fixture.hpp"
#include "grainlab/errors.hpp"

using namespace grainlab;
using namespace grainlab::test;

namespace {

constexpr double kD = 1e-3;  // diameter, m
constexpr double kL = 0.02;  // cube side, m

// A cube cell [0, kL]^3 with sand, filled by generator/lattice with `params`.
void fill(SimState& s, json params) {
  add_sand(s, 1e8, 0.5);
  cube_walls(s, kL);
  auto c = make_component("generator/lattice", std::move(params), s);
  dynamic_cast<Generator&>(*c).generate(s);
}

json lattice(const std::string& packing, std::array<int, 3> n, double spacing, double jitter = 0) {
  return json{{"packing", packing}, {"count", {n[0], n[1], n[2]}}, {"diameter", kD},
              {"spacing", spacing}, {"jitter", jitter}, {"material", "sand"}};
}

double dist(const Particles& P, std::size_t a, std::size_t b) {
  return std::hypot(P.x[a] - P.x[b], P.y[a] - P.y[b], P.z[a] - P.z[b]);
}

// Neighbours of every particle closer than `cut` (brute force: the scenes are small).
std::vector<int> neighbours_within(const Particles& P, double cut) {
  std::vector<int> n(P.size(), 0);
  for (std::size_t a = 0; a < P.size(); ++a)
    for (std::size_t b = a + 1; b < P.size(); ++b)
      if (dist(P, a, b) < cut) { ++n[a]; ++n[b]; }
  return n;
}

std::string error_of(json params) {
  try {
    SimState s;
    fill(s, std::move(params));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// An engine on the lattice in `s` with `models`, after one step of 1 us.
std::unique_ptr<DemEngine> one_step(SimState& s, const Models& models) {
  s.dt = 1e-6;
  auto engine = std::make_unique<DemEngine>(s, EngineOptions{});
  engine->set_contact_models(models.list());
  engine->setup_forces();
  engine->step();
  return engine;
}

}  // namespace

TEST(Lattice, Counts) {
  SimState fcc, sc;
  fill(fcc, lattice("fcc", {3, 4, 5}, 1.05));
  fill(sc, lattice("simple_cubic", {3, 4, 5}, 1.05));
  EXPECT_EQ(fcc.particles.size(), 4u * 3 * 4 * 5);
  EXPECT_EQ(sc.particles.size(), 3u * 4 * 5);
  // ids 1..N, one material, one radius
  for (std::size_t a = 0; a < fcc.particles.size(); ++a) {
    EXPECT_EQ(fcc.particles.id[a], static_cast<std::int64_t>(a + 1));
    EXPECT_DOUBLE_EQ(fcc.particles.radius[a], 0.5 * kD);
  }
}

TEST(Lattice, NearestNeighbourDistanceAndCoordination) {
  for (double spacing : {0.999, 1.05}) {
    for (std::string packing : {"fcc", "simple_cubic"}) {
      SimState s;
      fill(s, lattice(packing, {4, 4, 4}, spacing));
      const auto& P = s.particles;
      double dmin = std::numeric_limits<double>::max();
      for (std::size_t a = 0; a < P.size(); ++a)
        for (std::size_t b = a + 1; b < P.size(); ++b) dmin = std::min(dmin, dist(P, a, b));
      EXPECT_NEAR(dmin, spacing * kD, 1e-12) << packing << " spacing " << spacing;
      // the most neighbours at the nearest distance: 12 (fcc) or 6 (sc) in the interior,
      // and the next shell (a = sqrt(2) x nearest in fcc, sqrt(2) in sc) is well apart
      const auto n = neighbours_within(P, spacing * kD * 1.01);
      EXPECT_EQ(*std::max_element(n.begin(), n.end()), packing == "fcc" ? 12 : 6) << packing;
    }
  }
}

TEST(Lattice, CentredInTheCell) {
  SimState s;
  fill(s, lattice("fcc", {5, 6, 7}, 1.0));
  const auto& P = s.particles;
  const double a = std::sqrt(2.0) * kD;
  const auto [xlo, xhi] = std::minmax_element(P.x.begin(), P.x.end());
  const auto [zlo, zhi] = std::minmax_element(P.z.begin(), P.z.end());
  EXPECT_NEAR(*xlo + *xhi, kL, 1e-12);
  EXPECT_NEAR(*zlo + *zhi, kL, 1e-12);
  EXPECT_NEAR(*xhi - *xlo, 4.5 * a, 1e-12);
  EXPECT_NEAR(*zhi - *zlo, 6.5 * a, 1e-12);
}

TEST(Lattice, JitterIsSeededAndBounded) {
  SimState plain, a, b, c;
  fill(plain, lattice("fcc", {3, 3, 3}, 1.05));
  auto p = lattice("fcc", {3, 3, 3}, 1.05, 0.02);
  fill(a, p);
  fill(b, p);
  p["seed"] = 7;
  fill(c, p);
  bool differs = false;
  double largest = 0;
  for (std::size_t k = 0; k < a.particles.size(); ++k) {
    EXPECT_EQ(a.particles.x[k], b.particles.x[k]);
    EXPECT_EQ(a.particles.z[k], b.particles.z[k]);
    differs |= a.particles.x[k] != c.particles.x[k];
    for (auto m : {&Particles::x, &Particles::y, &Particles::z})
      largest = std::max(largest, std::abs((a.particles.*m)[k] - (plain.particles.*m)[k]));
  }
  EXPECT_TRUE(differs) << "another seed, the same jitter";
  EXPECT_LE(largest, 0.02 * kD);
  EXPECT_GT(largest, 0.01 * kD);
}

TEST(Lattice, EngineFindsTwelveContactsPerInteriorFccSphere) {
  // Neighbours at 0.999 d overlap by 1e-3 d: every nearest-neighbour pair is a contact,
  // nothing touches the walls (the lattice is centred with room to spare).
  SimState s;
  fill(s, lattice("fcc", {5, 5, 5}, 0.999));
  const auto models = make_models(s, true);
  const auto stepped = one_step(s, models);
  DemEngine& engine = *stepped;
  const auto& P = s.particles;
  const auto expected = neighbours_within(P, kD);
  std::size_t pairs = 0;
  for (int k : expected) pairs += static_cast<std::size_t>(k);
  pairs /= 2;
  EXPECT_EQ(engine.stats().contacts, pairs);
  EXPECT_EQ(engine.stats().wall_contacts, 0u);
  // The engine's batch, per particle: each sphere's contacts as the geometry has them, 12
  // for every sphere whose neighbours are all present.
  ASSERT_EQ(s.pp.n, pairs);
  std::vector<int> found(P.size(), 0);
  for (std::size_t k = 0; k < s.pp.n; ++k) { ++found[s.pp.i[k]]; ++found[s.pp.j[k]]; }
  const double a = std::sqrt(2.0) * 0.999 * kD;
  double lo[3] = {1e9, 1e9, 1e9}, hi[3] = {-1e9, -1e9, -1e9};
  for (std::size_t q = 0; q < P.size(); ++q) {
    const double c[3] = {P.x[q], P.y[q], P.z[q]};
    for (int ax = 0; ax < 3; ++ax) { lo[ax] = std::min(lo[ax], c[ax]); hi[ax] = std::max(hi[ax], c[ax]); }
  }
  int interior = 0;
  for (std::size_t q = 0; q < P.size(); ++q) {
    const double c[3] = {P.x[q], P.y[q], P.z[q]};
    bool inside = true;
    for (int ax = 0; ax < 3; ++ax) inside &= c[ax] > lo[ax] + 0.25 * a && c[ax] < hi[ax] - 0.25 * a;
    EXPECT_EQ(found[q], expected[q]) << "particle id " << P.id[q];
    if (inside) {
      ++interior;
      EXPECT_EQ(found[q], 12) << "interior particle id " << P.id[q];
    }
  }
  EXPECT_EQ(interior, 256);  // of 500: the fcc sites at least a/2 inside every face
  // 500 spheres, 2430 pairs (counted independently from the ideal lattice sites); a bulk
  // sphere has 12 of them, one on a face 8 or fewer
  EXPECT_EQ(pairs, 2430u);
}

TEST(Lattice, NoContactsAboveUnitSpacing) {
  SimState s;
  fill(s, lattice("fcc", {4, 4, 4}, 1.05));
  const auto models = make_models(s, false);
  const auto stepped = one_step(s, models);
  DemEngine& engine = *stepped;
  EXPECT_EQ(engine.stats().contacts, 0u);
  EXPECT_GT(engine.stats().pairs, 0u);  // the skin still lists the neighbours
}

TEST(Lattice, BadInputNamesTheParameter) {
  // too large for the 20 mm cell: 20 fcc cells of 1.41 mm
  EXPECT_NE(error_of(lattice("fcc", {20, 2, 2}, 1.0)).find("/components/0/params/count"), std::string::npos)
      << error_of(lattice("fcc", {20, 2, 2}, 1.0));
  auto p = lattice("fcc", {2, 2, 2}, 1.0);
  p["material"] = "granite";
  EXPECT_NE(error_of(p).find("/material: unknown material 'granite'"), std::string::npos) << error_of(p);
  p = lattice("fcc", {2, 2, 2}, 0.5);
  EXPECT_NE(error_of(p).find("/spacing"), std::string::npos) << error_of(p);
  p = lattice("hexagonal", {2, 2, 2}, 1.0);
  EXPECT_NE(error_of(p).find("/packing"), std::string::npos) << error_of(p);
  p = lattice("fcc", {2, 0, 2}, 1.0);
  EXPECT_NE(error_of(p).find("/count"), std::string::npos) << error_of(p);
  p = lattice("fcc", {2, 2, 2}, 1.0);
  p["count"] = {2, 2};
  EXPECT_NE(error_of(p).find("/count"), std::string::npos) << error_of(p);
  p = lattice("fcc", {2, 2, 2}, 1.0);
  p.erase("diameter");
  EXPECT_NE(error_of(p).find("/diameter"), std::string::npos) << error_of(p);
  // no cuboid cell (a scene without all six walls) and no box: asks for lo and hi
  SimState s;
  add_sand(s);
  cube_walls(s, kL);
  s.walls.cell.present = false;
  auto c = make_component("generator/lattice", lattice("fcc", {2, 2, 2}, 1.0), s);
  try {
    dynamic_cast<Generator&>(*c).generate(s);
    ADD_FAILURE() << "no error without a cell";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/lo"), std::string::npos) << e.what();
  }
}
