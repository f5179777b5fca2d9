#include "grainlab/micromech/contact_set.hpp"

namespace grainlab::micromech {

namespace {
template <class F>
void each(ContactSet& s, F&& f) {
  for (auto* v : {&s.nx, &s.ny, &s.nz, &s.fn, &s.tx, &s.ty, &s.tz, &s.bx, &s.by, &s.bz}) f(*v);
}
}  // namespace

void ContactSet::reserve(std::size_t n) {
  each(*this, [n](std::vector<double>& v) { v.reserve(n); });
}

void ContactSet::clear() {
  each(*this, [](std::vector<double>& v) { v.clear(); });
}

void ContactSet::push(double n_x, double n_y, double n_z, double f_n, double t_x, double t_y,
                      double t_z, double b_x, double b_y, double b_z) {
  nx.push_back(n_x); ny.push_back(n_y); nz.push_back(n_z);
  fn.push_back(f_n);
  tx.push_back(t_x); ty.push_back(t_y); tz.push_back(t_z);
  bx.push_back(b_x); by.push_back(b_y); bz.push_back(b_z);
}

void ContactSet::append(const ContactSet& o) {
  auto cat = [](std::vector<double>& a, const std::vector<double>& b) {
    a.insert(a.end(), b.begin(), b.end());
  };
  cat(nx, o.nx); cat(ny, o.ny); cat(nz, o.nz); cat(fn, o.fn);
  cat(tx, o.tx); cat(ty, o.ty); cat(tz, o.tz);
  cat(bx, o.bx); cat(by, o.by); cat(bz, o.bz);
}

}  // namespace grainlab::micromech
