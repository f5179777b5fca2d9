// Writes a results.h5 with the standard sink groups filled from closed-form curves, through
// Hdf5Recorder, for the plotting test (test_plot.py knows the same formulas).
//   make_synthetic_results DIR EXPERIMENT B [--macro-only] [--undrained] [--fluid]
// Shear: sin(phi') = S_PEAK * 2x / (1 + x^2), x = eps_a / EPS_PEAK (peak S_PEAK at EPS_PEAK,
// sampled exactly); sigma_3 = 160 kPa; sigma_2 from b (+ a deterministic wobble of
// amplitude 0.01). A short consolidation stage comes first with a meaningless b = 1.
// Unless --macro-only: fabric, sff, strong_weak series, two histogram states and two
// snapshots of a 27-sphere lattice with 54 touching contacts (for the ParaView check);
// --fluid: the snapshots also carry a 2 x 3 x 4 fluid grid, fluid_fraction of cell
// (i, j, k) = (i + 2 (j + 3 k)) / 24 and solid_velocity (i, j, k) (test_xdmf_paraview_fluid.py).
#include <cmath>
#include <cstring>
#include <iostream>
#include <numbers>
#include <string>
#include <vector>

#include "grainlab/component.hpp"
#include "grainlab/hdf5_recorder.hpp"
#include "grainlab/state.hpp"

namespace {

constexpr double kSPeak = 0.6;
constexpr double kEpsPeak = 0.05;
constexpr double kSigma3 = 160e3;
constexpr int kShearRows = 201;  // eps_a = 0, 0.001, ..., 0.2

// Axisymmetric peanut: 1 + a (n1^2 - 1/3) with n1 = cos(theta), theta the polar angle.
std::vector<double> peanut(double scale, double a) {
  std::vector<double> h(18 * 36);
  for (int it = 0; it < 18; ++it) {
    const double th = (it + 0.5) * std::numbers::pi / 18;
    const double n1 = std::cos(th);
    for (int ip = 0; ip < 36; ++ip) h[it * 36 + ip] = scale * (1 + a * (n1 * n1 - 1.0 / 3));
  }
  return h;
}

// A 3 x 3 x 3 simple-cubic lattice of unit spheres 1.9 apart: every lattice neighbour pair
// overlaps by 0.1 (54 contacts), with fn growing along x so force chains are visible.
struct Lattice {
  grainlab::SimState s;
  std::vector<std::uint32_t> i, j;
  std::vector<double> nx, ny, nz, overlap, fn, ft;
  Lattice() {
    auto& p = s.particles;
    auto idx = [](int a, int b, int c) { return std::uint32_t(a * 9 + b * 3 + c); };
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        for (int c = 0; c < 3; ++c) {
          p.id.push_back(100 + idx(a, b, c));
          p.x.push_back(1.9 * a), p.y.push_back(1.9 * b), p.z.push_back(1.9 * c);
          p.radius.push_back(1.0);
          for (auto* v : {&p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz, &p.fy, &p.fz}) v->push_back(0);
          p.fx.push_back(a - 1.0);
        }
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        for (int c = 0; c < 3; ++c)
          for (int d = 0; d < 3; ++d) {
            int e[3] = {a, b, c};
            if (++e[d] > 2) continue;
            i.push_back(idx(e[0], e[1], e[2])), j.push_back(idx(a, b, c));
            nx.push_back(d == 0), ny.push_back(d == 1), nz.push_back(d == 2);
            overlap.push_back(0.1), fn.push_back(1.0 + a), ft.push_back(0);
          }
    auto& bt = s.pp;
    bt.n = i.size();
    bt.i = i, bt.j = j, bt.nx = nx, bt.ny = ny, bt.nz = nz, bt.overlap = overlap, bt.fn = fn;
    bt.ftx = ft, bt.fty = ft, bt.ftz = ft;
  }
};


// The --fluid grid: uneven nodes, so a reader that ignored VXVYVZ would be caught.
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
    for (int k = 0; k < 4; ++k)
      for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 2; ++i) {
          const int c = i + 2 * (j + 3 * k);
          a[std::size_t(c)] = c / 24.0;
          v[3 * std::size_t(c)] = i, v[3 * std::size_t(c) + 1] = j, v[3 * std::size_t(c) + 2] = k;
        }
    r.array(group + "/cells/fluid_fraction", a, {4, 3, 2});
    r.array(group + "/cells/solid_velocity", v, {4, 3, 2, 3});
  }
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::cerr << "usage: make_synthetic_results DIR EXPERIMENT B [--macro-only] [--undrained]\n";
    return 2;
  }
  const std::string dir = argv[1], name = argv[2];
  const double b = std::stod(argv[3]);
  bool macro_only = false, undrained = false, fluid = false;
  for (int k = 4; k < argc; ++k) {
    fluid |= std::strcmp(argv[k], "--fluid") == 0;
    macro_only |= std::strcmp(argv[k], "--macro-only") == 0;
    undrained |= std::strcmp(argv[k], "--undrained") == 0;
  }
  grainlab::Hdf5Recorder rec(dir);
  rec.write_metadata({{"experiment", name}, {"synthetic", true}}, grainlab::json::array());

  auto macro = [&](double t, int stage, double ea, double s1, double s2, double s3, double bcol,
                   double u) {
    const double q = std::sqrt(0.5 * ((s1 - s2) * (s1 - s2) + (s2 - s3) * (s2 - s3) +
                                      (s3 - s1) * (s3 - s1)));
    const double ev = 0.3 * ea - 4 * ea * ea;  // contraction, then dilation (negative)
    rec.row("macro", {{"time", t}, {"stage_index", double(stage)}, {"axial_strain", ea},
                      {"eps_1", ea}, {"eps_2", -0.5 * ea}, {"eps_3", 0.0},
                      {"volumetric_strain", ev}, {"sigma_1", s1}, {"sigma_2", s2},
                      {"sigma_3", s3}, {"u", u}, {"p_eff", (s1 + s2 + s3) / 3}, {"q", q},
                      {"sin_phi", (s1 - s3) / (s1 + s3)}, {"b", bcol}, {"void_ratio", 0.65 - ev},
                      {"coordination", 4.5}, {"I_uf", 0.003 + 0.001 * std::sin(100 * ea)},
                      {"inertial_number", 2e-4}});
  };
  // consolidation: isotropic, b undefined (reported as 1 by a naive 0/0 guard)
  for (int k = 0; k < 10; ++k)
    macro(1e-3 * k, 0, 1e-4 * k, kSigma3, kSigma3, kSigma3, 1.0, 0.0);
  for (int k = 0; k < kShearRows; ++k) {
    const double ea = 1e-3 * k, x = ea / kEpsPeak;
    const double s = kSPeak * 2 * x / (1 + x * x);
    const double s1 = kSigma3 * (1 + s) / (1 - s);
    const double bk = b + 0.01 * std::sin(0.7 * k);
    const double s2 = kSigma3 + bk * (s1 - kSigma3);
    const double u = undrained ? -7e5 * ea / 0.2 : 0.0;
    macro(0.01 + 1e-3 * k, 1, 1e-3 + ea, s1, s2, kSigma3, bk, u);
    if (macro_only) continue;
    const double ar = 0.1 + 0.2 * b * x / (1 + x * x), an = 0.6 - 0.2 * b, at = 0.3 - 0.1 * b;
    rec.row("fabric", {{"axial_strain", ea}, {"a_r_d", ar}, {"a_n_d", an * x / (1 + x)},
                       {"a_t_d", at * x / (1 + x)}, {"a_r_11", ar}, {"a_r_22", -ar / 2},
                       {"a_r_33", -ar / 2}});
    rec.row("sff", {{"axial_strain", ea}, {"sin_phi_lw", s}, {"sin_phi_sff", 0.95 * s}});
    rec.row("strong_weak", {{"axial_strain", ea}, {"R_s_1", 0.33 + 0.1 * x / (1 + x)},
                            {"R_s_2", 0.33}, {"R_s_3", 0.34 - 0.1 * x / (1 + x)},
                            {"R_w_1", 0.333}, {"R_w_2", 0.333}, {"R_w_3", 0.334}});
    // A field solver's row per coupling (docs/results.md, fluid_<id>), here one per record.
    rec.row("fluid_pore", {{"step", double(k)}, {"time", 0.01 + 1e-3 * k}, {"steps", 8.0 + k % 3},
                           {"u", u}, {"pore_pressure_spread", 50.0}, {"fluid_mass", 1e-4},
                           {"wall_gather", 1e-3}, {"wall_solve", 2e-3}, {"wall_apply", 1e-4}});
  }
  if (!macro_only) {
    rec.array("/histograms/initial/normals", peanut(1 / (4 * std::numbers::pi), 0.0), {18, 36});
    rec.array("/histograms/initial/mean_fn", peanut(10.0, 0.0), {18, 36});
    rec.array("/histograms/initial/mean_ft", peanut(2.0, 0.0), {18, 36});
    rec.attribute("/histograms/initial", "axial_strain", 0.0);
    rec.array("/histograms/peak/normals", peanut(1 / (4 * std::numbers::pi), 1.5), {18, 36});
    rec.array("/histograms/peak/mean_fn", peanut(10.0, 2.0), {18, 36});
    rec.array("/histograms/peak/mean_ft", peanut(2.0, -1.0), {18, 36});
    rec.attribute("/histograms/peak", "axial_strain", kEpsPeak);
    Lattice lat;
    GridFluid grid;
    if (fluid) lat.s.fluid = &grid;
    for (int k = 0; k < 2; ++k) {
      lat.s.time = 0.01 * k;
      rec.snapshot(lat.s, k == 0 ? "initial" : "final");
    }
  }
  rec.flush();
  return 0;
}
