// results.h5 written by Hdf5Recorder, read back with the plain HDF5 C API. Values are
// compared exactly: float64 data written and read as float64 must round-trip bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <regex>

#include "grainlab/errors.hpp"
#include "grainlab/hdf5_recorder.hpp"
#include "grainlab/version.hpp"
#include "h5_read.hpp"
#include "snapshot_scene.hpp"

using grainlab::Hdf5Recorder;

namespace {

std::vector<std::pair<std::string, double>> macro_row(int k) {
  return {{"time", k * 0.5}, {"axial_strain", k * 1e-4}, {"q", std::sin(0.01 * k) * 1e5}};
}

}  // namespace

TEST(Hdf5Recorder, SeriesRoundTripExactly) {
  rt::TempDir dir("series");
  const int rows = 1000;  // several 256-row blocks plus a partial one
  {
    Hdf5Recorder rec(dir.str());
    for (int k = 0; k < rows; ++k) rec.row("macro", macro_row(k));
    for (int k = 0; k < 3; ++k) rec.row("fabric", {{"axial_strain", k * 0.25}, {"a_r_d", -k * 1.5}});
    EXPECT_EQ(rec.series_rows("macro"), std::size_t(rows));
    EXPECT_EQ(rec.series_rows("none"), 0u);
  }  // destructor flushes
  rt::File f(dir.h5());
  EXPECT_EQ(rt::attr_string(f.id, "/series/macro", "columns"), "time,axial_strain,q");
  auto t = rt::read<double>(f.id, "/series/macro/time");
  auto q = rt::read<double>(f.id, "/series/macro/q");
  ASSERT_EQ(t.size(), std::size_t(rows));
  ASSERT_EQ(q.size(), std::size_t(rows));
  for (int k = 0; k < rows; ++k) {
    auto expect = macro_row(k);
    ASSERT_EQ(t[k], expect[0].second) << k;
    ASSERT_EQ(q[k], expect[2].second) << k;
  }
  auto a = rt::read<double>(f.id, "/series/fabric/a_r_d");
  EXPECT_EQ(a, (std::vector<double>{0.0, -1.5, -3.0}));
}

TEST(Hdf5Recorder, RowWithOtherColumnsIsRejected) {
  rt::TempDir dir("columns");
  Hdf5Recorder rec(dir.str());
  rec.row("macro", {{"time", 0}, {"q", 1}});
  try {
    rec.row("macro", {{"q", 1}, {"time", 0}});
    FAIL() << "reordered columns accepted";
  } catch (const grainlab::RunError& e) {
    EXPECT_NE(std::string(e.what()).find("/series/macro"), std::string::npos) << e.what();
  }
  EXPECT_THROW(rec.row("bad", {{"a/b", 1}}), grainlab::RunError);
  EXPECT_THROW(rec.row("dup", {{"a", 1}, {"a", 2}}), grainlab::RunError);
}

TEST(Hdf5Recorder, ArraysAreWrittenAndReplaced) {
  rt::TempDir dir("arrays");
  std::vector<double> h(18 * 36);
  for (std::size_t k = 0; k < h.size(); ++k) h[k] = 0.5 * static_cast<double>(k);
  {
    Hdf5Recorder rec(dir.str());
    rec.array("/histograms/peak/normals", h, {18, 36});
    rec.array("/histograms/peak/normals", std::vector<double>(h.size(), 2.0), {18, 36});  // in place
    rec.array("/other/v", h, {18, 36});
    rec.array("/other/v", std::vector<double>{1, 2, 3}, {3});  // new shape: replaced
    std::vector<std::int64_t> ids{5, -7, 1LL << 40};
    rec.array_int("/ids", ids, {3});
    rec.attribute("/histograms/peak", "axial_strain", 0.0625);
    rec.attribute("/histograms/peak/normals", "unit", "1/sr");
    rec.attribute("/new/group", "note", "created");
    EXPECT_THROW(rec.array("/x", h, {5, 5}), grainlab::RunError);  // 25 != 648 values
    EXPECT_THROW(rec.array("relative", h, {18, 36}), grainlab::RunError);
  }
  rt::File f(dir.h5());
  EXPECT_EQ(rt::dims(f.id, "/histograms/peak/normals"), (std::vector<hsize_t>{18, 36}));
  EXPECT_EQ(rt::read<double>(f.id, "/histograms/peak/normals"), std::vector<double>(h.size(), 2.0));
  EXPECT_EQ(rt::read<double>(f.id, "/other/v"), (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(rt::read<std::int64_t>(f.id, "/ids"), (std::vector<std::int64_t>{5, -7, 1LL << 40}));
  EXPECT_EQ(rt::attr_double(f.id, "/histograms/peak", "axial_strain"), 0.0625);
  EXPECT_EQ(rt::attr_string(f.id, "/histograms/peak/normals", "unit"), "1/sr");
  EXPECT_EQ(rt::attr_string(f.id, "/new/group", "note"), "created");
  EXPECT_FALSE(rt::exists(f.id, "/x"));
}

TEST(Hdf5Recorder, MetadataHoldsConfigVersionsAndHost) {
  rt::TempDir dir("meta");
  const grainlab::json config = {{"experiment", "drained_b0"}, {"dem", {{"dt", 1e-7}}},
                                 {"name_utf8", "\xCF\x86'"}};
  const grainlab::json plugins = grainlab::json::array(
      {{{"name", "contact/hertz_mindlin"}, {"version", "1.0"}}});
  {
    Hdf5Recorder rec(dir.str());
    rec.write_metadata(config, plugins);
  }
  rt::File f(dir.h5());
  EXPECT_EQ(grainlab::json::parse(rt::attr_string(f.id, "/meta", "config_json")), config);
  EXPECT_EQ(grainlab::json::parse(rt::attr_string(f.id, "/meta", "plugins_json")), plugins);
  EXPECT_EQ(rt::attr_string(f.id, "/meta", "grainlab_version"), grainlab::kVersion);
  EXPECT_EQ(rt::attr_string(f.id, "/meta", "git_revision"), grainlab::git_revision());
  EXPECT_TRUE(std::regex_match(rt::attr_string(f.id, "/meta", "created"),
                               std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ)")));
  EXPECT_FALSE(rt::attr_string(f.id, "/meta", "hostname").empty());
}

TEST(Hdf5Recorder, ResumedRunKeepsCreationTime) {
  rt::TempDir dir("resume_meta");
  { Hdf5Recorder(dir.str()).write_metadata({{"experiment", "a"}}, grainlab::json::array()); }
  std::string created;
  {
    rt::File f(dir.h5());
    created = rt::attr_string(f.id, "/meta", "created");
  }
  { Hdf5Recorder(dir.str(), true).write_metadata({{"experiment", "a"}}, grainlab::json::array()); }
  rt::File f(dir.h5());
  EXPECT_EQ(rt::attr_string(f.id, "/meta", "created"), created);
  EXPECT_FALSE(rt::attr_string(f.id, "/meta", "resumed").empty());
}

TEST(Hdf5Recorder, SnapshotHoldsParticlesAndTouchingContacts) {
  rt::TempDir dir("snapshot");
  rt::SnapScene sc;
  {
    Hdf5Recorder rec(dir.str());
    rec.snapshot(sc.s, "peak");
    sc.s.time = 0.25;
    sc.s.step = 84;
    rec.snapshot(sc.s, "residual");
    EXPECT_EQ(rec.snapshot_count(), 2u);
  }
  rt::File f(dir.h5());
  const std::string g = "/snapshots/00000";
  EXPECT_EQ(rt::read<std::int64_t>(f.id, g + "/id"), (std::vector<std::int64_t>{10, 11, 12, 13}));
  EXPECT_EQ(rt::dims(f.id, g + "/position"), (std::vector<hsize_t>{4, 3}));
  auto pos = rt::read<double>(f.id, g + "/position");
  EXPECT_EQ(pos, (std::vector<double>{0, 0.5, -1, 1.75, 0.5, -1, 3.25, 0.5, -1, 6, 0.5, -1}));
  EXPECT_EQ(rt::read<double>(f.id, g + "/radius"), std::vector<double>(4, 1.0));
  auto vel = rt::read<double>(f.id, g + "/velocity");
  EXPECT_EQ(vel, (std::vector<double>{1, 0.5, 0, 2, 0.25, 0, 3, 0, 0, 4, -0.5, 0}));
  auto om = rt::read<double>(f.id, g + "/omega");
  EXPECT_EQ(om, (std::vector<double>{0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 2}));
  auto force = rt::read<double>(f.id, g + "/force");
  EXPECT_EQ(force, (std::vector<double>{3, 4, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}));
  EXPECT_EQ(rt::read<double>(f.id, g + "/force_magnitude"), (std::vector<double>{5, 0, 0, 0}));
  EXPECT_EQ(rt::attr_double(f.id, g, "time"), 0.125);
  EXPECT_EQ(rt::attr_double(f.id, g, "step"), 42);
  EXPECT_EQ(rt::attr_string(f.id, g, "stage"), "shear");
  EXPECT_EQ(rt::attr_string(f.id, g, "label"), "peak");
  EXPECT_EQ(rt::attr_string(f.id, "/snapshots/00001", "label"), "residual");
  EXPECT_EQ(rt::attr_double(f.id, "/snapshots/00001", "time"), 0.25);

  // Only the two touching pairs; i, j as particle ids; point = x_i - (r_i - overlap/2) n;
  // force = fn n + ft.
  EXPECT_EQ(rt::read<std::int64_t>(f.id, g + "/contacts/i"), (std::vector<std::int64_t>{11, 12}));
  EXPECT_EQ(rt::read<std::int64_t>(f.id, g + "/contacts/j"), (std::vector<std::int64_t>{10, 11}));
  EXPECT_EQ(rt::read<std::int64_t>(f.id, g + "/contacts/nodes"),
            (std::vector<std::int64_t>{1, 0, 2, 1}));
  EXPECT_EQ(rt::read<double>(f.id, g + "/contacts/fn"), (std::vector<double>{8, 16}));
  EXPECT_EQ(rt::read<double>(f.id, g + "/contacts/point"),
            (std::vector<double>{0.875, 0.5, -1, 2.5, 0.5, -1}));
  EXPECT_EQ(rt::read<double>(f.id, g + "/contacts/force"),
            (std::vector<double>{8, 0.5, 0.125, 16, -0.25, 0}));
}

TEST(Hdf5Recorder, SnapshotRejectsInconsistentState) {
  rt::TempDir dir("badsnap");
  rt::SnapScene sc;
  sc.i[1] = 9;  // a contact with a particle that does not exist
  Hdf5Recorder rec(dir.str());
  EXPECT_THROW(rec.snapshot(sc.s, "x"), grainlab::RunError);
  sc.i[1] = 2;
  sc.s.particles.vy.pop_back();
  EXPECT_THROW(rec.snapshot(sc.s, "x"), grainlab::RunError);
  EXPECT_EQ(rec.snapshot_count(), 0u);
}

TEST(Hdf5Recorder, AppendContinuesSeriesAndSnapshotsAndTruncates) {
  rt::TempDir dir("append");
  rt::SnapScene sc;
  {
    Hdf5Recorder rec(dir.str());
    for (int k = 0; k < 300; ++k) rec.row("macro", macro_row(k));
    rec.snapshot(sc.s, "stage_end");
  }
  {
    Hdf5Recorder rec(dir.str(), /*append=*/true);
    EXPECT_EQ(rec.series_rows("macro"), 300u);
    EXPECT_EQ(rec.snapshot_count(), 1u);
    // a resumed run drops what came after its checkpoint, then continues
    rec.truncate_series("macro", 290);
    for (int k = 290; k < 310; ++k) rec.row("macro", macro_row(k));
    rec.snapshot(sc.s, "resumed");
    EXPECT_THROW(rec.row("macro", {{"time", 1}}), grainlab::RunError);
    EXPECT_THROW(rec.truncate_series("macro", 1000), grainlab::RunError);
  }
  rt::File f(dir.h5());
  auto t = rt::read<double>(f.id, "/series/macro/time");
  ASSERT_EQ(t.size(), 310u);
  for (int k = 0; k < 310; ++k) ASSERT_EQ(t[k], k * 0.5) << k;
  EXPECT_EQ(rt::attr_string(f.id, "/snapshots/00001", "label"), "resumed");
}

TEST(Hdf5Recorder, AppendToMissingFileFails) {
  rt::TempDir dir("nofile");
  EXPECT_THROW(Hdf5Recorder(dir.str(), true), grainlab::RunError);
}
