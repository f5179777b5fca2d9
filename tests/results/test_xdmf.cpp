// snapshots.xdmf is well-formed XML, lists every snapshot as a time step, and each
// HDF5 reference names a dataset that exists in results.h5 with the stated dimensions.
#include <gtest/gtest.h>

#include <pugixml.hpp>
#include <sstream>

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
