#include "grainlab/walls.hpp"

#include <cmath>

#include "grainlab/errors.hpp"

namespace grainlab {

static const Wall& cell_wall(const Walls& w, int axis, int side) {
  if (!w.cell.present || w.cell.index[axis][side] < 0)
    throw RunError("the scene has no cuboid cell wall on axis " + std::to_string(axis) +
                   (side ? " (upper)" : " (lower)") + "; this component needs a closed cell");
  return w.list[w.cell.index[axis][side]];
}

// Lower wall: normal +axis, plane x_axis = offset. Upper wall: normal -axis, so
// -x_axis = offset, i.e. the face is at -offset.
double Walls::lo(int axis) const { return cell_wall(*this, axis, 0).offset; }
double Walls::hi(int axis) const { return -cell_wall(*this, axis, 1).offset; }

double Walls::contact_stress(int axis) const {
  const Wall& a = cell_wall(*this, axis, 0);
  const Wall& b = cell_wall(*this, axis, 1);
  const int o1 = (axis + 1) % 3, o2 = (axis + 2) % 3;
  const double area = length(o1) * length(o2);
  // Force on the wall from the particles, projected on the wall's inward normal: a
  // compressed wall is pushed outward, i.e. against n.
  const double fa = -(a.force[0] * a.n[0] + a.force[1] * a.n[1] + a.force[2] * a.n[2]);
  const double fb = -(b.force[0] * b.n[0] + b.force[1] * b.n[1] + b.force[2] * b.n[2]);
  return 0.5 * (fa + fb) / area;
}

void Walls::set_strain_rate(int axis, double rate) {
  const double v = 0.5 * rate * length(axis);
  list[cell.index[axis][0]].speed = v;  // lower wall moves +axis (into the domain)
  list[cell.index[axis][1]].speed = v;  // upper wall moves -axis (into the domain)
}

}  // namespace grainlab
