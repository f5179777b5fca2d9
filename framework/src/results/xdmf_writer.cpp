// snapshots.xdmf: an XDMF 3 temporal collection over /snapshots in results.h5, so ParaView
// (Xdmf3 reader) shows particles as points and touching contacts as lines (force chains),
// and the wall contacts, when recorded, as points at their contact points.
#include <pugixml.hpp>

#include <cstdio>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "grainlab/errors.hpp"
#include "hdf5_impl.hpp"

namespace grainlab {

namespace {

std::string fmt_double(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// <DataItem Format="HDF" ...>results.h5:/path</DataItem>
void data_item(pugi::xml_node parent, const std::string& dims, bool integer,
               const std::string& h5_name, const std::string& path) {
  auto d = parent.append_child("DataItem");
  d.append_attribute("Dimensions") = dims.c_str();
  d.append_attribute("NumberType") = integer ? "Int" : "Float";
  d.append_attribute("Precision") = "8";
  d.append_attribute("Format") = "HDF";
  d.text().set((h5_name + ":" + path).c_str());
}

void attribute(pugi::xml_node grid, const char* name, const char* type, const char* center,
               const std::string& dims, bool integer, const std::string& h5_name,
               const std::string& path) {
  auto a = grid.append_child("Attribute");
  a.append_attribute("Name") = name;
  a.append_attribute("AttributeType") = type;
  a.append_attribute("Center") = center;
  data_item(a, dims, integer, h5_name, path);
}

void geometry(pugi::xml_node grid, const std::string& n3, const std::string& h5_name,
              const std::string& base) {
  auto g = grid.append_child("Geometry");
  g.append_attribute("GeometryType") = "XYZ";
  data_item(g, n3, false, h5_name, base + "/position");
}

// A grid of `count` points (XDMF Polyvertex) on the connectivity dataset `vertices`; the
// caller adds its geometry and attributes.
pugi::xml_node point_grid(pugi::xml_node parent, const char* name, const std::string& count,
                          const std::string& h5_name, const std::string& vertices) {
  auto g = parent.append_child("Grid");
  g.append_attribute("Name") = name;
  g.append_attribute("GridType") = "Uniform";
  auto t = g.append_child("Topology");
  t.append_attribute("TopologyType") = "Polyvertex";
  t.append_attribute("NumberOfElements") = count.c_str();
  t.append_attribute("NodesPerElement") = "1";
  data_item(t, count, true, h5_name, vertices);
  return g;
}

// The fluid's rectilinear mesh (node coordinates per axis) with its cell-centred fields,
// a second grid of the time step's spatial collection (docs/results.md). XDMF orders the
// dimensions z, y, x, as the datasets are stored (cell c = i + nx (j + ny k)).
void fluid_grid(pugi::xml_node step, const SnapshotRecord& s, const std::string& h5_name,
                const std::string& base) {
  const std::size_t* nn = s.fluid_nodes;
  auto g = step.append_child("Grid");
  g.append_attribute("Name") = "fluid";
  g.append_attribute("GridType") = "Uniform";
  auto t = g.append_child("Topology");
  t.append_attribute("TopologyType") = "3DRectMesh";
  t.append_attribute("Dimensions") =
      (std::to_string(nn[2]) + " " + std::to_string(nn[1]) + " " + std::to_string(nn[0])).c_str();
  auto geo = g.append_child("Geometry");
  geo.append_attribute("GeometryType") = "VXVYVZ";
  const char* axes[3] = {"nodes_x", "nodes_y", "nodes_z"};
  for (int a = 0; a < 3; ++a)
    data_item(geo, std::to_string(nn[a]), false, h5_name, base + "/" + axes[a]);
  for (const auto& [name, shape] : s.fluid_cells) {
    std::string dims;
    for (std::size_t d : shape) dims += (dims.empty() ? "" : " ") + std::to_string(d);
    attribute(g, name.c_str(), shape.size() == 4 ? "Vector" : "Scalar", "Cell", dims, false,
              h5_name, base + "/cells/" + name);
  }
}

// One time step of the temporal collection: the snapshot's spatial collection (fluid
// cells, particles, contacts) appended to `parent`.
void step_grid(pugi::xml_node parent, const SnapshotRecord& s, const std::string& h5_name) {
  const std::string base = "/snapshots/" + s.group;
  const std::string n = std::to_string(s.particles), n3 = n + " 3";
  auto step = parent.append_child("Grid");
  step.append_attribute("Name") = (s.group + (s.label.empty() ? "" : " " + s.label)).c_str();
  step.append_attribute("GridType") = "Collection";
  step.append_attribute("CollectionType") = "Spatial";
  step.append_child("Time").append_attribute("Value") = fmt_double(s.time).c_str();
  if (s.fluid) fluid_grid(step, s, h5_name, base + "/fluid");
  if (s.particles == 0) return;  // nothing to draw; the time step stays listed

  auto pg = point_grid(step, "particles", n, h5_name, base + "/xdmf_vertices");
  geometry(pg, n3, h5_name, base);
  attribute(pg, "id", "Scalar", "Node", n, true, h5_name, base + "/id");
  attribute(pg, "radius", "Scalar", "Node", n, false, h5_name, base + "/radius");
  attribute(pg, "velocity", "Vector", "Node", n3, false, h5_name, base + "/velocity");
  attribute(pg, "omega", "Vector", "Node", n3, false, h5_name, base + "/omega");
  attribute(pg, "force", "Vector", "Node", n3, false, h5_name, base + "/force");
  attribute(pg, "force_magnitude", "Scalar", "Node", n, false, h5_name,
            base + "/force_magnitude");

  if (s.wall_contacts > 0) {
    // Wall contacts as points at the contact points (their own geometry), with the force.
    const std::string w = std::to_string(s.wall_contacts), wb = base + "/wall_contacts";
    auto wg = point_grid(step, "wall_contacts", w, h5_name, wb + "/xdmf_vertices");
    auto geo = wg.append_child("Geometry");
    geo.append_attribute("GeometryType") = "XYZ";
    data_item(geo, w + " 3", false, h5_name, wb + "/point");
    attribute(wg, "particle", "Scalar", "Node", w, true, h5_name, wb + "/particle");
    attribute(wg, "wall", "Scalar", "Node", w, true, h5_name, wb + "/wall");
    attribute(wg, "fn", "Scalar", "Node", w, false, h5_name, wb + "/fn");
    attribute(wg, "force", "Vector", "Node", w + " 3", false, h5_name, wb + "/force");
  }

  if (s.contacts == 0) return;
  // Contacts as 2-node lines between the particle centres, on the same points.
  const std::string m = std::to_string(s.contacts);
  auto cg = step.append_child("Grid");
  cg.append_attribute("Name") = "contacts";
  cg.append_attribute("GridType") = "Uniform";
  auto ct = cg.append_child("Topology");
  ct.append_attribute("TopologyType") = "Polyline";
  ct.append_attribute("NumberOfElements") = m.c_str();
  ct.append_attribute("NodesPerElement") = "2";
  data_item(ct, m + " 2", true, h5_name, base + "/contacts/nodes");
  geometry(cg, n3, h5_name, base);
  attribute(cg, "fn", "Scalar", "Cell", m, false, h5_name, base + "/contacts/fn");
  attribute(cg, "force", "Vector", "Cell", m + " 3", false, h5_name, base + "/contacts/force");
}

// The file around the steps. Fixed text, so that new steps go in before the footer.
constexpr const char* kHeader =
    "<?xml version=\"1.0\"?>\n"
    "<Xdmf Version=\"3.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n"
    "  <Domain>\n"
    "    <Grid Name=\"snapshots\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
constexpr const char* kFooter = "    </Grid>\n  </Domain>\n</Xdmf>\n";

std::string step_text(const SnapshotRecord& s, const std::string& h5_name) {
  pugi::xml_document doc;
  step_grid(doc, s, h5_name);
  std::ostringstream o;
  for (pugi::xml_node n : doc.children()) n.print(o, "  ", pugi::format_default, pugi::encoding_utf8, 3);
  return o.str();
}

}  // namespace

// Each snapshot adds one step: its text goes where the footer was, followed by the footer,
// in one write, so the cost of a snapshot does not grow with the number before it (the
// whole document was rebuilt and rewritten every time: quadratic). The file is rewritten
// whole (to a temporary, renamed over it: a reader never sees half a file) the first time,
// after a resume, or when the file is not the one this index wrote.
void XdmfIndex::write(const std::string& dir, const std::string& h5_name,
                      const std::vector<SnapshotRecord>& snapshots) {
  namespace fs = std::filesystem;
  const fs::path target = fs::path(dir) / "snapshots.xdmf";
  std::error_code ec;
  const bool appendable = written_ > 0 && snapshots.size() >= written_ &&
                          fs::file_size(target, ec) == body_end_ + std::strlen(kFooter) && !ec;
  if (!appendable) {
    std::string text = kHeader;
    for (const auto& s : snapshots) text += step_text(s, h5_name);
    body_end_ = text.size();
    text += kFooter;
    const fs::path tmp = fs::path(dir) / "snapshots.xdmf.tmp";
    {
      std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
      f << text;
      if (!f.flush()) {
        const int err = errno;
        f.close();
        fs::remove(tmp, ec);
        throw OutputError("cannot write " + tmp.string() + ": " + std::strerror(err));
      }
    }
    fs::rename(tmp, target, ec);  // atomic: a reader never sees half a file
    if (ec) throw OutputError("cannot write " + target.string() + ": " + ec.message());
    written_ = snapshots.size();
    return;
  }
  std::string add;
  for (std::size_t k = written_; k < snapshots.size(); ++k) add += step_text(snapshots[k], h5_name);
  const std::size_t body = add.size();
  add += kFooter;
  // One write of the new steps and the footer over the old footer: a killed process leaves
  // either the old file or the new one (a single write to a regular file is not torn by a
  // signal).
  std::FILE* f = std::fopen(target.c_str(), "r+b");
  if (!f) throw RunError("cannot open " + target.string() + " to add a snapshot");
  const bool ok = std::fseek(f, long(body_end_), SEEK_SET) == 0 &&
                  std::fwrite(add.data(), 1, add.size(), f) == add.size();
  const int err = ok ? 0 : errno;
  if (std::fclose(f) != 0 || !ok)  // a resume rewrites the index whole from results.h5
    throw OutputError("cannot write " + target.string() + ": " + std::strerror(err ? err : errno));
  body_end_ += body;
  written_ = snapshots.size();
}

}  // namespace grainlab
