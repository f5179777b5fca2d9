// Scheduler: stages in order with their end conditions, checkpoints, restart equality.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <array>
#include <iostream>
#include <map>
#include <cmath>
#include <cstring>
#include <sstream>

#include "../../framework/src/scheduler/checkpoint.hpp"
#include "../../framework/src/scheduler/end_condition.hpp"
#include "../results/h5_read.hpp"
#include "engine_fixture.hpp"
#include "grainlab/errors.hpp"
#include "grainlab/experiment.hpp"
#include "grainlab/hdf5_recorder.hpp"
#include "grainlab/scheduler.hpp"

using namespace grainlab;
namespace fs = std::filesystem;

namespace {

// A 150-particle loose cloud in a closed cell, soft sand, three stages.
json small_doc() {
  return json::parse(R"({
    "experiment": "scheduler_test",
    "materials": {"sand": {"E": 1e7, "nu": 0.22, "density": 2670, "restitution": 0.5,
                           "mu_s": 0.5, "mu_r": 0.35, "eta_r": 0.13},
                  "wall": {"E": 1e7, "nu": 0.22, "density": 2670, "restitution": 0.5,
                           "mu_s": 0.0, "mu_r": 0.0, "eta_r": 0.0}},
    "walls": {"cuboid": {"lo": [0, 0, 0], "hi": [0.012, 0.012, 0.012], "material": "wall"}},
    "gravity": [0, 0, -9.81],
    "dem": {"dt": 2e-6},
    "components": [
      {"id": "gen", "plugin": "generator/random_loose",
       "params": {"count": 220, "psd": "uniform_1mm", "seed": 3}},
      {"id": "hertz", "plugin": "contact/hertz_mindlin"},
      {"id": "rolling", "plugin": "contact/epsd_rolling"},
      {"id": "squeeze", "plugin": "servo/strain_rate", "params": {"rates": [60, 60, 60]}},
      {"id": "macro", "plugin": "sink/macro_stress", "every": {"steps": 100}}
    ],
    "stages": [
      {"name": "fall", "components": ["gen", "hertz", "squeeze"], "until": {"steps": 3000}},
      {"name": "settle", "components": ["hertz", "rolling", "macro"], "until": {"time": 1e-3}},
      {"name": "calm", "components": ["hertz", "rolling", "macro"],
       "until": {"any": [{"metric": "kinetic_energy", "below": 1e-30}, {"steps": 250}]}}
    ]
  })");
}

json run(json doc, const std::string& out, const std::string& resume = "",
         std::vector<std::int64_t> checkpoint_at = {}) {
  auto errors = validate_experiment(doc, test::registry());
  EXPECT_TRUE(errors.empty()) << InputError::join(errors);
  RunOptions o;
  o.out_dir = out;
  o.quiet = true;
  o.resume = resume;
  o.checkpoint_at_steps = checkpoint_at;
  run_experiment(doc, test::registry(), o);
  return doc;
}

fs::path tmpdir(const std::string& name) {
  auto p = fs::temp_directory_path() / ("grainlab_sched_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}

// Two checkpoints hold bitwise the same particle state. Memory order may differ (spatial
// sorts happen at different rebuilds): compared by id.
void expect_same_particles(const json& a, const json& b) {
  auto by_id = [](const json& c, const char* k) {
    std::map<long, double> m;
    const auto& ids = c.at("particles").at("id");
    const auto& v = c.at("particles").at(k);
    for (std::size_t q = 0; q < ids.size(); ++q) m[ids[q].get<long>()] = v[q].get<double>();
    return m;
  };
  for (const char* k : {"x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz"}) {
    const auto ma = by_id(a, k), mb = by_id(b, k);
    ASSERT_EQ(ma.size(), mb.size());
    std::size_t differ = 0;
    double worst = 0;
    for (const auto& [id, v] : ma) {
      differ += (mb.at(id) != v);
      worst = std::max(worst, std::abs(mb.at(id) - v));
    }
    EXPECT_EQ(differ, 0u) << k << ": values differing between the runs, by up to " << worst;
  }
}

}  // namespace

TEST(Scheduler, StagesRunInOrderWithTheirEndConditions) {
  const auto out = tmpdir("order");
  run(small_doc(), out.string());
  const auto c0 = detail::read_checkpoint((out / "checkpoint_0_fall.cbor").string());
  const auto c1 = detail::read_checkpoint((out / "checkpoint_1_settle.cbor").string());
  const auto c2 = detail::read_checkpoint((out / "checkpoint_2_calm.cbor").string());
  EXPECT_EQ(c0.at("step").get<long>(), 3000);               // steps: exactly 3000
  EXPECT_EQ(c1.at("step").get<long>(), 3000 + 500);         // time 1e-3 s at dt 2e-6: 500 steps
  EXPECT_EQ(c2.at("step").get<long>(), 3000 + 500 + 250);   // any(): the step bound fired first
  EXPECT_EQ(c0.at("particles").at("id").size(), 220u);      // the generator ran once
  EXPECT_EQ(c2.at("particles").at("id").size(), 220u);
  EXPECT_TRUE(fs::exists(out / "results.h5"));
}

// /series/stages: what each stage cost the process (the comparison report's cost columns).
// Steps are exact; the times are bounded by each other (the loop is inside the stage, the
// fluid's couplings inside the loop), and the peak memory only grows.
TEST(Scheduler, EachStageRecordsItsCost) {
  const auto out = tmpdir("cost");
  run(small_doc(), out.string());
  rt::File f((out / "results.h5").string());
  auto col = [&](const char* c) { return rt::read<double>(f.id, std::string("/series/stages/") + c); };
  const auto idx = col("stage_index"), steps = col("stage_steps"), step = col("step");
  const auto wall = col("wall_time"), loop = col("loop_time"), fluid = col("fluid_time");
  const auto rss = col("peak_rss"), particles = col("particles"), rebuild = col("rebuild_time");
  ASSERT_EQ(idx.size(), 3u);
  const std::array<double, 3> expected_steps{3000, 500, 250}, expected_step{3000, 3500, 3750};
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(idx[k], double(k));
    EXPECT_EQ(steps[k], expected_steps[k]);
    EXPECT_EQ(step[k], expected_step[k]);
    EXPECT_EQ(particles[k], 220.0);
    EXPECT_GT(loop[k], 0.0);
    EXPECT_LE(loop[k], wall[k]);
    EXPECT_EQ(fluid[k], 0.0);  // no fluid in this graph
    EXPECT_GT(rebuild[k], 0.0);  // every stage starts with a build
    EXPECT_LE(rebuild[k], wall[k]);
    EXPECT_GT(rss[k], 1e6);    // the process holds at least its libraries
    if (k > 0) EXPECT_GE(rss[k], rss[k - 1]);
  }
}

TEST(Scheduler, ResumedRunEqualsUninterruptedRun) {
  // Every stage starts with a neighbour rebuild and a dt = 0 force evaluation, in both a
  // continuous and a resumed run, so resuming from a stage-end checkpoint reproduces the
  // uninterrupted run bit for bit.
  const auto full = tmpdir("full"), part = tmpdir("part");
  run(small_doc(), full.string());
  // The "interrupted" run went past its stage-0 checkpoint (here: to the end), so its
  // results.h5 holds rows that the resumed run must replace, not duplicate.
  run(small_doc(), part.string());
  // The checkpoint must carry live springs, or this test could not catch a lost history.
  const auto c0 = detail::read_checkpoint((part / "checkpoint_0_fall.cbor").string());
  double spring = 0;
  for (const auto& col : c0.at("history").at("pp").at("history"))
    for (const auto& v : col) spring = std::max(spring, std::abs(v.get<double>()));
  ASSERT_GT(c0.at("history").at("pp").at("keys").size(), 20u);
  ASSERT_GT(spring, 0.0);
  run(small_doc(), part.string(), (part / "checkpoint_0_fall.cbor").string());
  const auto a = detail::read_checkpoint((full / "checkpoint_2_calm.cbor").string());
  const auto b = detail::read_checkpoint((part / "checkpoint_2_calm.cbor").string());
  expect_same_particles(a, b);
  EXPECT_EQ(a.at("step"), b.at("step"));
  const auto rows_full = Hdf5Recorder(full.string(), true).series_rows("macro");
  const auto rows_resumed = Hdf5Recorder(part.string(), true).series_rows("macro");
  EXPECT_GT(rows_full, 5u);
  EXPECT_EQ(rows_resumed, rows_full);
}

TEST(Scheduler, MaxStepsWithoutTheConditionIsARunFailure) {
  json doc = small_doc();
  doc["stages"] = json::array({{{"name", "fall"}, {"components", {"gen", "hertz"}},
                                {"until", {{"metric", "kinetic_energy"}, {"below", -1.0}}},
                                {"max_steps", 50}}});
  try {
    run(doc, tmpdir("max").string());
    FAIL() << "expected RunError";
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find("/stages/0/max_steps"), std::string::npos) << e.what();
  }
}

TEST(Scheduler, ResumedInsideAStageContinuesTheStage) {
  // A checkpoint requested at step 3200, inside stage 'settle' (steps 3000-3500). The
  // resumed run keeps the checkpoint's forces, springs, servo and sink state and the
  // stage's step count, and rebuilds the neighbour list from the positions it was built
  // from (same candidates in the same order, so the same sums): after the remaining 550
  // steps every position and velocity is bitwise that of the uninterrupted run, the stage
  // ends at the same step, and results.h5 holds the same rows.
  const auto full = tmpdir("mid_full");
  run(small_doc(), full.string(), "", {3200});
  ASSERT_TRUE(fs::exists(full / "checkpoint_step3200.cbor"));
  const auto part = tmpdir("mid_part");
  fs::create_directories(part);
  fs::copy_file(full / "results.h5", part / "results.h5");
  run(small_doc(), part.string(), (full / "checkpoint_step3200.cbor").string());
  const auto a = detail::read_checkpoint((full / "checkpoint_2_calm.cbor").string());
  const auto b = detail::read_checkpoint((part / "checkpoint_2_calm.cbor").string());
  EXPECT_EQ(a.at("step"), b.at("step"));
  expect_same_particles(a, b);
  EXPECT_EQ(Hdf5Recorder(part.string(), true).series_rows("macro"),
            Hdf5Recorder(full.string(), true).series_rows("macro"));
}

// The undrained shear resumed from a stage-end and from a mid-stage checkpoint. The shear
// stage derives its targets from the state it starts in (sigma3 = 0: the starting mean
// total stress; strain_rate = 0: from the inertial number at the starting p'), which a
// servo can only read once the stage's forces exist: before the fix a resume from the
// stage-end checkpoint read zero wall stress and stopped (no p' for the rate) or unloaded
// the sample (target 0 Pa). Both resumes must continue bit-identically: the fluid's sealed
// mass, the servo's integral and the springs are all in the checkpoint.
TEST(Scheduler, UndrainedShearResumesBitIdentically) {
  json doc = small_doc();
  doc["components"].push_back({{"id", "iso"}, {"plugin", "servo/isotropic_consolidation"},
                               {"params", {{"p", 5e3}, {"check_every", 50}}}});
  doc["components"].push_back({{"id", "pore"}, {"plugin", "fluid/lumped_undrained"}});
  doc["components"].push_back({{"id", "shear"}, {"plugin", "servo/true_triaxial"},
                               {"params", {{"b", 0.5}, {"sigma3", 0.0}, {"strain_rate", 0.0},
                                           {"inertial_number", 1e-3}}}});
  doc["stages"] = json::array(
      {doc["stages"][0],
       {{"name", "consolidate"}, {"components", {"hertz", "rolling", "iso"}},
        {"until", {{"steps", 8000}}}},
       {{"name", "shear"}, {"components", {"hertz", "rolling", "pore", "shear", "macro"}},
        {"until", {{"steps", 1200}}}}});
  const std::int64_t kMid = 3000 + 8000 + 600;  // 600 steps into the shear
  const auto full = tmpdir("u_full");
  run(doc, full.string(), "", {kMid});
  const auto a = detail::read_checkpoint((full / "checkpoint_2_shear.cbor").string());
  // The shear really ran undrained from a loaded state.
  const auto m = a.at("metrics");
  ASSERT_GT(m.at("sigma3_target").get<double>(), 0.0);
  ASSERT_NE(m.at("u").get<double>(), 0.0);
  ASSERT_GT(m.at("axial_strain").get<double>(), 0.0);
  for (const std::string from : std::vector<std::string>{"checkpoint_1_consolidate.cbor",
                                    "checkpoint_step" + std::to_string(kMid) + ".cbor"}) {
    SCOPED_TRACE(from);
    const auto part = tmpdir("u_part");
    fs::create_directories(part);
    fs::copy_file(full / "results.h5", part / "results.h5");
    run(doc, part.string(), (full / from).string());
    const auto b = detail::read_checkpoint((part / "checkpoint_2_shear.cbor").string());
    EXPECT_EQ(a.at("step"), b.at("step"));
    expect_same_particles(a, b);
    for (const char* k : {"u", "sigma3_target", "sigma_1", "sigma_3", "q", "axial_strain"})
      EXPECT_EQ(a.at("metrics").at(k), b.at("metrics").at(k)) << k;
  }
}

// Without /dem/dt the time step is dt_fraction x the smallest critical step of each stage's
// contact models; here the Rayleigh time of the smallest sphere (computed again from the
// checkpoint's particles), so stage 'fall' (3000 steps) ends at 3000 x 0.05 x t_R to
// round-off (0.05: about the fixed 2e-6 s the scene is made for). A run resumed inside a
// stage keeps that dt (bitwise the same state).
TEST(Scheduler, TimeStepFromTheCriticalStep) {
  json doc = small_doc();
  doc["dem"].erase("dt");
  doc["dem"]["dt_fraction"] = 0.05;
  const auto out = tmpdir("autodt");
  run(doc, out.string(), "", {3200});
  const auto c0 = detail::read_checkpoint((out / "checkpoint_0_fall.cbor").string());
  const auto& P = c0.at("particles");
  const double E = 1e7, nu = 0.22, G = E / (2 * (1 + nu));
  double t_ray = 1e300;
  for (std::size_t q = 0; q < P.at("radius").size(); ++q) {
    const double r = P.at("radius")[q].get<double>(), m = P.at("mass")[q].get<double>();
    const double rho = m / (4.0 / 3.0 * M_PI * r * r * r);
    t_ray = std::min(t_ray, M_PI * r * std::sqrt(rho / G) / (0.1631 * nu + 0.8766));
  }
  EXPECT_NEAR(c0.at("dt").get<double>() / (0.05 * t_ray), 1.0, 1e-12);
  EXPECT_NEAR(c0.at("time").get<double>() / (3000 * 0.05 * t_ray), 1.0, 1e-9);
  const auto part = tmpdir("autodt_part");
  fs::create_directories(part);
  fs::copy_file(out / "results.h5", part / "results.h5");
  run(doc, part.string(), (out / "checkpoint_step3200.cbor").string());
  expect_same_particles(detail::read_checkpoint((out / "checkpoint_2_calm.cbor").string()),
                        detail::read_checkpoint((part / "checkpoint_2_calm.cbor").string()));
}

// The shipped undrained default itself (1,000 grains, E = 40 GPa, lumped fluid, b = 0.5),
// its shear cut to 0.5 % strain: the run resumed from the consolidation's stage-end
// checkpoint, and the run resumed from a checkpoint 9,000 steps into the shear (written by
// the first resumed run), both end bitwise where the uninterrupted run ends. About a
// minute: the consolidation is run once.
TEST(Scheduler, UndrainedDefaultResumesBitIdentically) {
  json doc = load_document(std::string(GRAINLAB_SOURCE_DIR) +
                           "/apps/experiments/default_undrained_small.json");
  for (auto& st : doc["stages"])
    if (st["name"] == "shear") st["until"] = {{"metric", "axial_strain"}, {"above", 0.005}};
  const auto full = tmpdir("def_full"), end = tmpdir("def_end"), mid = tmpdir("def_mid");
  run(doc, full.string());
  const auto a = detail::read_checkpoint((full / "checkpoint_2_shear.cbor").string());
  const auto c1 = full / "checkpoint_1_consolidate.cbor";
  const std::int64_t at = detail::read_checkpoint(c1.string()).at("step").get<std::int64_t>() + 9000;
  ASSERT_LT(at, a.at("step").get<std::int64_t>());  // the mid checkpoint is inside the shear
  run(doc, end.string(), c1.string(), {at});
  const auto ckpt = end / ("checkpoint_step" + std::to_string(at) + ".cbor");
  ASSERT_TRUE(fs::exists(ckpt));
  run(doc, mid.string(), ckpt.string());
  for (const auto& dir : {end, mid}) {
    SCOPED_TRACE(dir.string());
    const auto b = detail::read_checkpoint((dir / "checkpoint_2_shear.cbor").string());
    EXPECT_EQ(a.at("step"), b.at("step"));
    expect_same_particles(a, b);
    for (const char* k : {"u", "q", "sigma_1", "sigma_2", "sigma_3", "p_eff", "axial_strain"})
      EXPECT_EQ(a.at("metrics").at(k), b.at("metrics").at(k)) << k;
  }
  // sheared undrained: at 0.5 % the early positive excess pore pressure (~+50 kPa)
  EXPECT_GT(a.at("metrics").at("u").get<double>(), 1e4);
}

// Whether an end condition ends by itself (the scheduler warns when a stage's does not and it
// has no max_steps), and the metrics it reads with their pointers.
TEST(EndCondition, BoundedAndTheMetricsItReads) {
  using detail::parse_end_condition;
  EXPECT_TRUE(parse_end_condition({{"steps", 5}}, "/u").bounded);
  EXPECT_TRUE(parse_end_condition({{"time", 1e-3}}, "/u").bounded);
  EXPECT_FALSE(parse_end_condition({{"metric", "q"}, {"above", 1}}, "/u").bounded);
  const json any = {{"any", {{{"metric", "q"}, {"above", 1}}, {{"steps", 9}}}}};
  const json all = {{"all", {{{"metric", "q"}, {"above", 1}}, {{"steps", 9}}}}};
  EXPECT_TRUE(parse_end_condition(any, "/u").bounded);
  EXPECT_FALSE(parse_end_condition(all, "/u").bounded);  // the metric must hold as well
  const auto c = parse_end_condition(all, "/u");
  ASSERT_EQ(c.metrics.size(), 1u);
  EXPECT_EQ(c.metrics[0].first, "q");
  EXPECT_EQ(c.metrics[0].second, "/u/all/0/metric");
}

// A checkpoint is input: arrays of different lengths (resume used to write past the end of
// one), a non-finite value or a missing key are bad input naming what is wrong, before any
// loop touches the particles.
TEST(Scheduler, DamagedCheckpointsAreRefusedBeforeUse) {
  const auto out = tmpdir("damaged");
  json doc = small_doc();
  doc["stages"][1]["until"] = {{"steps", 10}};
  doc["stages"][2]["until"] = {{"steps", 10}};
  run(doc, out.string());
  const fs::path ck = out / "checkpoint_0_fall.cbor";
  const json good = detail::read_checkpoint(ck.string());
  auto resume_with = [&](const json& j) -> std::string {
    const fs::path bad = out / "bad.cbor";
    const auto bytes = json::to_cbor(j);
    std::ofstream(bad, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    try {
      run(doc, (out / "resumed").string(), bad.string());
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  json j = good;
  j["particles"]["x"].erase(j["particles"]["x"].begin());
  EXPECT_NE(resume_with(j).find("checkpoint: particles/x has 219 values for 220 particle ids"), std::string::npos);
  j = good;
  j["particles"]["mass"][3] = -1.0;
  EXPECT_NE(resume_with(j).find("checkpoint: particles/mass[3] = -1 is not a valid value"), std::string::npos);
  j = good;
  j["particles"].erase("vz");
  EXPECT_NE(resume_with(j).find("checkpoint: "), std::string::npos);
  j = good;
  j["particles"]["id"][1] = j["particles"]["id"][0];
  EXPECT_NE(resume_with(j).find("duplicate id"), std::string::npos);
  EXPECT_EQ(resume_with(good), "");  // the same file untouched resumes
}

namespace {

// Every column of /series/<group> of two results files, bit for bit (NaN equal to NaN).
void expect_same_series(const fs::path& a, const fs::path& b, const std::string& group) {
  rt::File fa((a / "results.h5").string()), fb((b / "results.h5").string());
  const std::string cols = rt::attr_string(fa.id, "/series/" + group, "columns");
  ASSERT_EQ(cols, rt::attr_string(fb.id, "/series/" + group, "columns")) << group;
  std::stringstream ss(cols);
  for (std::string c; std::getline(ss, c, ',');) {
    const auto va = rt::read<double>(fa.id, "/series/" + group + "/" + c);
    const auto vb = rt::read<double>(fb.id, "/series/" + group + "/" + c);
    ASSERT_EQ(va.size(), vb.size()) << group << "/" << c << ": rows";
    std::size_t differ = 0, first = va.size();
    for (std::size_t k = 0; k < va.size(); ++k)
      if (std::memcmp(&va[k], &vb[k], sizeof(double)) != 0) {
        ++differ;
        first = std::min(first, k);
      }
    EXPECT_EQ(differ, 0u) << group << "/" << c << ": rows differing, the first " << first << " ("
                          << (first < va.size() ? va[first] : 0.0) << " vs " << (first < vb.size() ? vb[first] : 0.0)
                          << ")";
  }
}

}  // namespace

// Checkpoints inside a stage at steps that are no multiple of the sinks' intervals, in a
// consolidation (its strain-rate cap from the inertial number, d50 and grain density, taken
// at the stage's start) and in a compression with walls moving under a servo (rebuilds from
// wall travel, spatial sorts between), with sinks on steps and on a metric: each resumed
// run ends bitwise where the uninterrupted one does (positions, velocities, spins), and
// every recorded row (steps and values) is the same.
TEST(Scheduler, MidStageResumeIsBitIdenticalWithSinksInPhase) {
  json doc = small_doc();
  doc["dem"]["sort_every"] = 3;
  doc["components"].push_back({{"id", "iso"}, {"plugin", "servo/isotropic_consolidation"},
                               {"params", {{"p", 5e3}, {"check_every", 50}, {"inertial_number", 1e-3}}}});
  doc["components"].push_back({{"id", "press"}, {"plugin", "servo/strain_rate"},
                               {"params", {{"rates", {20, 20, 40}}}}});
  doc["components"].push_back({{"id", "series"}, {"plugin", "sink/time_series"}, {"every", {{"steps", 70}}},
                               {"params", {{"metrics", "kinetic_energy, contacts, wall_force_*"}, {"group", "series"}}}});
  doc["components"].push_back({{"id", "fabric"}, {"plugin", "sink/fabric_anisotropy"},
                               {"every", {{"metric", "kinetic_energy"}, {"delta", 1e-9}}}});
  doc["stages"] = json::array(
      {doc["stages"][0],
       {{"name", "consolidate"}, {"components", {"hertz", "rolling", "iso", "macro", "series"}},
        {"until", {{"steps", 3000}}}},
       {{"name", "press"}, {"components", {"hertz", "rolling", "press", "macro", "series", "fabric"}},
        {"until", {{"steps", 2600}}}}});
  const std::int64_t kInConsolidation = 3000 + 1237, kInPress = 6000 + 1111;  // no multiples of 100 or 70
  const auto full = tmpdir("phase_full");
  run(doc, full.string(), "", {kInConsolidation, kInPress});
  const auto a = detail::read_checkpoint((full / "checkpoint_2_press.cbor").string());
  ASSERT_GT(a.at("metrics").at("contacts").get<double>(), 100.0);  // a dense, loaded packing
  for (const std::int64_t mid : {kInConsolidation, kInPress}) {
    SCOPED_TRACE("resumed at step " + std::to_string(mid));
    const auto part = tmpdir("phase_part");
    fs::create_directories(part);
    fs::copy_file(full / "results.h5", part / "results.h5");
    run(doc, part.string(), (full / ("checkpoint_step" + std::to_string(mid) + ".cbor")).string());
    const auto b = detail::read_checkpoint((part / "checkpoint_2_press.cbor").string());
    EXPECT_EQ(a.at("step"), b.at("step"));
    expect_same_particles(a, b);
    for (const char* g : {"macro", "series", "fabric"}) expect_same_series(full, part, g);
    rt::File f((part / "results.h5").string());
    const auto steps = rt::read<double>(f.id, "/series/series/step");
    ASSERT_GT(steps.size(), 60u);
    for (double st : steps)  // in phase with each stage's start (3000, 6000) or its end
      EXPECT_TRUE(st == 6000 || st == 8600 || std::fmod(st - (st < 6000 ? 3000 : 6000), 70) == 0) << st;
  }
}

// The team size changes between steps while other processes hold cores
// (thread_governor.hpp). Forced to switch between 1 and 2 threads every 7 steps, a run must
// end bit for bit where a 1-thread run ends: a change of team size costs no reproducibility.
TEST(Scheduler, ThreadChangesMidRunChangeNoBit) {
  const auto one = tmpdir("threads1"), flip = tmpdir("threadsflip");
  auto go = [](const fs::path& out, int threads, std::int64_t alternate) {
    json doc = small_doc();
    doc["stages"][0]["until"]["steps"] = 800;  // short: 2 threads on a loaded test machine are slow
    doc["stages"][1]["until"]["time"] = 2e-4;
    ASSERT_TRUE(validate_experiment(doc, test::registry()).empty());
    RunOptions o;
    o.out_dir = out.string();
    o.quiet = true;
    o.threads = threads;
    o.adapt_threads = false;
    o.alternate_threads_every = alternate;
    run_experiment(doc, test::registry(), o);
  };
  go(one, 1, 0);
  go(flip, 2, 7);
  const auto a = detail::read_checkpoint((one / "checkpoint_2_calm.cbor").string());
  const auto b = detail::read_checkpoint((flip / "checkpoint_2_calm.cbor").string());
  expect_same_particles(a, b);
  rt::File f((flip / "results.h5").string());
  const auto mean = rt::read<double>(f.id, "/series/stages/mean_threads");
  const auto changes = rt::read<double>(f.id, "/series/stages/thread_changes");
  ASSERT_EQ(mean.size(), 3u);
  EXPECT_NEAR(mean[0], 1.5, 0.01);  // half the steps at each size
  EXPECT_GT(changes[0], 100);       // 800 steps / 7
}
