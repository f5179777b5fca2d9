// servo/wall_force: a lid plane pressed onto one grain resting on a floor (no gravity)
// until the grain pushes on it with the target force F. At rest both contacts carry F, so
// the floor feels it too and the grain's overlap with each plane is Hertz's
// d = (F / K)^(2/3), K = (4/3) E* sqrt(R): the grain's centre sits at R - d. Tolerances:
// 1e-6 F on the forces (the servo closes 5 % of the gap per step; 0.05 s is ~100 of the
// damped grain's periods), 1e-4 d on the overlap (the same, through d ~ F^(2/3)).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "../results/h5_read.hpp"
#include "engine_fixture.hpp"

using namespace grainlab;
namespace fs = std::filesystem;

TEST(WallForce, ALidServoedToAForceSqueezesAGrainToHertzsOverlap) {
  const double R = 1e-3, rho = 2500, E = 1e7, nu = 0.3, F = 0.05;
  const fs::path dir = fs::temp_directory_path() / ("grainlab_wf_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  {
    std::ofstream csv(dir / "one.csv");
    csv << "id,x,y,z,radius,density,vx,vy,vz,wx,wy,wz\n1,0,0," << R << "," << R << "," << rho << ",0,0,0,0,0,0\n";
  }
  json doc = {
      {"experiment", "lid"},
      {"materials", {{"sand", {{"E", E}, {"nu", nu}, {"density", rho}, {"restitution", 0.3}, {"mu_s", 0.5}}}}},
      {"walls",
       {{"planes",
         {{{"name", "floor"}, {"point", {0, 0, 0}}, {"normal", {0, 0, 1}}, {"material", "sand"}},
          {{"name", "lid"}, {"point", {0, 0, 2 * R + 1e-4}}, {"normal", {0, 0, -1}}, {"material", "sand"}}}}}},
      {"dem", {{"dt", 1e-6}}},
      {"components",
       {{{"id", "grain"}, {"plugin", "generator/csv_import"}, {"params", {{"file", (dir / "one.csv").string()}}}},
        {{"id", "hertz"}, {"plugin", "contact/hertz_mindlin"}},
        {{"id", "press"}, {"plugin", "servo/wall_force"},
         {"params", {{"wall", "lid"}, {"force", F}, {"max_speed", 0.05}}}},
        {{"id", "ts"}, {"plugin", "sink/time_series"}, {"every", {{"steps", 1000}}},
         {"params", {{"metrics", "wall_normal_force_lid, wall_force_floor_z"}}}}}},
      {"stages", {{{"name", "press"}, {"components", {"grain", "hertz", "press", "ts"}}, {"until", {{"time", 0.05}}}}}},
      {"outputs", {{"checkpoint", false}}}};
  test::run_into(doc, (dir / "out").string());
  rt::File f((dir / "out" / "results.h5").string());
  const auto lid = rt::read<double>(f.id, "/series/time_series/wall_normal_force_lid");
  const auto floor = rt::read<double>(f.id, "/series/time_series/wall_force_floor_z");
  ASSERT_GT(lid.size(), 10u);
  EXPECT_NEAR(lid.back(), F, 1e-6 * F);
  EXPECT_NEAR(floor.back(), -F, 1e-6 * F);  // the force on the floor, along -z
  const auto z = rt::read<double>(f.id, "/snapshots/00000/position");
  const double estar = E / (2 * (1 - nu * nu)), K = 4.0 / 3.0 * estar * std::sqrt(R);
  const double d = std::pow(F / K, 2.0 / 3.0);
  std::printf("lid force %.9g N, floor %.9g N (target %g); overlap %.6e m vs Hertz %.6e m\n", lid.back(),
              -floor.back(), F, R - z[2], d);
  EXPECT_NEAR(R - z[2], d, 1e-4 * d);
  fs::remove_all(dir);
}
