// DarcyCore: the guards, the interval's bookkeeping and the output fields
// (darcy_core.hpp; the system in darcy_rhs.cpp, SUNDIALS in cvode_session.cpp).
#include "darcy_core.hpp"

#include <chrono>
#include <cmath>
#include <cstring>

#include "cvode_session.hpp"
#include "grainlab/fluid/number_text.hpp"
#include "grainlab/errors.hpp"

namespace grainlab::fluid {
namespace {

void require(bool ok, const DarcyOptions& o, const std::string& what) {
  if (!ok) throw InputError(o.who + ": " + what);
}

// a_f, a_f_old in (0, 1], B > 0, v_s finite, every array the mesh's size.
void check_solid(const mesh::StructuredMesh& m, const SolidCells& s, const std::string& who) {
  const std::size_t n = m.cells();
  auto fail = [&](const std::string& what) { throw RunError(who + ": " + what); };
  if (s.af.size() != n || s.af_old.size() != n || s.B.size() != n || s.vs[0].size() != n ||
      s.vs[1].size() != n || s.vs[2].size() != n)
    fail("the solid's cell arrays have " + std::to_string(s.af.size()) + " cells, the mesh " +
         std::to_string(n) + ": build SolidCells on this mesh");
  for (std::size_t c = 0; c < n; ++c) {
    for (double a : {s.af[c], s.af_old[c]})
      if (!(a > 0 && a <= 1))
        fail("fluid fraction a_f = " + number(a) + " in cell " + std::to_string(c) +
             " is outside (0, 1]: the grains overfill the cell; refine the particles' cell "
             "assignment or coarsen the mesh");
    if (!(s.B[c] > 0) || !std::isfinite(s.B[c]))
      fail("exchange coefficient B = " + number(s.B[c]) + " kg/m^3/s in cell " + std::to_string(c) +
           ": the Darcy limit needs grains (finite permeability mu a_f^2 / B) in every cell; use "
           "a coarser mesh or a momentum-resolving fluid model");
    for (int d = 0; d < 3; ++d)
      if (!std::isfinite(s.vs[d][c]))
        fail("solid velocity " + number(s.vs[d][c]) + " m/s (axis " + std::to_string(d) + ") in cell " +
             std::to_string(c) + " is not finite");
    const double vf0 = s.af_old[c] * m.old_volumes()[c], vf1 = s.af[c] * m.volumes()[c];
    if (!(vf0 > 0) || !(vf1 > 0))
      fail("pore volume " + number(vf0 > 0 ? vf1 : vf0) + " m^3 in cell " + std::to_string(c) + " is not positive");
  }
}

json bytes(const std::vector<double>& v) {
  std::vector<std::uint8_t> b(v.size() * sizeof(double));
  if (!v.empty()) std::memcpy(b.data(), v.data(), b.size());
  return json::binary(std::move(b));
}

std::vector<double> doubles(const json& j, const std::string& who, const char* key) {
  if (!j.contains(key) || !j.at(key).is_binary())
    throw InputError(who + ": checkpoint has no binary '" + key + "'");
  const auto& b = j.at(key).get_binary();
  if (b.size() % sizeof(double)) throw InputError(who + ": checkpoint '" + key + "' is not whole doubles");
  std::vector<double> v(b.size() / sizeof(double));
  if (!v.empty()) std::memcpy(v.data(), b.data(), b.size());
  return v;
}

}  // namespace

DarcyCore::DarcyCore(DarcyOptions o) : opt_(std::move(o)) {
  require(opt_.rho0 > 0 && std::isfinite(opt_.rho0), opt_, "rho0 = " + number(opt_.rho0) + " kg/m^3 must be > 0");
  require(opt_.C_f > 0 && std::isfinite(opt_.C_f), opt_, "C_f = " + number(opt_.C_f) + " 1/Pa must be > 0");
  require(opt_.mu > 0 && std::isfinite(opt_.mu), opt_, "mu = " + number(opt_.mu) + " Pa s must be > 0");
  require(opt_.linear_solver == "klu" || opt_.linear_solver == "spgmr", opt_,
          "linear_solver '" + opt_.linear_solver + "' is neither \"klu\" nor \"spgmr\"");
  require(opt_.rtol > 0 && opt_.rtol < 1, opt_, "rtol = " + number(opt_.rtol) + " must be in (0, 1)");
  require(opt_.atol > 0 && std::isfinite(opt_.atol), opt_, "atol = " + number(opt_.atol) + " Pa must be > 0");
  require(opt_.max_steps >= 1, opt_, "max_steps = " + std::to_string(opt_.max_steps) + " must be >= 1");
  require(opt_.max_order >= 1 && opt_.max_order <= 5, opt_,
          "max_order = " + std::to_string(opt_.max_order) + " must be 1..5 (BDF)");
  for (int a = 0; a < 3; ++a)
    for (int side = 0; side < 2; ++side) {
      const FaceCondition& f = opt_.faces[a][side];
      require(!f.drained || (std::isfinite(f.p) && opt_.rho0 + opt_.C_f * f.p > 0), opt_,
              "drained face [" + std::to_string(a) + "][" + std::to_string(side) + "] pressure " + number(f.p) +
                  " Pa gives the reservoir a density rho0 + C_f p <= 0 (Eq. 18)");
    }
}

DarcyCore::~DarcyCore() = default;
DarcyCore::DarcyCore(DarcyCore&&) noexcept = default;
DarcyCore& DarcyCore::operator=(DarcyCore&&) noexcept = default;

void DarcyCore::initialise(const mesh::StructuredMesh& m, const SolidCells& s, double p_initial) {
  check_solid(m, s, opt_.who);
  const double rho = opt_.rho0 + opt_.C_f * p_initial;
  if (!(rho > 0) || !std::isfinite(rho))
    throw RunError(opt_.who + ": initial pressure " + number(p_initial) + " Pa gives density " + number(rho) +
                   " kg/m^3: the equation of state (Eq. 18) needs rho > 0");
  mass_.resize(m.cells());
  for (std::size_t c = 0; c < m.cells(); ++c) mass_[c] = rho * s.af[c] * m.volumes()[c];
  h_next_ = 0;
  session_.reset();
}

double DarcyCore::fluid_mass() const {
  // Neumaier's compensated sum: a plain sum's own rounding (up to n eps M) would hide
  // whether the cell masses are conserved to round-off.
  double M = 0, comp = 0;
  for (double x : mass_) {
    const double t = M + x;
    comp += std::abs(M) >= std::abs(x) ? (M - t) + x : (x - t) + M;
    M = t;
  }
  return M + comp;
}

void DarcyCore::advance(const mesh::StructuredMesh& m, const SolidCells& s, double dt, FluidCells& out) {
  const auto start = std::chrono::steady_clock::now();
  if (mass_.size() != m.cells())
    throw RunError(opt_.who + ": advance on " + std::to_string(m.cells()) + " cells but the fluid has " +
                   std::to_string(mass_.size()) + ": call initialise (or load) on this mesh first");
  if (!(dt > 0) || !std::isfinite(dt))
    throw RunError(opt_.who + ": coupling interval dt = " + number(dt) + " s must be > 0");
  check_solid(m, s, opt_.who);
  if (!session_ || session_->shape() != m.n()) session_ = std::make_unique<DarcySession>(m, opt_);
  DarcySystem& sys = session_->system();
  sys.set_interval(m, s, dt, opt_);
  session_->integrate(mass_, dt, h_next_, stats_);
  h_next_ = stats_.next_step;

  // The fields at the interval's end, from the masses (p = (m / V_f - rho0) / C_f, Eq. 18).
  const std::size_t n = m.cells();
  const auto& vf = sys.pore_volume_end();
  out.resize(n);
  for (std::size_t c = 0; c < n; ++c) {
    out.p[c] = (mass_[c] / vf[c] - opt_.rho0) / opt_.C_f;
    if (!(mass_[c] > 0) || !std::isfinite(out.p[c]))
      throw RunError(opt_.who + ": cell " + std::to_string(c) + " ends the interval with mass " + number(mass_[c]) +
                     " kg, pressure " + number(out.p[c]) + " Pa: tighten rtol/atol or shorten the coupling interval");
  }
  // Gauss gradient from the face pressures: interior faces the mean of the two cells,
  // sealed faces the cell's own pressure, drained faces the reservoir's.
  for (std::size_t c = 0; c < n; ++c) {
    const auto ijk = m.ijk(c);
    for (int a = 0; a < 3; ++a) {
      const std::size_t stride = a == 0 ? 1 : a == 1 ? std::size_t(m.n(0)) : std::size_t(m.n(0)) * std::size_t(m.n(1));
      const int i = ijk[a];
      auto face_p = [&](int side) {
        const bool wall = side == 0 ? i == 0 : i + 1 == m.n(a);
        if (wall) return opt_.faces[a][side].drained ? opt_.faces[a][side].p : out.p[c];
        return 0.5 * (out.p[c] + out.p[side == 0 ? c - stride : c + stride]);
      };
      const double h = m.nodes(a)[i + 1] - m.nodes(a)[i];
      out.gradp[a][c] = (face_p(1) - face_p(0)) / h;
      // u = v_s + q / a_f, q = -(k / mu) grad p = -(a_f^2 / B) grad p
      out.u[a][c] = s.vs[a][c] - s.af[c] / s.B[c] * out.gradp[a][c];
    }
  }
  // Area-weighted mean pressure on each box face.
  for (int a = 0; a < 3; ++a)
    for (int side = 0; side < 2; ++side) {
      const int p = (a + 1) % 3, q = (a + 2) % 3;
      double sum = 0, area = 0;
      for (int jq = 0; jq < m.n(q); ++jq)
        for (int jp = 0; jp < m.n(p); ++jp) {
          mesh::Index3 ijk{};
          ijk[a] = side == 0 ? 0 : m.n(a) - 1;
          ijk[p] = jp, ijk[q] = jq;
          mesh::Index3 f = ijk;
          f[a] = side == 0 ? 0 : m.n(a);
          const double A = m.face_areas(a)[m.face_index(a, f[0], f[1], f[2])];
          const double pf = opt_.faces[a][side].drained ? opt_.faces[a][side].p : out.p[m.index(ijk[0], ijk[1], ijk[2])];
          sum += pf * A, area += A;
        }
      out.wall_p[a][side] = sum / area;
    }
  stats_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double DarcyCore::explicit_limit(const mesh::StructuredMesh& m, const SolidCells& s) const {
  check_solid(m, s, opt_.who);
  double inv_h2 = 0;  // sum over the axes that carry diffusion of 1 / h_a^2
  for (int a = 0; a < 3; ++a)
    if (m.n(a) > 1) {
      const double h = m.nodes(a)[1] - m.nodes(a)[0];
      inv_h2 += 1 / (h * h);
    }
  if (inv_h2 == 0) return INFINITY;  // one cell: no diffusion between cells
  double limit = INFINITY;
  for (std::size_t c = 0; c < m.cells(); ++c) {
    // c_v = k K_f / (mu a_f) with k = mu a_f^2 / B, K_f = rho0 / C_f
    const double cv = s.af[c] * opt_.rho0 / (s.B[c] * opt_.C_f);
    limit = std::min(limit, 1 / (2 * cv * inv_h2));
  }
  return limit;
}

json DarcyCore::save() const {
  return json{{"format", "darcy_core/1"}, {"mass", bytes(mass_)}, {"next_step", bytes({h_next_})}};
}

void DarcyCore::load(const json& j) {
  if (!j.is_object() || j.value("format", "") != "darcy_core/1")
    throw InputError(opt_.who + ": not a darcy_core/1 checkpoint");
  mass_ = doubles(j, opt_.who, "mass");
  const auto h = doubles(j, opt_.who, "next_step");
  if (h.size() != 1) throw InputError(opt_.who + ": checkpoint 'next_step' must hold one double");
  for (std::size_t c = 0; c < mass_.size(); ++c)
    if (!(mass_[c] > 0) || !std::isfinite(mass_[c]))
      throw InputError(opt_.who + ": checkpoint mass " + number(mass_[c]) + " kg in cell " + std::to_string(c) +
                       " is not a positive number");
  if (!(h[0] >= 0) || !std::isfinite(h[0]))
    throw InputError(opt_.who + ": checkpoint next_step " + number(h[0]) + " s is not a step");
  h_next_ = h[0];
  session_.reset();  // rebuilt on the next advance, on that mesh
}

}  // namespace grainlab::fluid
