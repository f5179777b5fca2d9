#pragma once
// Adapts the framework's contact batches to ContactSet, and the bits of SimState the
// micromechanics sinks share (volume, polar axis, the analysis of one state).
#include <string>

#include "grainlab/micromech/anisotropy.hpp"
#include "grainlab/micromech/contact_set.hpp"
#include "grainlab/micromech/sphere_bins.hpp"
#include "grainlab/params.hpp"
#include "grainlab/state.hpp"

namespace grainlab::micromech {

// Touching particle pairs of s.pp (overlap > 0): n, fn, t as in the batch, b = x_i - x_j.
ContactSet gather_pairs(const SimState& s);
// Touching wall contacts of s.pw: b = x_i - contact point = (r_i - overlap) n (the contact
// point on the wall plane, distance r_i - overlap from the centre along -n).
ContactSet gather_walls(const SimState& s);

// The averaging volume: the cuboid cell's volume when the scene has a cell, else the
// component's "volume" parameter (> 0), else InputError naming <params pointer>/volume.
double averaging_volume(const SimState& s, const Params& p);

// "x" / "y" / "z" -> 0 / 1 / 2; InputError naming <params pointer>/<key> otherwise.
int axis_from_name(const Params& p, const std::string& key);

// The parameter declarations every micromechanics sink shares: volume, polar_axis.
std::vector<ParamDecl> common_params();

// Fabric and both force-anisotropy estimates of one contact set.
struct Anisotropy {
  std::size_t contacts = 0;
  Mat3 R = Mat3::Zero();
  Mat3 ar = Mat3::Zero();
  ForceAnisotropy binned, direct;
};
Anisotropy analyse(const ContactSet& pairs, const SphereBins& bins);
Anisotropy analyse(const ContactSet& pairs, const SphereBins& bins, const BinSums& sums);

}  // namespace grainlab::micromech
