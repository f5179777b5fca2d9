// What the walls report and how they are given, through whole experiments:
//  - per-wall contact counts as metrics (wall_contacts_<wall>, recorded by sink/time_series)
//    and the wall contacts in snapshots (outputs/snapshot_wall_contacts) and in the XDMF, on
//    a grain resting on a floor: one contact carrying m g at the foot of its centre;
//  - a prescribed motion where it does not belong is refused naming its pointer;
//  - a run with a turning, moving plane resumed from a mid-stage checkpoint ends bitwise
//    where the uninterrupted one ends (the checkpoint carries the plane's normal and point),
//    and the same on one thread and on two.
#include <gtest/gtest.h>
#include <omp.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "../../framework/src/scheduler/checkpoint.hpp"
#include "../results/h5_read.hpp"
#include "grainlab/errors.hpp"
#include "grainlab/experiment.hpp"
#include "walls_fixture.hpp"

using namespace grainlab;
using namespace grainlab::test;
namespace fs = std::filesystem;

namespace {

constexpr double r = 1e-3, g = 9.81;

fs::path fresh_dir(const std::string& tag) {
  const fs::path d = fs::temp_directory_path() / ("grainlab_walls_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A CSV of grains (id, x, y, z) at rest.
std::string grains_csv(const fs::path& dir, const std::vector<std::array<double, 4>>& rows) {
  const fs::path f = dir / "grains.csv";
  std::ofstream csv(f);
  csv.precision(17);
  csv << "id,x,y,z,radius,density,vx,vy,vz,wx,wy,wz\n";
  for (const auto& q : rows) csv << q[0] << "," << q[1] << "," << q[2] << "," << q[3] << "," << r << ",2500,0,0,0,0,0,0\n";
  return f.string();
}

json experiment(const std::string& csv, json walls, json stages_until, json extra_components = json::array()) {
  json comps = {{{"id", "grain"}, {"plugin", "generator/csv_import"}, {"params", {{"file", csv}}}},
                {{"id", "hertz"}, {"plugin", "contact/hertz_mindlin"}}};
  std::vector<std::string> ids = {"grain", "hertz"};
  for (auto& c : extra_components) {
    comps.push_back(c);
    ids.push_back(c.at("id"));
  }
  return {{"experiment", "walls"},
          {"materials", {{"sand", wall_test_material(0.4)}}},
          {"walls", std::move(walls)},
          {"gravity", {0, 0, -g}},
          {"dem", {{"dt", 1e-6}}},
          {"components", comps},
          {"stages", {{{"name", "run"}, {"components", ids}, {"until", std::move(stages_until)}}}}};
}

}  // namespace

TEST(WallContacts, ARestingGrainHasOneWallContactCarryingItsWeightInMetricsAndSnapshots) {
  const fs::path dir = fresh_dir("rest");
  const double m = sphere_mass(r), d0 = rest_overlap(r, m * g), x0 = 2e-3, y0 = -1e-3;
  json walls = {{"planes",
                 {{{"name", "floor"}, {"point", {0, 0, 0}}, {"normal", {0, 0, 1}}, {"material", "sand"}},
                  {{"name", "roof"}, {"point", {0, 0, 0.01}}, {"normal", {0, 0, -1}}, {"material", "sand"}}}}};
  json doc = experiment(grains_csv(dir, {{7, x0, y0, r - d0}}), walls, {{"steps", 2000}},
                        {{{"id", "ts"}, {"plugin", "sink/time_series"}, {"every", {{"steps", 500}}},
                          {"params", {{"metrics", "wall_contacts_*, wall_force_floor_z"}}}}});
  doc["outputs"] = {{"checkpoint", false}, {"snapshots_every_steps", 1000}, {"snapshot_wall_contacts", true}};
  run_into(doc, (dir / "out").string());

  rt::File f((dir / "out" / "results.h5").string());
  const auto floor_n = rt::read<double>(f.id, "/series/time_series/wall_contacts_floor");
  const auto roof_n = rt::read<double>(f.id, "/series/time_series/wall_contacts_roof");
  const auto fz = rt::read<double>(f.id, "/series/time_series/wall_force_floor_z");
  ASSERT_GE(floor_n.size(), 5u);  // steps 0, 500, ..., 2000 (and the stage's end)
  for (std::size_t k = 0; k < floor_n.size(); ++k) {
    EXPECT_EQ(floor_n[k], 1.0);
    EXPECT_EQ(roof_n[k], 0.0);
    EXPECT_NEAR(fz[k], -m * g, 1e-9 * m * g);  // the grain's weight, on the wall (-z)
  }
  // the last snapshot (step 2000): one wall contact, grain 7 on wall 0 (the floor)
  const std::string base = "/snapshots/00002/wall_contacts";
  ASSERT_TRUE(rt::exists(f.id, base + "/fn"));
  const auto fn = rt::read<double>(f.id, base + "/fn");
  const auto pt = rt::read<double>(f.id, base + "/point");
  const auto force = rt::read<double>(f.id, base + "/force");
  ASSERT_EQ(fn.size(), 1u);
  EXPECT_EQ(rt::read<std::int64_t>(f.id, base + "/particle").at(0), 7);
  EXPECT_EQ(rt::read<std::int64_t>(f.id, base + "/wall").at(0), 0);
  // the Hertz force on the weight's overlap is m g to the overlap's rounding (1e-12)
  EXPECT_NEAR(fn[0], m * g, 1e-9 * m * g);
  EXPECT_NEAR(force[0], 0.0, 1e-12 * m * g);
  EXPECT_NEAR(force[1], 0.0, 1e-12 * m * g);
  EXPECT_NEAR(force[2], m * g, 1e-9 * m * g);  // on the grain, up
  // at the foot of the centre on the floor: (x0, y0, 0)
  EXPECT_NEAR(pt[0], x0, 1e-15);
  EXPECT_NEAR(pt[1], y0, 1e-15);
  EXPECT_NEAR(pt[2], 0.0, 1e-15);
  // ParaView sees them: a wall_contacts grid over those datasets
  std::ifstream x(dir / "out" / "snapshots.xdmf");
  std::stringstream ss;
  ss << x.rdbuf();
  const std::string text = ss.str();
  EXPECT_NE(text.find("Name=\"wall_contacts\""), std::string::npos);
  EXPECT_NE(text.find("results.h5:" + base + "/point"), std::string::npos);
  EXPECT_NE(text.find("results.h5:" + base + "/force"), std::string::npos);
  std::printf("[ measured ] fn/(m g) - 1 = %.3g, contact point z = %.3g m\n", fn[0] / (m * g) - 1, pt[2]);
  fs::remove_all(dir);
}

TEST(WallContacts, SnapshotsLeaveThemOutUnlessAsked) {
  const fs::path dir = fresh_dir("noask");
  const double m = sphere_mass(r);
  json walls = {{"planes", {{{"name", "floor"}, {"point", {0, 0, 0}}, {"normal", {0, 0, 1}}, {"material", "sand"}}}}};
  json doc = experiment(grains_csv(dir, {{1, 0, 0, r - rest_overlap(r, m * g)}}), walls, {{"steps", 10}});
  doc["outputs"] = {{"checkpoint", false}, {"snapshots_every_steps", 10}};
  run_into(doc, (dir / "out").string());
  rt::File f((dir / "out" / "results.h5").string());
  EXPECT_TRUE(rt::exists(f.id, "/snapshots/00001/contacts/fn"));
  EXPECT_FALSE(rt::exists(f.id, "/snapshots/00001/wall_contacts"));
  fs::remove_all(dir);
}

TEST(WallInputs, APrescribedMotionOnTheCuboidCellIsRefusedAsAPlanesOnly) {
  json doc = experiment("unused.csv",
                        {{"cuboid", {{"lo", {0, 0, 0}}, {"hi", {1, 1, 1}}, {"material", "sand"},
                                     {"angular_velocity", {0, 0, 1}}}}},
                        {{"steps", 1}});
  const auto errors = validate_experiment(doc, registry());
  ASSERT_EQ(errors.size(), 1u) << InputError::join(errors);
  EXPECT_NE(errors[0].find("/walls/cuboid/angular_velocity:"), std::string::npos) << errors[0];
  EXPECT_NE(errors[0].find("only for planes (/walls/planes/<k>/angular_velocity)"), std::string::npos) << errors[0];
  // on a plane it is accepted; a wrong length is named
  json ok = experiment("unused.csv",
                       {{"planes", {{{"name", "tilt"}, {"point", {0, 0, 0}}, {"normal", {0, 0, 1}},
                                     {"material", "sand"}, {"velocity", {1, 0, 0}}, {"angular_velocity", {0, 0, 1}}}}}},
                       {{"steps", 1}});
  EXPECT_TRUE(validate_experiment(ok, registry()).empty()) << InputError::join(validate_experiment(ok, registry()));
  ok["walls"]["planes"][0]["velocity"] = {1, 0};
  const auto bad = validate_experiment(ok, registry());
  ASSERT_EQ(bad.size(), 1u) << InputError::join(bad);
  EXPECT_NE(bad[0].find("/walls/planes/0/velocity: must have 3 elements"), std::string::npos) << bad[0];
}

namespace {

// n grains (rows of 3, two layers) dropped on a floor that rises, runs as a conveyor and
// tilts, all at once.
constexpr double kW = 2.0, kV = 0.05;
json turning_conveyor(const fs::path& dir, int n = 6) {
  std::vector<std::array<double, 4>> rows;
  for (int k = 0; k < n; ++k) {
    const int layer = k % 2, c = k / 2;
    rows.push_back({double(k + 1), (c % 3) * 2.001 * r + layer * r, (c / 3) * 2.5 * r,
                    1.005 * r + 0.01 * r * c + layer * 2.1 * r});
  }
  json walls = {{"planes", {{{"name", "floor"}, {"point", {0, 0, 0}}, {"normal", {0, 0, 1}}, {"material", "sand"},
                             {"velocity", {kV, 0, 0.1 * kV}}, {"angular_velocity", {kW, 0.5 * kW, 0}}}}}};
  return experiment(grains_csv(dir, rows), walls, {{"steps", 4000}});
}

// Particle state by id, and the walls, of a checkpoint.
std::map<long, std::vector<double>> by_id(const json& c) {
  std::map<long, std::vector<double>> out;
  const auto& P = c.at("particles");
  for (std::size_t q = 0; q < P.at("id").size(); ++q)
    for (const char* k : {"x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz"})
      out[P.at("id")[q].get<long>()].push_back(P.at(k)[q].get<double>());
  return out;
}

}  // namespace

TEST(MovingPlanes, AResumedRunWithATurningConveyorEndsBitwiseWhereTheWholeRunEnds) {
  const fs::path dir = fresh_dir("resume");
  const double W = kW, V = kV, T = 0.004;
  json doc = turning_conveyor(dir);
  run_into(doc, (dir / "full").string());
  run_into(doc, (dir / "part").string(), "", {2000});
  const fs::path mid = dir / "part" / "checkpoint_step2000.cbor";
  ASSERT_TRUE(fs::exists(mid));
  run_into(doc, (dir / "resumed").string(), mid.string());
  const json a = detail::read_checkpoint((dir / "full" / "checkpoint_0_run.cbor").string());
  const json b = detail::read_checkpoint((dir / "resumed" / "checkpoint_0_run.cbor").string());
  EXPECT_EQ(a.at("step"), b.at("step"));
  EXPECT_EQ(a.at("walls"), b.at("walls"));  // normal, point, offset: bitwise
  EXPECT_EQ(by_id(a), by_id(b));
  // the plane's state after T: n = R(w T) n0 (Rodrigues), point = V T
  const auto& w = a.at("walls")[0];
  const double wl = std::hypot(W, 0.5 * W), th = wl * T;
  const std::array<double, 3> k{W / wl, 0.5 * W / wl, 0}, n0{0, 0, 1};
  const std::array<double, 3> kxn{k[1] * n0[2] - k[2] * n0[1], k[2] * n0[0] - k[0] * n0[2], k[0] * n0[1] - k[1] * n0[0]};
  const double kn = k[0] * n0[0] + k[1] * n0[1] + k[2] * n0[2];
  double worst = 0;
  for (int d = 0; d < 3; ++d) {
    const double want = n0[d] * std::cos(th) + kxn[d] * std::sin(th) + k[d] * kn * (1 - std::cos(th));
    worst = std::max(worst, std::abs(w.at("normal")[d].get<double>() - want));
  }
  EXPECT_LT(worst, 1e-12);  // 4000 Rodrigues steps, each exact to rounding (~1e-16)
  EXPECT_NEAR(w.at("point")[0].get<double>(), V * T, 1e-15);
  EXPECT_NEAR(w.at("point")[2].get<double>(), 0.1 * V * T, 1e-15);
  std::printf("[ measured ] |n - R(wT) n0| = %.3g after 4000 steps\n", worst);
  fs::remove_all(dir);
}

// 200 grains: the force pass's chunks of 64 particles are shared out between the threads.
TEST(MovingPlanes, ATurningConveyorSceneIsBitwiseTheSameOnOneAndTwoThreads) {
  const fs::path dir = fresh_dir("threads");
  json doc = turning_conveyor(dir, 200);
  omp_set_num_threads(2);
  run_into(doc, (dir / "two").string());
  omp_set_num_threads(1);
  run_into(doc, (dir / "one").string());
  const json a = detail::read_checkpoint((dir / "one" / "checkpoint_0_run.cbor").string());
  const json b = detail::read_checkpoint((dir / "two" / "checkpoint_0_run.cbor").string());
  EXPECT_EQ(a.at("walls"), b.at("walls"));
  EXPECT_EQ(by_id(a), by_id(b));
  EXPECT_EQ(a.at("metrics"), b.at("metrics"));
  fs::remove_all(dir);
}
