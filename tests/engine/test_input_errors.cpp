// Bad input to the engine's side of a run: each gets a clear message naming its place.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "engine_fixture.hpp"
#include "grainlab/errors.hpp"
#include "grainlab/experiment.hpp"
#include "grainlab/scheduler.hpp"

using namespace grainlab;
namespace fs = std::filesystem;

namespace {

json doc_with(const json& gen_params, double dt = 2e-6, double E = 1e7) {
  json d = json::parse(R"({
    "experiment": "errors",
    "materials": {"sand": {"E": 1e7, "nu": 0.22, "density": 2670, "restitution": 0.5, "mu_s": 0.5}},
    "walls": {"cuboid": {"lo": [0, 0, 0], "hi": [0.01, 0.01, 0.01], "material": "sand"}},
    "dem": {"dt": 2e-6},
    "components": [{"id": "gen", "plugin": "generator/random_loose"},
                   {"id": "hertz", "plugin": "contact/hertz_mindlin"}],
    "stages": [{"name": "s", "components": ["gen", "hertz"], "until": {"steps": 5}}]
  })");
  d["components"][0]["params"] = gen_params;
  d["dem"]["dt"] = dt;
  d["materials"]["sand"]["E"] = E;
  return d;
}

std::string run_error(json doc) {
  try {
    auto errors = validate_experiment(doc, test::registry());
    if (!errors.empty()) return InputError::join(errors);
    RunOptions o;
    o.out_dir = (fs::temp_directory_path() / ("grainlab_err_" + std::to_string(::getpid()))).string();
    o.quiet = true;
    run_experiment(doc, test::registry(), o);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(InputErrors, TimeStepAboveCriticalIsRefusedWithTheNumbers) {
  // Rayleigh step for r = 0.5 mm, E = 4e10: ~6.9e-7 s; 1e-6 s is above 0.25 of it.
  const auto msg = run_error(doc_with({{"count", 20}, {"psd", "uniform_1mm"}}, 1e-6, 4e10));
  EXPECT_NE(msg.find("/dem/dt"), std::string::npos) << msg;
  EXPECT_NE(msg.find("Rayleigh"), std::string::npos) << msg;
  EXPECT_NE(msg.find("allow_unsafe_dt"), std::string::npos) << msg;
}

TEST(InputErrors, BadPsdTableNamesTheParameter) {
  const auto msg = run_error(doc_with({{"count", 20}, {"psd_table", {1e-3, 0, 0.9e-3, 100}}}));
  EXPECT_NE(msg.find("/components/0/params/psd_table"), std::string::npos) << msg;
  EXPECT_NE(msg.find("increase"), std::string::npos) << msg;
}

TEST(InputErrors, TooManyParticlesForTheBoxSaysSo) {
  const auto msg = run_error(doc_with({{"count", 2000}, {"psd", "uniform_1mm"}}));
  EXPECT_NE(msg.find("/components/0/params/count"), std::string::npos) << msg;
}

namespace {
std::string csv_error(const std::string& content) {
  const auto path = fs::temp_directory_path() / ("grainlab_csv_" + std::to_string(::getpid()) + ".csv");
  std::ofstream(path) << content;
  json d = doc_with({});
  d["components"][0] = {{"id", "gen"}, {"plugin", "generator/csv_import"},
                        {"params", {{"file", path.string()}}}};
  return run_error(d);
}
}  // namespace

TEST(InputErrors, CsvWithMissingColumnsListsThem) {
  const auto msg = csv_error("id,x,y,z,radius,density,vx,vy,vz\n1,0.005,0.005,0.005,0.0005,2670,0,0,0\n");
  EXPECT_NE(msg.find("missing column(s) wx, wy, wz"), std::string::npos) << msg;
}

TEST(InputErrors, CsvParticleOutsideTheBoxIsNamed) {
  const auto msg = csv_error(
      "id,x,y,z,radius,density,vx,vy,vz,wx,wy,wz\n"
      "1,0.005,0.005,0.005,0.0005,2670,0,0,0,0,0,0\n"
      "7,0.005,0.02,0.005,0.0005,2670,0,0,0,0,0,0\n");
  EXPECT_NE(msg.find(":3: particle 7 lies outside wall 'y_hi'"), std::string::npos) << msg;
}

// Numbers in messages read back as the value given: shortest round-trip text, never
// std::to_string's six decimals ("-0.000000 is outside [0.000000, inf)" for -1e-9). The
// schema's message here; the contact model's own (the second line) in
// Kernels.MaterialErrorsNameThePointer.
TEST(InputErrors, OutOfRangeMaterialNumbersArePrintedAsGiven) {
  json d = doc_with({{"count", 20}, {"psd", "uniform_1mm"}});
  d["materials"]["sand"]["mu_s"] = -1e-9;
  auto msg = run_error(d);
  EXPECT_NE(msg.find("/materials/sand/mu_s: must be >= 0 (got -1e-09)"), std::string::npos) << msg;
  d["materials"]["sand"]["mu_s"] = 0.5;
  d["materials"]["sand"]["restitution"] = 1.0000001;
  msg = run_error(d);
  EXPECT_NE(msg.find("/materials/sand/restitution: must be <= 1 (got 1.0000001)"), std::string::npos) << msg;
}

// A misspelled metric in an `until` would never fire: once the stage's components have
// had 10000 steps to publish it, the run stops with the pointer and the names published.
TEST(InputErrors, AnUntilOnAMetricNobodyPublishesStopsTheRun) {
  json d = doc_with({{"count", 20}, {"psd", "uniform_1mm"}});
  d["stages"][0]["until"] = {{"any", {{{"metric", "kinetic_energi"}, {"below", 1e-12}}}}};
  const auto msg = run_error(d);
  EXPECT_NE(msg.find("/stages/0/until/any/0/metric: no component of stage 's' has published the metric "
                     "'kinetic_energi' in 10000 steps; published: "),
            std::string::npos)
      << msg;
  EXPECT_NE(msg.find("kinetic_energy"), std::string::npos) << msg;  // the list names the right one
}

// validate refuses what run would: a material's physical ranges are in the schema (the
// contact models' own checks stay as the second line), so a negative density no longer
// passes the time-step guard with an infinite critical step and blows up at step 2,040.
TEST(InputErrors, MaterialRangesAreCheckedByValidate) {
  json d = doc_with({{"count", 20}, {"psd", "uniform_1mm"}});
  d["materials"]["sand"]["density"] = -2670;
  d["materials"]["sand"]["nu"] = 0.5;
  d["materials"]["sand"]["restitution"] = 0;  // allowed: the perfectly plastic limit
  const auto errors = validate_experiment(d, test::registry());
  const std::string all = InputError::join(errors);
  EXPECT_NE(all.find("/materials/sand/density"), std::string::npos) << all;
  EXPECT_NE(all.find("/materials/sand/nu"), std::string::npos) << all;
  EXPECT_EQ(all.find("restitution"), std::string::npos) << all;
  d["materials"]["sand"]["density"] = 2670;
  d["materials"]["sand"]["nu"] = 0.22;
  EXPECT_EQ(run_error(d), "");  // e = 0 runs
}

// CSV import reads what is written, or says where it is not: every cell a whole finite
// decimal number, ids whole and unique (two particles with one id never touched: the
// contact list keys pairs by id), and a material column of material names.
TEST(InputErrors, CsvCellsAreStrictAndIdsUnique) {
  const fs::path csv = fs::temp_directory_path() / ("grainlab_strict_" + std::to_string(::getpid()) + ".csv");
  const std::string head = "id,x,y,z,radius,density,vx,vy,vz,wx,wy,wz\n";
  auto with = [&](const std::string& rows) {
    std::ofstream(csv) << head << rows;
    json d = doc_with({});
    d["components"][0] = {{"id", "gen"}, {"plugin", "generator/csv_import"},
                          {"params", {{"file", csv.string()}, {"material", "sand"}}}};
    return run_error(d);
  };
  const std::string ok = "1,0.005,0.005,0.005,0.0005,2670,0,0,0,0,0,0\n";
  EXPECT_EQ(with(ok), "");
  auto expect = [&](const std::string& row, const std::string& part) {
    const std::string msg = with(ok + row);
    EXPECT_NE(msg.find(part), std::string::npos) << row << " -> " << msg;
  };
  expect("1,0.007,0.005,0.005,0.0005,2670,0,0,0,0,0,0\n", ":3: duplicate id 1 (also on line 2)");
  expect("2,0.0125abc,0.005,0.005,0.0005,2670,0,0,0,0,0,0\n", ":3: column 2 is not a finite decimal number ('0.0125abc')");
  expect("2,0x1p-7,0.005,0.005,0.0005,2670,0,0,0,0,0,0\n", ":3: column 2 is not a finite decimal number ('0x1p-7')");
  expect("2,nan,0.005,0.005,0.0005,2670,0,0,0,0,0,0\n", ":3: column 2 is not a finite decimal number ('nan')");
  expect("2,0.005,inf,0.005,0.0005,2670,0,0,0,0,0,0\n", ":3: column 3 is not a finite decimal number ('inf')");
  expect("6.7,0.007,0.005,0.005,0.0005,2670,0,0,0,0,0,0\n", ":3: id 6.7 is not a whole number");
  // a material column: rows of two materials
  std::ofstream(csv) << "id,x,y,z,radius,density,vx,vy,vz,wx,wy,wz,material\n"
                     << "1,0.003,0.005,0.005,0.0005,2670,0,0,0,0,0,0,sand\n"
                     << "2,0.007,0.005,0.005,0.0005,2670,0,0,0,0,0,0,glass\n";
  json d = doc_with({});
  d["materials"]["glass"] = d["materials"]["sand"];
  d["components"][0] = {{"id", "gen"}, {"plugin", "generator/csv_import"}, {"params", {{"file", csv.string()}}}};
  EXPECT_EQ(run_error(d), "");
  std::ofstream(csv) << "id,x,y,z,radius,density,vx,vy,vz,wx,wy,wz,material\n"
                     << "1,0.003,0.005,0.005,0.0005,2670,0,0,0,0,0,0,basalt\n";
  EXPECT_NE(run_error(d).find(":2: column 13: unknown material 'basalt'"), std::string::npos) << run_error(d);
  fs::remove(csv);
}

// Stage names become checkpoint file names: a '/', a path escaping --out or a NUL is
// refused by validate (it used to fail after the stage had run, or write outside --out).
TEST(InputErrors, StageNamesAreSafeFileNames) {
  for (const std::string& bad : std::vector<std::string>{"x/../../../escaped", "a/b", std::string("a\0b", 3), "..", ".hidden", "-rf"}) {
    json d = doc_with({{"count", 20}, {"psd", "uniform_1mm"}});
    d["stages"][0]["name"] = bad;
    d["stages"][0]["components"] = {"gen", "hertz"};
    const std::string all = InputError::join(validate_experiment(d, test::registry()));
    EXPECT_NE(all.find("/stages/0/name: not allowed here"), std::string::npos) << bad << ": " << all;
  }
  json d = doc_with({{"count", 20}, {"psd", "uniform_1mm"}});
  d["stages"][0]["name"] = "shear_b0.5-fine";
  EXPECT_TRUE(validate_experiment(d, test::registry()).empty());
}

// A generator in two stages adds its grains twice with the same ids (those pairs never
// touched); the second generation is refused naming the generator and the stage.
TEST(InputErrors, AGeneratorRunningAgainOnItsGrainsIsRefused) {
  const fs::path csv = fs::temp_directory_path() / ("grainlab_twice_" + std::to_string(::getpid()) + ".csv");
  std::ofstream(csv) << "id,x,y,z,radius,density,vx,vy,vz,wx,wy,wz\n1,0.005,0.005,0.005,0.0005,2670,0,0,0,0,0,0\n";
  json d = doc_with({});
  d["components"][0] = {{"id", "gen"}, {"plugin", "generator/csv_import"}, {"params", {{"file", csv.string()}}}};
  d["stages"].push_back({{"name", "again"}, {"components", {"gen", "hertz"}}, {"until", {{"steps", 5}}}});
  const auto msg = run_error(d);
  EXPECT_NE(msg.find("/components/0: after it generated in stage 'again', particle id "), std::string::npos) << msg;
}

// Nested any/all: memory used to double per level (depth 22: 2 GB) and validate called them
// valid; past 16 levels validate refuses them with the place.
TEST(InputErrors, EndConditionsNestedTooDeepAreRefused) {
  json d = doc_with({{"count", 20}, {"psd", "uniform_1mm"}});
  json u = {{"steps", 5}};
  for (int i = 0; i < 22; ++i) u = {{"any", {u, {{"steps", 6}}}}};
  d["stages"][0]["until"] = u;
  const std::string all = InputError::join(validate_experiment(d, test::registry()));
  EXPECT_NE(all.find("end conditions nested more than 16 levels deep"), std::string::npos) << all;
  u = {{"steps", 5}};
  for (int i = 0; i < 12; ++i) u = {{"all", {u, {{"steps", 6}}}}};
  d["stages"][0]["until"] = u;
  EXPECT_EQ(run_error(d), "");  // 12 levels: fine, and cheap
}

// A rigid wall material (no E, nu) and a pair value run; grains made of a rigid material
// are refused by validate (the generator's material) and by run (whatever made them).
TEST(InputErrors, RigidMaterialsAreForWallsOnly) {
  json d = doc_with({{"count", 20}, {"psd", "uniform_1mm"}});
  d["materials"]["steel"] = {{"rigid", true}, {"restitution", 0.5}, {"mu_s", 0.0}};
  d["walls"]["cuboid"]["material"] = "steel";
  d["material_pairs"] = json::parse(R"([{"materials": ["steel", "sand"], "mu_s": 0.2}])");
  EXPECT_EQ(run_error(d), "");
  d["components"][0]["params"]["material"] = "steel";
  const auto msg = run_error(d);
  EXPECT_NE(msg.find("/components/0/params/material: material 'steel' is rigid: a rigid material is for walls only"),
            std::string::npos)
      << msg;
}
