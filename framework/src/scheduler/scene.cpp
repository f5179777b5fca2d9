#include "scene.hpp"

#include <cmath>

#include "grainlab/errors.hpp"

namespace grainlab::detail {

static std::array<double, 3> vec3(const json& v, const std::string& ptr) {
  if (!v.is_array() || v.size() != 3)
    throw InputError(ptr + ": expected an array of 3 numbers [x, y, z]");
  return {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
}

static std::uint16_t material_index(const SimState& s, const json& node, const std::string& ptr) {
  const std::string name = node.get<std::string>();
  const int m = s.materials.index(name);
  if (m < 0) throw InputError(ptr + ": unknown material '" + name + "'; define it under /materials");
  return static_cast<std::uint16_t>(m);
}

void apply_materials(const json& doc, const json* overrides, SimState& s) {
  s.materials.names.clear();
  s.materials.props.clear();
  for (const auto& [name, props] : doc.at("materials").items()) {
    s.materials.names.push_back(name);
    json p = props;
    if (overrides && overrides->contains(name))
      for (const auto& [k, v] : overrides->at(name).items()) p[k] = v;
    s.materials.props.push_back(p);
  }
  if (overrides)
    for (const auto& [name, _] : overrides->items())
      if (s.materials.index(name) < 0)
        throw InputError("/stages: material override for unknown material '" + name + "'");
  apply_material_pairs(doc, s);
}

// /material_pairs: coefficients for named pairs of materials, one entry per pair.
void apply_material_pairs(const json& doc, SimState& s) {
  s.materials.pairs.clear();
  if (!doc.contains("material_pairs")) return;
  const json& list = doc.at("material_pairs");
  for (std::size_t k = 0; k < list.size(); ++k) {
    const std::string ptr = "/material_pairs/" + std::to_string(k);
    const json& e = list.at(k);
    MaterialPair p;
    p.pointer = ptr;
    p.a = material_index(s, e.at("materials").at(0), ptr + "/materials/0");
    p.b = material_index(s, e.at("materials").at(1), ptr + "/materials/1");
    for (const auto& [key, v] : e.items())
      if (key != "materials") p.props[key] = v;
    for (const MaterialPair& q : s.materials.pairs)
      if ((q.a == p.a && q.b == p.b) || (q.a == p.b && q.b == p.a))
        throw InputError(ptr + "/materials: the pair " + s.materials.names[p.a] + ", " + s.materials.names[p.b] +
                         " is already set by " + q.pointer + "; give each pair once");
    s.materials.pairs.push_back(std::move(p));
  }
}

// A rigid material has no E: two rigid bodies would have no contact stiffness, and a rigid
// grain no shear-wave time step. Walls only.
void refuse_rigid_grains(const SimState& s) {
  const Particles& P = s.particles;
  std::vector<char> seen(s.materials.size(), 0);
  for (std::size_t i = 0; i < P.size(); ++i) {
    const std::size_t m = P.material[i];
    if (m >= seen.size() || seen[m]) continue;
    seen[m] = 1;
    if (s.materials.rigid(m))
      throw InputError("/materials/" + s.materials.names[m] + "/rigid: particle id " + std::to_string(P.id[i]) +
                       " is made of it; a rigid material is for walls only: give the grains' material E and nu");
  }
}

void build_scene(const json& doc, SimState& s) {
  apply_materials(doc, nullptr, s);
  if (doc.contains("gravity")) s.gravity = vec3(doc.at("gravity"), "/gravity");
  const json& dem = doc.at("dem");
  // Without dt the scheduler sets it at each stage from the contact models' critical step.
  s.dt = dem.value("dt", 0.0);
  if (dem.contains("dt") && !(s.dt > 0)) throw InputError("/dem/dt: must be > 0");

  s.walls = Walls{};
  if (!doc.contains("walls")) return;
  const json& w = doc.at("walls");
  if (w.contains("cuboid")) {
    const json& c = w.at("cuboid");
    const auto lo = vec3(c.at("lo"), "/walls/cuboid/lo");
    const auto hi = vec3(c.at("hi"), "/walls/cuboid/hi");
    const auto mat = material_index(s, c.at("material"), "/walls/cuboid/material");
    std::vector<std::string> omit;
    if (c.contains("omit")) omit = c.at("omit").get<std::vector<std::string>>();
    const char* axes = "xyz";
    s.walls.cell.present = omit.empty();
    for (int a = 0; a < 3; ++a) {
      if (!(hi[a] > lo[a]))
        throw InputError(std::string("/walls/cuboid: hi must exceed lo on axis ") + axes[a]);
      for (int side = 0; side < 2; ++side) {
        const std::string name = std::string(1, axes[a]) + (side ? "_hi" : "_lo");
        if (std::find(omit.begin(), omit.end(), name) != omit.end()) continue;
        Wall wall;
        wall.name = name;
        wall.n = {0, 0, 0};
        wall.n[a] = side ? -1.0 : 1.0;
        wall.offset = side ? -hi[a] : lo[a];
        wall.point = side ? hi : lo;  // a corner of the cell on this face
        wall.material = mat;
        s.walls.cell.index[a][side] = static_cast<int>(s.walls.list.size());
        s.walls.list.push_back(wall);
      }
    }
  }
  if (w.contains("planes")) {
    const json& ps = w.at("planes");
    for (std::size_t k = 0; k < ps.size(); ++k) {
      const std::string ptr = "/walls/planes/" + std::to_string(k);
      Wall wall;
      wall.name = ps[k].value("name", "plane" + std::to_string(k));
      auto n = vec3(ps[k].at("normal"), ptr + "/normal");
      const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      if (!(len > 0)) throw InputError(ptr + "/normal: must not be zero");
      for (auto& c : n) c /= len;
      const auto p = vec3(ps[k].at("point"), ptr + "/point");
      wall.n = n;
      wall.point = p;
      wall.offset = n[0] * p[0] + n[1] * p[1] + n[2] * p[2];
      wall.material = material_index(s, ps[k].at("material"), ptr + "/material");
      // A prescribed motion: the point moves at velocity, the plane turns about it.
      if (ps[k].contains("velocity") || ps[k].contains("angular_velocity")) {
        wall.prescribed = true;
        if (ps[k].contains("velocity")) wall.velocity = vec3(ps[k].at("velocity"), ptr + "/velocity");
        if (ps[k].contains("angular_velocity"))
          wall.omega = vec3(ps[k].at("angular_velocity"), ptr + "/angular_velocity");
        wall.speed = n[0] * wall.velocity[0] + n[1] * wall.velocity[1] + n[2] * wall.velocity[2];
      }
      s.walls.list.push_back(wall);
    }
  }
}

EngineOptions engine_options(const json& doc) {
  const json& dem = doc.at("dem");
  EngineOptions o;
  o.skin = dem.value("skin", 0.0);
  o.sort_every = dem.value("sort_every", 10);
  o.max_overlap_fraction = dem.value("max_overlap_fraction", 0.1);
  return o;
}

}  // namespace grainlab::detail
