// The plugin side the field solvers share (field_fluid.hpp).
#include "grainlab/fluid/field_fluid.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include "grainlab/binary_arrays.hpp"
#include "grainlab/drag/permeability.hpp"
#include "grainlab/errors.hpp"
#include "grainlab/fluid/time_scales.hpp"
#include "grainlab/plugin.hpp"

namespace grainlab::fluid {

namespace {

constexpr const char* kFaces[6] = {"x_lo", "x_hi", "y_lo", "y_hi", "z_lo", "z_hi"};

json cells_json(const FluidCells& f) {
  json j = {{"p", binary_array(f.p)}};
  for (int d = 0; d < 3; ++d) {
    j[std::string("u") + "xyz"[d]] = binary_array(f.u[d]);
    j[std::string("g") + "xyz"[d]] = binary_array(f.gradp[d]);
  }
  std::vector<double> w;
  for (const auto& a : f.wall_p) w.insert(w.end(), a.begin(), a.end());
  j["wall_p"] = binary_array(w);
  return j;
}

FluidCells cells_from(const json& j, const std::string& who) {
  FluidCells f;
  f.p = array_from_binary(j, "p", who);
  for (int d = 0; d < 3; ++d) {
    f.u[d] = array_from_binary(j, std::string("u") + "xyz"[d], who);
    f.gradp[d] = array_from_binary(j, std::string("g") + "xyz"[d], who);
  }
  const auto w = array_from_binary(j, "wall_p", who);
  if (w.size() != 6) throw InputError("checkpoint: " + who + "/wall_p needs 6 values");
  for (int a = 0; a < 3; ++a) f.wall_p[a] = {w[2 * a], w[2 * a + 1]};
  return f;
}

}  // namespace

std::vector<ParamDecl> field_fluid_params() {
  return {
      P("rho_f", ParamType::Number, "kg/m^3", "fluid density at zero excess pressure (Table 1: water)")
          .def(1000.0).min(0, true),
      P("C_f", ParamType::Number, "s^2/m^2",
        "fluid compressibility d rho_f / d p (Eq. 18; Table 1: 4.4e-7, sound at 1508 m/s)")
          .def(4.4e-7).min(0, true),
      P("mu_f", ParamType::Number, "Pa s", "fluid dynamic viscosity (Table 1: 1.5e-3)").def(1.5e-3).min(0, true),
      P("u0", ParamType::Number, "Pa", "excess pore pressure of the fluid at its first coupling").def(0.0),
      P("cells", ParamType::IntegerArray, "1",
        "cells per axis [nx, ny, nz] of the mesh between the walls, which moves with them "
        "(Eq. 19; the paper: 16^3). A cell must hold pore space: not much smaller than a grain")
          .def(json::array({16, 16, 16})).size(3).min(1),
      P("drained_face", ParamType::String, "",
        "one face of the cell open to a reservoir at drained_pressure (a filter stone), or "
        "\"none\": every face sealed (the undrained test)")
          .def("none").choices({"none", "x_lo", "x_hi", "y_lo", "y_hi", "z_lo", "z_hi"}),
      P("drained_pressure", ParamType::Number, "Pa", "the reservoir's excess pressure on the drained face").def(0.0),
      P("wall_pressure", ParamType::String, "",
        "what the walls (the servos' total stress) feel: \"faces\", each wall its boundary "
        "cells' pressure; \"mean\", every wall the pore-volume mean (what fluid/lumped_undrained "
        "gives: the walls then do not follow the field's acoustic sloshing, the grains still feel "
        "its gradients; docs/fluid-models.md \"Field solvers\")")
          .def("faces").choices({"faces", "mean"}),
      P("pressure_gradient_force", ParamType::Bool, "",
        "put -V grad p (Eq. 23) on the grains besides the drag").def(true),
      P("max_drag_hold", ParamType::Number, "1",
        "the longest coupling interval, as a multiple of the shortest drag relaxation m/c of a "
        "grain: the drag is computed at a coupling and held until the next, which for a lone "
        "grain is stable below 2 m/c (docs/speed-accuracy.md, the stability map)")
          .def(1.0).min(0, true),
      P("max_servo_hold", ParamType::Number, "1",
        "the longest coupling interval of a sealed cell, as a multiple of the stage's stress "
        "servo's correction time dt / alpha (servo.correction_time): between couplings the servo "
        "reads a held pore pressure; the stability map saw the loop fail at about 4.5 "
        "(docs/speed-accuracy.md). Past it the stage does not start")
          .def(2.0).min(0, true),
      P("lumped_margin", ParamType::Number, "1",
        "warn when the pore pressure evens out more than this many times faster than the "
        "loading strains the sample by 1 %: fluid/lumped_undrained would do (docs/time-scales.md)")
          .def(kFieldMargin).min(1),
  };
}

void FieldFluid::setup(Setup& s) {
  ptr_ = s.pointer;
  const Params& p = s.params;
  rho_ = p.num("rho_f");
  cf_ = p.num("C_f");
  mu_ = p.num("mu_f");
  u0_ = p.num("u0");
  gradp_ = p.flag("pressure_gradient_force");
  walls_feel_mean_ = p.str("wall_pressure") == "mean";
  margin_ = p.num("lumped_margin");
  drag_hold_ = p.num("max_drag_hold");
  servo_hold_ = p.num("max_servo_hold");
  const auto n = p.nums("cells");
  n_ = {int(n[0]), int(n[1]), int(n[2])};
  const std::string face = p.str("drained_face");
  sealed_ = face == "none";
  for (int f = 0; f < 6; ++f)
    if (face == kFaces[f]) faces_[f / 2][f % 2] = FaceCondition{true, p.num("drained_pressure")};
  drag_ = dynamic_cast<DragLaw*>(s.use ? s.use("drag") : nullptr);
  if (!drag_)
    throw InputError(ptr_ + "/uses/drag: " + plugin_name() + " needs a drag law component (e.g. "
                     "\"uses\": {\"drag\": \"<id of a drag/gidaspow component>\"}): the drag and the "
                     "permeability both come from it");
  coupling_.emplace(n_, ptr_);
  core_setup(p, faces_);
}

void FieldFluid::stage_begin(SimState& s) {
  if (!s.walls.cell.present)
    throw InputError(ptr_ + ": " + plugin_name() + " needs a closed cuboid cell (six walls) for its mesh");
}

void FieldFluid::advance(SimState& s, double dt) {
  // A later stage's start (dt = 0, nothing has moved since the last coupling): the loads
  // in the particles' field stand; only the metrics are this stage's to publish. (A gather
  // here would move the mesh a second time before the solver's next step.)
  if (initialised_ && !(dt > 0)) {
    wall_ = {0, 0, 0};
    return publish(s, total_);
  }
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  const SolidCells& solid = coupling_->gather(s, *drag_, rho_, mu_, initialised_ ? &cells_.u : nullptr);
  const mesh::StructuredMesh& m = coupling_->mesh();
  const auto t1 = clock::now();
  if (!initialised_) {
    core_initialise(m, solid, u0_);
    cells_.resize(m.cells());
    std::fill(cells_.p.begin(), cells_.p.end(), u0_);
    for (auto& a : cells_.wall_p) a = {u0_, u0_};
    for (int a = 0; a < 3; ++a)
      for (int side = 0; side < 2; ++side)
        if (faces_[a][side].drained) cells_.wall_p[a][side] = faces_[a][side].p;
    initialised_ = true;
  } else {
    core_advance(m, solid, dt, cells_);
  }
  ++couplings_;
  const auto t2 = clock::now();
  total_ = coupling_->apply(s, cells_, gradp_);
  publish(s, total_);
  const auto t3 = clock::now();
  wall_ = {std::chrono::duration<double>(t1 - t0).count(), std::chrono::duration<double>(t2 - t1).count(),
           std::chrono::duration<double>(t3 - t2).count()};
}

void FieldFluid::publish(SimState& s, const std::array<double, 3>& total) {
  mean_p_ = coupling_->pore_mean_pressure(cells_);
  porosity_ = coupling_->mean_fluid_fraction();
  wall_p_.assign(s.walls.size(), 0.0);
  for (std::size_t k = 0; k < s.walls.size(); ++k)
    wall_p_[k] = walls_feel_mean_ ? mean_p_ : FieldCoupling::wall_pressure(s.walls, k, cells_);
  s.metrics["u"] = mean_p_;
  s.metrics["pore_pressure_spread"] = FieldCoupling::pressure_spread(cells_);
  s.metrics["porosity"] = porosity_;
  s.metrics["fluid_mass"] = core_fluid_mass();
  s.metrics["fluid_force_x"] = total[0];
  s.metrics["fluid_force_y"] = total[1];
  s.metrics["fluid_force_z"] = total[2];
}

double FieldFluid::wall_pore_pressure(std::size_t k) const { return k < wall_p_.size() ? wall_p_[k] : 0.0; }

double FieldFluid::volumetric_stiffness() const {
  if (!sealed_ || !initialised_) return 0.0;
  return (rho_ + cf_ * mean_p_) / (cf_ * porosity_);
}

void FieldFluid::write_fields(const SimState&, Recorder& r, const std::string& group) const {
  if (coupling_ && coupling_->ready()) coupling_->write(r, group, cells_);
}

void FieldFluid::record(const SimState& s, Recorder& r, const std::string& group) const {
  std::vector<std::pair<std::string, double>> row{{"step", double(s.step)}, {"time", s.time}};
  for (auto& kv : core_stats()) row.push_back(std::move(kv));
  row.emplace_back("u", mean_p_);
  row.emplace_back("pore_pressure_spread", FieldCoupling::pressure_spread(cells_));
  row.emplace_back("fluid_mass", core_fluid_mass());
  // The shortest drag relaxation m/c of a grain at this coupling (s; the drag-hold guard's
  // unit, max_drag_hold): what the stability map divides the coupling interval by.
  row.emplace_back("drag_relaxation", coupling_->drag_time_limit(s.particles));
  // Wall time of this coupling's parts (s): the grains to cells (mesh, overlap table,
  // drag law), the solver, the cells back to the grains. Not bitwise reproducible.
  row.emplace_back("wall_gather", wall_[0]);
  row.emplace_back("wall_solve", wall_[1]);
  row.emplace_back("wall_apply", wall_[2]);
  r.row(group, row);
}

double FieldFluid::max_time_step(const SimState& s) const {
  if (!initialised_) return std::numeric_limits<double>::infinity();
  return std::min(core_time_limit(coupling_->mesh()), drag_hold_ * coupling_->drag_time_limit(s.particles));
}

std::vector<TimeScale> FieldFluid::time_scales(const SimState& s) const {
  const double L = sample_length(s.walls);
  const Particles& P = s.particles;
  if (!(L > 0) || P.size() == 0) return {};
  const double n = 1 - P.solid_volume() / s.walls.volume();
  if (!(n > 0 && n < 1)) return {};
  double h = 0;
  for (int a = 0; a < 3; ++a) h = std::max(h, s.walls.length(a) / n_[a]);
  PressureScene p{h, L, n, rho_ / cf_, rho_, mu_, drag::bed_permeability(*drag_, P, n, rho_, mu_),
                  "low-Re limit of the uses/drag law"};
  auto out = pressure_time_scales(p);
  // The smallest grain's drag relaxation at the sample's porosity: the unit of the held
  // drag's limit (max_drag_hold); the run's own m/c per grain is the drag_relaxation column.
  double d_min = 2 * *std::min_element(P.radius.begin(), P.radius.end()), rho_p = 0, v = 0;
  for (std::size_t i = 0; i < P.size(); ++i) rho_p += P.mass[i];
  v = P.solid_volume();
  rho_p /= v;
  std::ostringstream o;
  o << "drag relaxation rho_p (1 - a_f) / beta_0 of the smallest grain (d = " << d_min << " m), a_f = " << n;
  out.push_back({"drag.relaxation_min", drag::relaxation_time(*drag_, n, d_min, rho_p, rho_, mu_), o.str()});
  return out;
}

// The coupling interval against the limits the stability map measured
// (docs/speed-accuracy.md): the acoustic Courant number (PISO: u within 1 % of the Darcy
// solver up to 3, 3x off at 4) and the held drag against the grains' relaxation. A
// guard stops a run past a limit; this says how far inside it the interval is.
std::vector<std::string> FieldFluid::assess_coupling(const std::vector<TimeScale>& all) const {
  auto number = [](double v) {  // three digits: a verdict, not a record
    std::ostringstream o;
    o << std::setprecision(3) << v;
    return o.str();
  };
  const double T = longest(all, "fluid.coupling_interval"), dt = longest(all, "dem.time_step");
  const double cell = longest(all, kAcousticCell), tau = longest(all, "drag.relaxation_min");
  if (!(T > 0 && dt > 0 && cell > 0)) return {};
  const double C = T / cell, c_max = acoustic_courant_limit();
  std::ostringstream o;
  o << "advice: coupling every " << number(T) << " s = " << number(T / dt) << " DEM steps: acoustic Courant number "
    << number(C) << " over a cell";
  double every_max = std::numeric_limits<double>::infinity();
  if (std::isfinite(c_max)) {
    every_max = std::floor(c_max * cell / dt);
    o << " (limit " << number(c_max) << ": every " << number(every_max) << " steps)";
  } else {
    o << " (no acoustic limit: the Darcy limit)";
  }
  if (tau > 0) o << "; held drag T / tau_min = " << number(T / tau) << " (limit max_drag_hold " << number(drag_hold_) << ")";
  std::vector<std::string> out{o.str()};
  // A sealed cell's servo reads the held pore pressure: its own limit, in whole steps.
  const double servo = longest(all, "servo.correction_time");
  const bool held = sealed_ && servo > 0;
  const double servo_every = held ? std::floor(servo_hold_ * servo / dt) : std::numeric_limits<double>::infinity();
  if (held && T > servo_hold_ * servo * (1 + 1e-9)) {
    std::ostringstream u;
    u << "unstable: " << ptr_ << "/every: coupling interval " << number(T) << " s = " << number(T / servo)
      << " x the servo's correction time " << number(servo) << " s (limit max_servo_hold " << number(servo_hold_)
      << "): the walls would chase a pore pressure held between couplings (the stability map: u wrong from about 4.5); "
      << "couple every " << number(servo_every) << " steps or fewer";
    out.push_back(u.str());
  }
  const double N = std::round(T / dt);
  every_max = std::min(every_max, servo_every);
  if (std::isfinite(every_max) && every_max >= 4 * N && N >= 1) {
    std::ostringstream w;
    const bool acoustic = std::isfinite(c_max);
    w << "needlessly costly: coupled every " << number(N) << " steps where its limits ("
      << (acoustic ? "acoustic" : "") << (acoustic && held ? ", " : "") << (held ? "the servo's" : "") << ") allow "
      << number(every_max) << " ("
      << number(every_max / N) << " x fewer couplings); the stability map measured u within 1 % up to "
      << "acoustic Courant number 3 and 2 servo correction times (docs/speed-accuracy.md)";
    out.push_back(w.str());
  }
  return out;
}

std::vector<std::string> FieldFluid::assess(const std::vector<TimeScale>& all) const {
  auto out = assess_field(all, margin_, plugin_name(),
                          "a mesh, a pressure solve and a drag law call over every piece of every grain "
                          "each coupling replaced by one scalar");
  for (auto& line : assess_coupling(all)) out.push_back(std::move(line));
  return out;
}

json FieldFluid::save() const {
  json j = {{"initialised", initialised_}, {"couplings", couplings_}, {"mean_p", mean_p_},
            {"total", {total_[0], total_[1], total_[2]}},
            {"porosity", porosity_}, {"coupling", coupling_->save()}};
  if (initialised_) j["cells"] = cells_json(cells_), j["core"] = core_save();  // nothing before
  j["wall_p"] = binary_array(wall_p_);  // what the servos read until the next coupling
  return j;
}

void FieldFluid::load(const json& j) {
  initialised_ = j.value("initialised", false);
  couplings_ = j.value("couplings", std::int64_t(0));
  mean_p_ = j.value("mean_p", u0_);
  porosity_ = j.value("porosity", 1.0);
  if (j.contains("total"))
    for (int d = 0; d < 3; ++d) total_[d] = j.at("total").at(d).get<double>();
  coupling_->load(j.value("coupling", json::object()));
  wall_p_ = j.contains("wall_p") ? array_from_binary(j, "wall_p", ptr_) : std::vector<double>{};
  if (initialised_) {
    cells_ = cells_from(j.at("cells"), ptr_);
    core_load(j.at("core"));
  }
}

}  // namespace grainlab::fluid
