// The DEM step's stability limit against its closed form (docs/speed-accuracy.md, the
// stability map). Velocity Verlet is stable for dt < 2 / omega_max. On a simple cubic
// lattice of equal touching grains the highest translational mode moves neighbours in
// opposition along each axis: omega_max^2 = (4 k_n + 8 k_t) / m, the two neighbours on the
// axis through the normal stiffness k_n = dF_n/d delta = 2 E* sqrt(R* delta) and the four
// across it through Mindlin's k_t = 8 G* sqrt(R* delta). Past it the run's own guard (the
// overlap explosion) must stop the run; below it the lattice must ride out its jiggle.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "engine_fixture.hpp"
#include "grainlab/errors.hpp"

using namespace grainlab;
namespace fs = std::filesystem;

namespace {

constexpr double kR = 0.5e-3, kSpacing = 0.99e-3, kE = 1e8, kNu = 0.22, kRho = 2670;
constexpr int kN = 5;
constexpr double kWallOverlap = 0.005e-3;  // half the pair overlap: the wall pair's R* is twice

// 5^3 grains, neighbours overlapping by 1e-5 m (2 % of r), the outer ones the walls by
// half that (R* = r there, so every contact has the same sqrt(R* delta) and stiffness),
// small random velocities to seed every mode.
json lattice_doc(double dt, const fs::path& csv) {
  std::ofstream f(csv);
  f << "id,x,y,z,radius,density,vx,vy,vz,wx,wy,wz\n";
  std::mt19937_64 rng(7);
  std::normal_distribution<double> v(0.0, 1e-3);
  int id = 1;
  const double x0 = kR - kWallOverlap;
  for (int i = 0; i < kN; ++i)
    for (int j = 0; j < kN; ++j)
      for (int k = 0; k < kN; ++k)
        f << id++ << "," << x0 + i * kSpacing << "," << x0 + j * kSpacing << "," << x0 + k * kSpacing << "," << kR
          << "," << kRho << "," << v(rng) << "," << v(rng) << "," << v(rng) << ",0,0,0\n";
  const double L = 2 * x0 + (kN - 1) * kSpacing;
  json mat = {{"E", kE}, {"nu", kNu}, {"density", kRho}, {"restitution", 0.5}, {"mu_s", 0.5}};
  json wall = mat;
  wall["mu_s"] = 0.0;
  return {{"experiment", "lattice_stability"},
          {"materials", {{"sand", mat}, {"wall", wall}}},
          {"walls", {{"cuboid", {{"lo", {0, 0, 0}}, {"hi", {L, L, L}}, {"material", "wall"}}}}},
          {"dem", {{"dt", dt}, {"allow_unsafe_dt", true}}},
          {"components",
           {{{"id", "grains"}, {"plugin", "generator/csv_import"}, {"params", {{"file", csv.string()}, {"material", "sand"}}}},
            {{"id", "hertz"}, {"plugin", "contact/hertz_mindlin"}}}},
          {"stages",
           {{{"name", "generate"}, {"components", {"grains"}}, {"until", {{"steps", 0}}}},
            {{"name", "jiggle"}, {"components", {"hertz"}}, {"until", {{"steps", 3000}}}}}},
          {"outputs", {{"checkpoint", false}}}};
}

double closed_form_limit() {
  const double delta = 2 * kR - kSpacing, Rs = kR / 2;
  const double Es = kE / (2 * (1 - kNu * kNu));
  const double Gs = kE / (4 * (2 - kNu) * (1 + kNu));
  const double kn = 2 * Es * std::sqrt(Rs * delta), kt = 8 * Gs * std::sqrt(Rs * delta);
  const double m = kRho * 4.0 / 3.0 * M_PI * kR * kR * kR;
  return 2 / std::sqrt((4 * kn + 8 * kt) / m);
}

std::string outcome(double factor) {
  const fs::path dir = fs::temp_directory_path() / ("grainlab_stability_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  try {
    test::run_into(lattice_doc(factor * closed_form_limit(), dir / "lattice.csv"), (dir / "out").string());
  } catch (const RunError& e) {
    fs::remove_all(dir);
    return e.what();
  }
  fs::remove_all(dir);
  return "";
}

}  // namespace

// Tolerance: the 5^3 lattice is finite and walled, so its highest mode lies a little below
// the infinite lattice's, and the normal and tangential damping (restitution 0.5) shift the
// limit by a few %; measured, 0.99 x the closed form ran and 1.13 x blew up. The test runs
// 0.85 x (must ride it out) and 1.2 x (must be stopped by the overlap guard, never run on).
TEST(Stability, LatticeStepLimitIsTheClosedFormOfItsHighestMode) {
  std::printf("  closed form 2/omega_max = %.4g s\n", closed_form_limit());
  EXPECT_EQ(outcome(0.85), "");
  const std::string past = outcome(1.2);
  EXPECT_NE(past.find("overlap explosion"), std::string::npos) << past;
}
