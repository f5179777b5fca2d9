#include "grainlab/particles.hpp"

#include <numbers>

#include "grainlab/errors.hpp"

namespace grainlab {

void Particles::resize(std::size_t n) {
  id.resize(n);
  for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &wx, &wy, &wz, &fx, &fy, &fz, &tx, &ty, &tz,
                  &radius, &mass, &inertia, &inv_mass, &inv_inertia})
    v->resize(n, 0.0);
  material.resize(n, 0);
  for (auto& f : fields)
    for (auto& c : f.columns) c.resize(n, 0.0);
}

void Particles::reserve(std::size_t n) {
  id.reserve(n);
  for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &wx, &wy, &wz, &fx, &fy, &fz, &tx, &ty, &tz,
                  &radius, &mass, &inertia, &inv_mass, &inv_inertia})
    v->reserve(n);
  material.reserve(n);
  for (auto& f : fields)
    for (auto& c : f.columns) c.reserve(n);
}

ParticleField& Particles::field(const std::string& name, std::size_t components) {
  if (ParticleField* f = find_field(name)) {
    if (f->columns.size() != components)
      throw InputError("particle field '" + name + "' exists with " +
                       std::to_string(f->columns.size()) + " components, asked for " +
                       std::to_string(components) + ": two components own it differently");
    return *f;
  }
  fields.push_back({name, std::vector<std::vector<double>>(components, std::vector<double>(size(), 0.0))});
  return fields.back();
}

ParticleField* Particles::find_field(const std::string& name) {
  for (auto& f : fields)
    if (f.name == name) return &f;
  return nullptr;
}
const ParticleField* Particles::find_field(const std::string& name) const {
  for (const auto& f : fields)
    if (f.name == name) return &f;
  return nullptr;
}

void Particles::add(std::int64_t gid, double px, double py, double pz, double r, double density,
                    std::uint16_t mat, double pvx, double pvy, double pvz, double pwx,
                    double pwy, double pwz) {
  const double m = density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double I = 0.4 * m * r * r;  // solid sphere
  id.push_back(gid);
  x.push_back(px); y.push_back(py); z.push_back(pz);
  vx.push_back(pvx); vy.push_back(pvy); vz.push_back(pvz);
  wx.push_back(pwx); wy.push_back(pwy); wz.push_back(pwz);
  for (auto* v : {&fx, &fy, &fz, &tx, &ty, &tz}) v->push_back(0.0);
  radius.push_back(r); mass.push_back(m); inertia.push_back(I);
  inv_mass.push_back(1.0 / m); inv_inertia.push_back(1.0 / I);
  material.push_back(mat);
  for (auto& f : fields)
    for (auto& c : f.columns) c.push_back(0.0);
}

template <class T>
static void apply(std::vector<T>& v, const std::vector<std::uint32_t>& order) {
  std::vector<T> out(v.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = v[order[k]];
  v.swap(out);
}

void Particles::permute(const std::vector<std::uint32_t>& order) {
  apply(id, order);
  for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &wx, &wy, &wz, &fx, &fy, &fz, &tx, &ty, &tz,
                  &radius, &mass, &inertia, &inv_mass, &inv_inertia})
    apply(*v, order);
  apply(material, order);
  for (auto& f : fields)
    for (auto& c : f.columns) apply(c, order);
}

void Particles::zero_forces() {
  for (auto* v : {&fx, &fy, &fz, &tx, &ty, &tz}) std::fill(v->begin(), v->end(), 0.0);
}

double Particles::solid_volume() const {
  double s = 0;
  for (double r : radius) s += r * r * r;
  return 4.0 / 3.0 * std::numbers::pi * s;
}

}  // namespace grainlab
