// sink/time_series in a scene without a cell: one grain dropped on a floor plane. Before it
// lands its kinetic energy is free fall's, m g^2 t^2 / 2 (the recorded column against the
// closed form, 1e-9: velocity Verlet is exact for a constant force); once it has come to
// rest the floor carries its weight (wall_force_floor_z = -m g: the force on the wall,
// docs/results.md), and a wildcard picks every wall_force_floor_* metric.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "../results/h5_read.hpp"
#include "engine_fixture.hpp"

using namespace grainlab;
namespace fs = std::filesystem;

TEST(TimeSeries, FreeFallThenTheWeightOnTheFloor) {
  const double r = 1e-3, rho = 2500, g = 9.81, h = 5e-3;
  const fs::path dir = fs::temp_directory_path() / ("grainlab_ts_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  {
    std::ofstream csv(dir / "one.csv");
    csv << "id,x,y,z,radius,density,vx,vy,vz,wx,wy,wz\n1,0,0," << h << "," << r << "," << rho << ",0,0,0,0,0,0\n";
  }
  json doc = {
      {"experiment", "drop"},
      {"materials", {{"sand", {{"E", 1e7}, {"nu", 0.3}, {"density", rho}, {"restitution", 0.3}, {"mu_s", 0.5}}}}},
      {"walls", {{"planes", {{{"name", "floor"}, {"point", {0, 0, 0}}, {"normal", {0, 0, 1}}, {"material", "sand"}}}}}},
      {"gravity", {0, 0, -g}},
      {"dem", {{"dt", 1e-6}}},
      {"components",
       {{{"id", "grain"}, {"plugin", "generator/csv_import"}, {"params", {{"file", (dir / "one.csv").string()}}}},
        {{"id", "hertz"}, {"plugin", "contact/hertz_mindlin"}},
        {{"id", "ts"}, {"plugin", "sink/time_series"}, {"every", {{"steps", 100}}},
         {"params", {{"metrics", "kinetic_energy, wall_force_floor_*"}}}}}},
      {"stages", {{{"name", "drop"}, {"components", {"grain", "hertz", "ts"}}, {"until", {{"time", 0.3}}}}}},
      {"outputs", {{"checkpoint", false}}}};
  test::run_into(doc, (dir / "out").string());
  rt::File f((dir / "out" / "results.h5").string());
  const auto t = rt::read<double>(f.id, "/series/time_series/time");
  const auto ke = rt::read<double>(f.id, "/series/time_series/kinetic_energy");
  const auto fz = rt::read<double>(f.id, "/series/time_series/wall_force_floor_z");
  EXPECT_TRUE(rt::exists(f.id, "/series/time_series/wall_force_floor_x"));  // the wildcard's other matches
  ASSERT_GT(t.size(), 100u);
  const double m = rho * 4.0 / 3.0 * M_PI * r * r * r;
  const double t_land = std::sqrt(2 * (h - r) / g);
  int checked = 0;
  for (std::size_t k = 0; k < t.size() && t[k] < 0.9 * t_land; ++k, ++checked)
    EXPECT_NEAR(ke[k], 0.5 * m * g * g * t[k] * t[k], 1e-9 * m * g * g * t_land * t_land) << "t = " << t[k];
  EXPECT_GT(checked, 20);
  EXPECT_NEAR(fz.back(), -m * g, 1e-3 * m * g);  // at rest after 0.3 s (restitution 0.3)
  fs::remove_all(dir);
}
