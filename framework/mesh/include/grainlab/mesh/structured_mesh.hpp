#pragma once
// A structured hexahedral mesh of nx x ny x nz cells filling the box between the six walls
// of a cuboid cell, following the walls as they move (Eq. 19), with the swept volume of
// every face over a move so that the space conservation law holds exactly:
//     V_new(c) - V_old(c) = sum over c's faces of the swept volume (outward)   (docs/mesh.md)
// Flat arrays throughout. Cell index c = i + nx (j + ny k). Faces normal to axis a are
// indexed like cells with n_a + 1 positions along a (face f = i + (nx+1) (j + ny k) for x;
// i + nx (j + (ny+1) k) for y; i + nx (j + ny k) for z); face i of axis x is the lower face
// of cell i and the upper face of cell i - 1.
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "grainlab/walls.hpp"

namespace grainlab::mesh {

using Vec3 = std::array<double, 3>;
using Index3 = std::array<int, 3>;

struct Box {
  Vec3 lo{0, 0, 0}, hi{0, 0, 0};
};

// The box between the walls' inner faces (Walls::lo/hi). Throws InputError naming `who`
// when the scene has no complete cuboid cell or the walls have crossed.
Box box_of(const Walls& w, const std::string& who);

class StructuredMesh {
 public:
  // n cells per axis (each >= 1) uniformly spanning `box` (hi > lo on every axis).
  // Throws InputError naming `who` and the bad value otherwise.
  StructuredMesh(const Index3& n, const Box& box, const std::string& who = "mesh");
  // The mesh between the walls of a cuboid cell (box_of).
  static StructuredMesh between_walls(const Index3& n, const Walls& w, const std::string& who);

  // Eq. 19 per axis: every node keeps its fraction of the extent, so the nodes on the box's
  // faces land exactly on the new faces and uniform spacing stays uniform. Stores the
  // swept volume of every face over this move (the mesh-velocity flux times dt) and keeps
  // the previous cell volumes.
  void move_to(const Box& box);
  void move_to(const Walls& w) { move_to(box_of(w, who_)); }

  const Index3& n() const { return n_; }
  int n(int axis) const { return n_[axis]; }
  std::size_t cells() const { return volume_.size(); }
  std::size_t index(int i, int j, int k) const {
    return std::size_t(i) + std::size_t(n_[0]) * (std::size_t(j) + std::size_t(n_[1]) * std::size_t(k));
  }
  Index3 ijk(std::size_t c) const;
  const Box& box() const { return box_; }

  // Node coordinates along an axis (n + 1 values, first = box.lo, last = box.hi exactly),
  // and the cell centres along it (n values, midpoints of the nodes).
  const std::vector<double>& nodes(int axis) const { return nodes_[axis]; }
  const std::vector<double>& centres(int axis) const { return centres_[axis]; }
  Vec3 centre(std::size_t c) const;

  // Per cell, now and before the last move (equal before any move).
  const std::vector<double>& volumes() const { return volume_; }
  const std::vector<double>& old_volumes() const { return old_volume_; }

  // Faces normal to `axis`: count, index, area now, and the volume swept over the last
  // move, positive when the face moved towards +axis (0 before any move). A cell's
  // volume change is the swept volume of its upper faces minus that of its lower faces.
  std::size_t faces(int axis) const { return area_[axis].size(); }
  std::size_t face_index(int axis, int i, int j, int k) const;
  const std::vector<double>& face_areas(int axis) const { return area_[axis]; }
  const std::vector<double>& swept(int axis) const { return swept_[axis]; }
  // Each face's area averaged over the last move (its sides change linearly in time): the
  // area with which a velocity at the face makes the swept volume, swept = dx * mean area
  // (equal to face_areas before any move). A flux v . A over the move uses it so that a
  // solid moving with the mesh crosses no face.
  const std::vector<double>& mean_face_areas(int axis) const { return mean_area_[axis]; }

  // Cell containing point p: the cell whose nodes bracket it, [node_i, node_i+1) (the last
  // cell also takes its upper face). Points outside the box are clamped to the nearest
  // boundary cell; `inside` (when given) tells whether p was in the box.
  std::size_t locate(const Vec3& p, bool* inside = nullptr) const;
  // The cell range [first, last] along `axis` that the interval [a, b] touches (clamped).
  std::array<int, 2> span(int axis, double a, double b) const;
  int locate_axis(int axis, double x) const;

 private:
  void build_geometry();  // nodes, centres, volumes and areas from box_

  std::string who_;
  Index3 n_;
  Box box_;
  std::array<std::vector<double>, 3> nodes_, centres_, area_, swept_, mean_area_;
  std::vector<double> volume_, old_volume_;
};

}  // namespace grainlab::mesh
