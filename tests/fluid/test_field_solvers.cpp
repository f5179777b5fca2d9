// The field solvers as plugins (fluid/piso_compressible, fluid/cvode_compressible), on
// particles: the sealed limit against fluid/lumped_undrained, a sphere settling to the drag
// law's terminal slip, their statistics in results.h5, a resume between two couplings, and
// the coupling-interval guard. Their cell-level numerics (Terzaghi, acoustics, Darcy) are
// tested in piso_core_tests and darcy_core_tests.
#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "../../framework/src/scheduler/checkpoint.hpp"
#include "../engine/engine_fixture.hpp"
#include "../results/h5_read.hpp"
#include "grainlab/errors.hpp"
#include "grainlab/experiment.hpp"
#include "grainlab/scheduler.hpp"

using namespace grainlab;
namespace fs = std::filesystem;

namespace {

constexpr double kPi = std::numbers::pi;

// 216 spheres of radius 0.45 mm on a 1 mm simple cubic lattice in a 6 mm cell: every cell of
// a 3^3 mesh holds 8 whole spheres (a_f uniform, 0.618), none touches a wall.
void lattice(SimState& s) {
  test::add_sand(s);
  for (int i = 0, id = 1; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      for (int k = 0; k < 6; ++k)
        s.particles.add(id++, (0.5 + i) * 1e-3, (0.5 + j) * 1e-3, (0.5 + k) * 1e-3, 0.45e-3, 2670.0, 0, 0, 0,
                        0, 0, 0, 0);
  test::cube_walls(s, 0.006);
}

struct Compressed {
  double u = 0, mass0 = 0, mass = 0, spread = 0;
};

// The cell compressed by 0.1 % in volume in 20 couplings of 1 us (walls moving in, the
// grains held), the fluid coupled after each move.
Compressed compress(const std::string& plugin, json params) {
  SimState s;
  lattice(s);
  auto drag = test::make_component("drag/gidaspow", json::object(), s);
  std::map<std::string, Component*> uses;
  if (plugin != "fluid/lumped_undrained") uses["drag"] = drag.get();
  auto c = test::make_component(plugin, std::move(params), s, uses);
  auto* f = dynamic_cast<FluidSolver*>(c.get());
  s.fluid = f;
  f->stage_begin(s);
  f->advance(s, 0.0);
  Compressed out;
  out.mass0 = s.metrics["fluid_mass"];
  const double strain = 1e-3 / 3, dt = 1e-6;  // per axis
  for (int n = 0; n < 20; ++n) {
    for (auto& w : s.walls.list) w.offset += 0.006 * strain / 2 / 20;
    s.time += dt;
    ++s.step;
    f->advance(s, dt);
  }
  out.u = f->pore_pressure();
  out.mass = s.metrics["fluid_mass"];
  out.spread = plugin == "fluid/lumped_undrained" ? 0.0 : double(s.metrics["pore_pressure_spread"]);
  return out;
}

}  // namespace

TEST(FieldSolvers, SealedCompressionGivesTheLumpedPressure) {
  // Sealed, grains fixed: the fluid mass is conserved, so its pore-volume mean pressure is
  // the lumped answer (M / V_pores - rho_f) / C_f exactly, whatever the field's shape
  // (Eq. 18 is linear): dp = K_f dV / V_pores ~ 3.7 MPa here. Tolerances, from how each
  // conserves mass: CVODE with KLU exactly (the fluxes cancel in pairs and every Newton
  // correction is an exact linear solve): mass 1e-12, u 1e-9 of dp; with SPGMR to its Krylov
  // residual (SUNDIALS' default, 0.05 of the Newton tolerance): mass 1e-7, u 1e-4 (measured
  // 1.7e-8 and 1.0e-5); PISO to its pressure
  // solve's residual (1e-10 per step): mass 1e-9, u 1e-6.
  const Compressed lumped = compress("fluid/lumped_undrained", json::object());
  const Compressed klu = compress("fluid/cvode_compressible", {{"cells", {3, 3, 3}}});
  const Compressed spgmr = compress("fluid/cvode_compressible", {{"cells", {3, 3, 3}}, {"linear_solver", "spgmr"}});
  const Compressed piso = compress("fluid/piso_compressible", {{"cells", {3, 3, 3}}});
  std::printf("  u: lumped %.9g Pa, cvode klu %.9g (spread %.3g), spgmr %.9g, piso %.9g (spread %.3g); mass "
              "change klu %.2e, spgmr %.2e, piso %.2e\n",
              lumped.u, klu.u, klu.spread, spgmr.u, piso.u, piso.spread, klu.mass / klu.mass0 - 1,
              spgmr.mass / spgmr.mass0 - 1, piso.mass / piso.mass0 - 1);
  EXPECT_GT(lumped.u, 3e6);
  EXPECT_NEAR(klu.u, lumped.u, 1e-9 * lumped.u);
  EXPECT_NEAR(spgmr.u, lumped.u, 1e-4 * lumped.u);
  EXPECT_NEAR(piso.u, lumped.u, 1e-6 * lumped.u);
  EXPECT_NEAR(klu.mass, klu.mass0, 1e-12 * klu.mass0);
  EXPECT_NEAR(spgmr.mass, spgmr.mass0, 1e-7 * spgmr.mass0);
  EXPECT_NEAR(piso.mass, piso.mass0, 1e-9 * piso.mass0);
}

namespace {

// One 0.5 mm grain settling under gravity in a sealed 10 mm box of a viscous liquid
// (mu = 1 Pa s: Re ~ 0.2), alone in one cell of a 4^3 mesh; every step a coupling.
json settling(const fs::path& csv, const std::string& plugin, int steps) {
  {
    std::ofstream f(csv);
    f << "id,x,y,z,radius,density,vx,vy,vz,wx,wy,wz\n1,0.00375,0.00375,0.00625,0.00025,2670,0,0,0,0,0,0\n";
  }
  json doc = json::parse(R"({
    "experiment": "settling",
    "materials": {"sand": {"E": 1e6, "nu": 0.22, "density": 2670, "restitution": 0.3, "mu_s": 0.3},
                  "wall": {"E": 1e6, "nu": 0.22, "density": 2670, "restitution": 0.3, "mu_s": 0.0}},
    "walls": {"cuboid": {"lo": [0, 0, 0], "hi": [0.01, 0.01, 0.01], "material": "wall"}},
    "gravity": [0, 0, -9.81],
    "dem": {"dt": 1e-5},
    "components": [
      {"id": "grain", "plugin": "generator/csv_import"},
      {"id": "hertz", "plugin": "contact/hertz_mindlin"},
      {"id": "drag", "plugin": "drag/gidaspow"},
      {"id": "liquid", "params": {"mu_f": 1.0, "cells": [4, 4, 4]}, "uses": {"drag": "drag"}}
    ],
    "stages": [{"name": "settle", "components": ["grain", "hertz", "liquid"]}]
  })");
  doc["components"][0]["params"] = {{"file", csv.string()}, {"material", "sand"}};
  doc["components"][3]["plugin"] = plugin;
  if (plugin == "fluid/piso_compressible")  // sound is irrelevant here: 6 cells per step
    doc["components"][3]["params"]["max_acoustic_courant"] = 10.0;
  doc["stages"][0]["until"] = {{"steps", steps}};
  return doc;
}

// The lattice of `lattice` settling under gravity in water onto the floor of its sealed
// 6 mm cell: the grains fall, the displaced water flows up through them (drag everywhere).
json lattice_settling(const fs::path& csv, const std::string& plugin, int steps) {
  json doc = settling(csv, plugin, steps);  // then the lattice replaces its one grain
  {
    std::ofstream f(csv);
    f << "id,x,y,z,radius,density,vx,vy,vz,wx,wy,wz\n";
    for (int i = 0, id = 1; i < 6; ++i)
      for (int j = 0; j < 6; ++j)
        for (int k = 0; k < 6; ++k)
          f << id++ << "," << (0.5 + i) * 1e-3 << "," << (0.5 + j) * 1e-3 << "," << (0.5 + k) * 1e-3
            << ",0.00045,2670,0,0,0,0,0,0\n";
  }
  doc["components"][0]["params"]["file"] = csv.string();
  doc["walls"]["cuboid"]["hi"] = {0.006, 0.006, 0.006};
  doc["components"][3]["params"] = {{"cells", {3, 3, 3}}};
  if (plugin == "fluid/piso_compressible") doc["components"][3]["params"]["max_acoustic_courant"] = 10.0;
  doc["dem"]["dt"] = 2e-6;
  doc["components"][3]["every"] = {{"steps", 5}};
  return doc;
}

fs::path fresh(const std::string& tag) {
  auto p = fs::temp_directory_path() / ("grainlab_field_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}

void run(const json& doc, const fs::path& out, const std::string& resume = "",
         std::vector<std::int64_t> at = {}) {
  test::run_into(doc, out.string(), resume, std::move(at));
}

// The drag law's slip w at which its drag V_p beta(a_f, d, w) / (1 - a_f) w carries
// `load` (N), by bisection.
double terminal_slip(double a_f, double d, double load, double mu) {
  SimState s;
  auto c = test::make_component("drag/gidaspow", json::object(), s);
  const auto* law = dynamic_cast<DragLaw*>(c.get());
  const double vp = kPi * d * d * d / 6, weight = load;
  auto force = [&](double w) {
    double af[1] = {a_f}, dp[1] = {d}, sl[1] = {w}, b[1] = {0};
    law->beta(DragInput{af, dp, sl, 1000.0, mu}, b);
    return vp * b[0] / (1 - a_f) * w;
  };
  double lo = 0, hi = 1;
  for (int i = 0; i < 200; ++i) {
    const double m = 0.5 * (lo + hi);
    (force(m) < weight ? lo : hi) = m;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

TEST(FieldSolvers, PisoSphereSettlesAtTheDragLawsTerminalSlip) {
  // After 0.03 s (800 drag relaxation times m / c = 3.7e-5 s, five viscous spin-ups of the
  // fluid over a cell, h^2 rho / mu = 6e-3 s) the grain and its cell's fluid move steadily:
  // the slip v_p - u_f(cell) is the drag law's terminal slip. Tolerance 1e-4: the transient
  // left is far smaller, and the slip in beta lags one step (1e-5 s) behind a steady state.
  // The grain itself falls faster than the slip by the fluid it drags along in its cell
  // (unresolved CFD-DEM: the cell's fluid is the grain's surroundings), printed.
  const fs::path csv = fs::temp_directory_path() / ("grainlab_settling_" + std::to_string(::getpid()) + ".csv");
  const fs::path out = fresh("settle");
  json doc = settling(csv, "fluid/piso_compressible", 3000);
  doc["outputs"] = {{"snapshots_every_steps", 3000}};
  run(doc, out);
  const json ck = detail::read_checkpoint((out / "checkpoint_0_settle.cbor").string());
  const double vz = ck.at("particles").at("vz").at(0).get<double>();
  rt::File f((out / "results.h5").string());
  ASSERT_TRUE(rt::exists(f.id, "/snapshots/00000/fluid/cells/fluid_velocity"));  // at step 3000
  const auto uf = rt::read<double>(f.id, "/snapshots/00000/fluid/cells/fluid_velocity");
  const auto af = rt::read<double>(f.id, "/snapshots/00000/fluid/cells/fluid_fraction");
  const std::size_t c = 1 + 4 * (1 + 4 * 2);  // the grain's cell (1, 1, 2)
  const auto gp = rt::read<double>(f.id, "/snapshots/00000/fluid/cells/pressure_gradient");
  const double slip = uf[3 * c + 2] - vz;
  // The drag carries the weight less the pressure-gradient force -V_p dp/dz (Eq. 23): the
  // cell's fluid, pushed down by the grain's drag, carries the weight to the walls by a
  // pressure gradient that the grain feels too (0.15 % of the weight here).
  const double vp = kPi * 0.5e-3 * 0.5e-3 * 0.5e-3 / 6, weight = 2670 * vp * 9.81;
  const double load = weight + vp * gp[3 * c + 2];
  const double expect = terminal_slip(af[c], 0.5e-3, load, 1.0);
  std::printf("  grain vz %.6g m/s, cell fluid %.6g m/s, slip %.6g, drag law's terminal slip %.6g (a_f %.6f, "
              "gradient force / weight %.3g)\n",
              vz, uf[3 * c + 2], slip, expect, af[c], -vp * gp[3 * c + 2] / weight);
  EXPECT_LT(vz, 0.0);
  EXPECT_NEAR(slip, expect, 1e-4 * expect);
  fs::remove(csv);
  fs::remove_all(out);
}

TEST(FieldSolvers, StatisticsPerCouplingAndResumeBetweenCouplings) {
  // The lattice settling in water, both solvers coupled every 5 steps (10 us):
  // /series/fluid_liquid has one row per coupling with
  // the solver's statistics; a run resumed at step 1003 (between two couplings) ends in
  // exactly the uninterrupted run's state (positions, velocities, the fluid's cells). The
  // fluid's first stage follows one without it, and a second stage with it follows (the
  // resume at 1003 is inside that one).
  for (const std::string plugin : {"fluid/piso_compressible", "fluid/cvode_compressible"}) {
    SCOPED_TRACE(plugin);
    const fs::path csv = fs::temp_directory_path() / ("grainlab_settling_r_" + std::to_string(::getpid()) + ".csv");
    json doc = lattice_settling(csv, plugin, 600);
    // A stage without the fluid first: its end checkpoint saves the fluid before it has
    // ever coupled. A second stage with the fluid after: its start couples with dt = 0.
    doc["stages"].insert(doc["stages"].begin(), json{{"name", "rest"}, {"components", {"grain", "hertz"}},
                                                     {"until", {{"steps", 10}}}});
    // the grains exist after "rest": the fluid's first stage must not generate them again
    // (a second generation added the same 216 ids again; the scheduler now refuses it)
    auto& first = doc["stages"][1]["components"];
    first.erase(std::remove(first.begin(), first.end(), json("grain")), first.end());
    json more = doc["stages"][1];
    more["name"] = "settle_more";
    more["components"] = {"hertz", "liquid"};  // the grains are there already
    more["until"] = {{"steps", 1400}};
    doc["stages"].push_back(more);
    const fs::path a = fresh("whole"), b = fresh("resumed");
    run(doc, a, "", {1003});
    ASSERT_TRUE(fs::exists(a / "checkpoint_step1003.cbor"));
    run(doc, b, (a / "checkpoint_step1003.cbor").string());
    const json ea = detail::read_checkpoint((a / "checkpoint_2_settle_more.cbor").string());
    const json eb = detail::read_checkpoint((b / "checkpoint_2_settle_more.cbor").string());
    EXPECT_EQ(ea.at("particles"), eb.at("particles"));
    EXPECT_EQ(ea.at("components"), eb.at("components"));
    rt::File f((a / "results.h5").string());
    const std::string col = plugin == "fluid/piso_compressible" ? "pressure_iterations_1" : "steps";
    const auto rows = rt::read<double>(f.id, "/series/fluid_liquid/" + col);
    EXPECT_EQ(rows.size(), (600u / 5 + 1) + (1400u / 5 + 1));  // each stage's start and one per 5 steps
    fs::remove(csv);
    fs::remove_all(a);
    fs::remove_all(b);
  }
}

TEST(FieldSolvers, CouplingPastTheAcousticLimitStopsPisoNotTheDarcySolver) {
  // The lattice in water coupled every 10 us over 2 mm cells: acoustic Courant number 7.5.
  // PISO at its default limit (2) stops at the first coupling with the fix; the Darcy
  // solver has no acoustic limit (it neglects the fluid's inertia) and runs, its CVODE
  // steps far above the explicit diffusion limit.
  const fs::path csv = fs::temp_directory_path() / ("grainlab_settling_g_" + std::to_string(::getpid()) + ".csv");
  json doc = lattice_settling(csv, "fluid/piso_compressible", 200);
  doc["components"][3]["params"].erase("max_acoustic_courant");
  const fs::path out = fresh("guard");
  try {
    run(doc, out);
    FAIL() << "expected a RunError";
  } catch (const RunError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("/components/3/every"), std::string::npos) << m;
    EXPECT_NE(m.find("couple more often"), std::string::npos) << m;
  }
  fs::remove_all(out);
  run(lattice_settling(csv, "fluid/cvode_compressible", 200), out);
  rt::File f((out / "results.h5").string());
  const auto h = rt::read<double>(f.id, "/series/fluid_liquid/last_step");
  const auto lim = rt::read<double>(f.id, "/series/fluid_liquid/explicit_limit");
  ASSERT_GT(h.size(), 2u);
  std::printf("  cvode: last step %.3e s, explicit limit %.3e s, acoustic cell time %.3e s\n", h.back(), lim.back(),
              0.002 / 1507.56);
  EXPECT_GT(h.back(), 100 * lim.back());
  EXPECT_GT(h.back(), 0.002 / 1507.56);  // and longer than sound takes across a cell
  fs::remove(csv);
  fs::remove_all(out);
}
