#include "grainlab/micromech/gather.hpp"

#include "grainlab/errors.hpp"

namespace grainlab::micromech {

namespace {
void check_index(std::size_t i, std::size_t n, const char* what) {
  if (i >= n)
    throw RunError(std::string("micromechanics: a contact's ") + what +
                   " index is outside the particle arrays (batch and particles out of step)");
}
}  // namespace

ContactSet gather_pairs(const SimState& s) {
  const ContactBatch& b = s.pp;
  const Particles& p = s.particles;
  ContactSet c;
  c.reserve(b.n / 2);
  for (std::size_t k = 0; k < b.n; ++k) {
    if (!(b.overlap[k] > 0)) continue;
    const std::size_t i = b.i[k], j = b.j[k];
    check_index(i, p.size(), "i");
    check_index(j, p.size(), "j");
    c.push(b.nx[k], b.ny[k], b.nz[k], b.fn[k], b.ftx[k], b.fty[k], b.ftz[k],
           p.x[i] - p.x[j], p.y[i] - p.y[j], p.z[i] - p.z[j]);
  }
  return c;
}

ContactSet gather_walls(const SimState& s) {
  const ContactBatch& b = s.pw;
  const Particles& p = s.particles;
  ContactSet c;
  for (std::size_t k = 0; k < b.n; ++k) {
    if (!(b.overlap[k] > 0)) continue;
    const std::size_t i = b.i[k];
    check_index(i, p.size(), "i");
    const double d = p.radius[i] - b.overlap[k];
    c.push(b.nx[k], b.ny[k], b.nz[k], b.fn[k], b.ftx[k], b.fty[k], b.ftz[k],
           d * b.nx[k], d * b.ny[k], d * b.nz[k]);
  }
  return c;
}

double averaging_volume(const SimState& s, const Params& p) {
  if (s.walls.cell.present) {
    bool complete = true;
    for (const auto& axis : s.walls.cell.index)
      for (int w : axis) complete = complete && w >= 0;
    if (complete) return s.walls.volume();
  }
  const double v = p.has("volume") ? p.num("volume") : 0.0;
  if (!(v > 0))
    throw InputError(p.pointer() +
                     "/volume: the scene has no complete cuboid cell, so the averaging volume "
                     "must be given; expected a volume > 0 (m^3)");
  return v;
}

int axis_from_name(const Params& p, const std::string& key) {
  const std::string a = p.str(key);
  if (a == "x") return 0;
  if (a == "y") return 1;
  if (a == "z") return 2;
  throw InputError(p.pointer() + "/" + key + ": '" + a + "' is not an axis; expected x, y or z");
}

std::vector<ParamDecl> common_params() {
  return {
      P("volume", ParamType::Number, "m^3",
        "averaging volume; 0 = the cuboid cell's volume (required when there is no cell)")
          .def(0.0).min(0),
      P("polar_axis", ParamType::String, "",
        "global axis taken as n1 (the polar axis of the orientation bins): the sigma_1 axis")
          .def("x").choices({"x", "y", "z"}),
  };
}

Anisotropy analyse(const ContactSet& pairs, const SphereBins& bins) {
  return analyse(pairs, bins, accumulate(bins, pairs));
}

Anisotropy analyse(const ContactSet& pairs, const SphereBins& bins, const BinSums& sums) {
  Anisotropy a;
  a.contacts = pairs.size();
  a.R = fabric_tensor(pairs);
  a.ar = pairs.size() ? fabric_anisotropy(a.R) : Mat3(Mat3::Zero());
  a.binned = binned_force_anisotropy(bins, sums);
  a.direct = direct_force_anisotropy(pairs, a.ar);
  return a;
}

}  // namespace grainlab::micromech
