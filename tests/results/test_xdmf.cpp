// snapshots.xdmf is well-formed XML, lists every snapshot as a time step, and each
// HDF5 reference names a dataset that exists in results.h5 with the stated dimensions.
#include <gtest/gtest.h>

#include <pugixml.hpp>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>

#include "grainlab/component.hpp"
#include "grainlab/errors.hpp"
#include "grainlab/hdf5_recorder.hpp"
#include "h5_read.hpp"
#include "snapshot_scene.hpp"

namespace {

std::vector<hsize_t> parse_dims(const char* s) {
  std::vector<hsize_t> d;
  std::istringstream in(s);
  for (hsize_t v; in >> v;) d.push_back(v);
  return d;
}

}  // namespace

TEST(Xdmf, IndexesEverySnapshotWithExistingDatasets) {
  rt::TempDir dir("xdmf");
  rt::SnapScene sc;
  const std::vector<double> times{0.125, 0.25, 0.5};
  {
    grainlab::Hdf5Recorder rec(dir.str());
    for (double t : times) {
      sc.s.time = t;
      rec.snapshot(sc.s, "t");
    }
  }
  pugi::xml_document doc;
  auto parsed = doc.load_file((dir.path / "snapshots.xdmf").c_str());
  ASSERT_TRUE(parsed) << parsed.description();
  auto root = doc.child("Xdmf");
  EXPECT_STREQ(root.attribute("Version").value(), "3.0");
  auto temporal = root.child("Domain").child("Grid");
  EXPECT_STREQ(temporal.attribute("CollectionType").value(), "Temporal");

  rt::File f(dir.h5());
  std::size_t steps = 0, items = 0;
  for (auto step : temporal.children("Grid")) {
    ASSERT_LT(steps, times.size());
    EXPECT_EQ(step.child("Time").attribute("Value").as_double(), times[steps]);
    auto particles = step.find_child_by_attribute("Grid", "Name", "particles");
    auto contacts = step.find_child_by_attribute("Grid", "Name", "contacts");
    ASSERT_TRUE(particles && contacts);
    EXPECT_STREQ(particles.child("Topology").attribute("TopologyType").value(), "Polyvertex");
    EXPECT_EQ(particles.child("Topology").attribute("NumberOfElements").as_int(), 4);
    EXPECT_STREQ(contacts.child("Topology").attribute("TopologyType").value(), "Polyline");
    EXPECT_EQ(contacts.child("Topology").attribute("NumberOfElements").as_int(), 2);  // touching only
    for (const char* a : {"radius", "velocity", "force_magnitude"})
      EXPECT_TRUE(particles.find_child_by_attribute("Attribute", "Name", a)) << a;
    EXPECT_TRUE(contacts.find_child_by_attribute("Attribute", "Name", "fn"));
    ++steps;
  }
  EXPECT_EQ(steps, times.size());

  // Every heavy-data reference: "results.h5:/path" with dimensions matching the dataset.
  for (auto x : doc.select_nodes("//DataItem")) {
    auto item = x.node();
    EXPECT_STREQ(item.attribute("Format").value(), "HDF");
    std::string ref = item.text().get();
    auto colon = ref.find(':');
    ASSERT_NE(colon, std::string::npos) << ref;
    EXPECT_EQ(ref.substr(0, colon), "results.h5");  // relative to the .xdmf's folder
    std::string path = ref.substr(colon + 1);
    ASSERT_TRUE(rt::exists(f.id, path)) << path;
    EXPECT_EQ(rt::dims(f.id, path), parse_dims(item.attribute("Dimensions").value())) << path;
    ++items;
  }
  EXPECT_GT(items, 3 * 8u);
}

namespace {

// A fluid with a 2 x 3 x 4 rectilinear mesh (uneven spacing) writing one scalar and one
// vector cell field, as docs/results.md lays them out.
class GridFluid : public grainlab::FluidSolver {
 public:
  void advance(grainlab::SimState&, double) override {}
  double pore_pressure() const override { return 0; }
  void write_fields(const grainlab::SimState&, grainlab::Recorder& r,
                    const std::string& group) const override {
    const std::vector<double> x{0, 1, 3}, y{0, 0.5, 1, 2}, z{-1, 0, 1, 2, 4};
    r.array(group + "/nodes_x", x, {3});
    r.array(group + "/nodes_y", y, {4});
    r.array(group + "/nodes_z", z, {5});
    std::vector<double> a(24), v(72);
    for (std::size_t c = 0; c < 24; ++c) a[c] = double(c), v[3 * c] = double(c);
    r.array(group + "/cells/fluid_fraction", a, {4, 3, 2});
    r.array(group + "/cells/solid_velocity", v, {4, 3, 2, 3});
  }
};

// A fluid whose cell field does not match its nodes: the recorder must refuse it.
class BadGridFluid : public GridFluid {
 public:
  void write_fields(const grainlab::SimState& s, grainlab::Recorder& r,
                    const std::string& group) const override {
    GridFluid::write_fields(s, r, group);
    std::vector<double> a(24);
    r.array(group + "/cells/pressure", a, {2, 3, 4});  // x-fastest order reversed
  }
};

}  // namespace

TEST(Xdmf, FluidCellFieldsAreASecondGridOfTheTimeStep) {
  rt::TempDir dir("xdmf_fluid");
  rt::SnapScene sc;
  GridFluid fluid;
  {
    grainlab::Hdf5Recorder rec(dir.str());
    rec.snapshot(sc.s, "dry");  // no fluid: no fluid grid
    sc.s.fluid = &fluid;
    sc.s.time = 0.25;
    rec.snapshot(sc.s, "wet");
  }
  pugi::xml_document doc;
  ASSERT_TRUE(doc.load_file((dir.path / "snapshots.xdmf").c_str()));
  auto temporal = doc.child("Xdmf").child("Domain").child("Grid");
  std::vector<pugi::xml_node> steps;
  for (auto st : temporal.children("Grid")) steps.push_back(st);
  ASSERT_EQ(steps.size(), 2u);
  EXPECT_FALSE(steps[0].find_child_by_attribute("Grid", "Name", "fluid"));
  auto g = steps[1].find_child_by_attribute("Grid", "Name", "fluid");
  ASSERT_TRUE(g);
  EXPECT_TRUE(steps[1].find_child_by_attribute("Grid", "Name", "particles"));  // same time step
  EXPECT_STREQ(g.child("Topology").attribute("TopologyType").value(), "3DRectMesh");
  EXPECT_STREQ(g.child("Topology").attribute("Dimensions").value(), "5 4 3");  // nodes z y x
  EXPECT_STREQ(g.child("Geometry").attribute("GeometryType").value(), "VXVYVZ");
  std::vector<std::string> geo;
  for (auto d : g.child("Geometry").children("DataItem")) geo.push_back(d.text().get());
  ASSERT_EQ(geo.size(), 3u);
  EXPECT_EQ(geo[0], "results.h5:/snapshots/00001/fluid/nodes_x");
  EXPECT_EQ(geo[2], "results.h5:/snapshots/00001/fluid/nodes_z");
  auto af = g.find_child_by_attribute("Attribute", "Name", "fluid_fraction");
  auto vs = g.find_child_by_attribute("Attribute", "Name", "solid_velocity");
  ASSERT_TRUE(af && vs);
  EXPECT_STREQ(af.attribute("Center").value(), "Cell");
  EXPECT_STREQ(af.attribute("AttributeType").value(), "Scalar");
  EXPECT_STREQ(vs.attribute("AttributeType").value(), "Vector");
  EXPECT_STREQ(af.child("DataItem").attribute("Dimensions").value(), "4 3 2");
  EXPECT_STREQ(vs.child("DataItem").attribute("Dimensions").value(), "4 3 2 3");
  // Each reference exists with the stated shape (the whole-file check of the test above).
  rt::File f(dir.h5());
  for (auto x : g.select_nodes(".//DataItem")) {
    std::string ref = x.node().text().get();
    std::string path = ref.substr(ref.find(':') + 1);
    ASSERT_TRUE(rt::exists(f.id, path)) << path;
    EXPECT_EQ(rt::dims(f.id, path), parse_dims(x.node().attribute("Dimensions").value())) << path;
  }
}

TEST(Xdmf, FluidFieldOffTheMeshIsRefused) {
  rt::TempDir dir("xdmf_badfluid");
  rt::SnapScene sc;
  BadGridFluid fluid;
  sc.s.fluid = &fluid;
  grainlab::Hdf5Recorder rec(dir.str());
  try {
    rec.snapshot(sc.s, "wet");
    FAIL() << "a cell field of shape {2, 3, 4} on a 2 x 3 x 4 mesh was accepted";
  } catch (const grainlab::RunError& e) {
    EXPECT_NE(std::string(e.what()).find("/snapshots/00000/fluid/cells/pressure"), std::string::npos) << e.what();
  }
}

TEST(Xdmf, EachSnapshotAppendsAndTheFileEqualsAWholeRewrite) {
  // The index grows by appending each snapshot's step before the footer, so the cost of a
  // snapshot does not grow with those before it (the whole document used to be rebuilt:
  // 250 / 2000 one-particle snapshots took 1.3 / 64 s). Here 800 snapshots of the 4-grain
  // scene, timed in halves: the second half (snapshots 401-800, each appended to an index
  // twice as long) may take at most 2x the first (quadratic would be ~3x; the HDF5 side is
  // linear) - a generous bound for a shared machine. And the appended file is byte for byte
  // the file a fresh index of the same snapshots writes (resume rewrites it whole).
  rt::TempDir dir("xdmf_append");
  rt::SnapScene sc;
  std::string appended;
  double first = 0, second = 0;
  {
    grainlab::Hdf5Recorder rec(dir.str());
    for (int half = 0; half < 2; ++half) {
      const auto t0 = std::chrono::steady_clock::now();
      for (int k = 0; k < 400; ++k) {
        sc.s.time = 1e-3 * (400 * half + k);
        rec.snapshot(sc.s, "t");
      }
      const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      (half == 0 ? first : second) = dt;
    }
  }
  std::ifstream a(dir.path / "snapshots.xdmf");
  appended.assign(std::istreambuf_iterator<char>(a), std::istreambuf_iterator<char>());
  {
    grainlab::Hdf5Recorder again(dir.str(), true);  // reopened: the index is written whole
    sc.s.time = 1.0;
    again.snapshot(sc.s, "t");
  }
  std::ifstream b(dir.path / "snapshots.xdmf");
  const std::string whole((std::istreambuf_iterator<char>(b)), std::istreambuf_iterator<char>());
  std::printf("  800 snapshots: first 400 in %.3f s, second 400 in %.3f s; index %zu bytes\n", first, second,
              appended.size());
  EXPECT_LT(second, 2.0 * first);
  // The reopened index holds the 800 steps unchanged, then the 801st.
  const std::size_t footer = appended.rfind("    </Grid>\n  </Domain>");
  ASSERT_NE(footer, std::string::npos);
  EXPECT_EQ(whole.substr(0, footer), appended.substr(0, footer));
  pugi::xml_document doc;
  ASSERT_TRUE(doc.load_string(whole.c_str()));
  std::size_t steps = 0;
  for (auto g : doc.child("Xdmf").child("Domain").child("Grid").children("Grid")) steps += bool(g);
  EXPECT_EQ(steps, 801u);
}
