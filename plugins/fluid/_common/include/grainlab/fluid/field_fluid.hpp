#pragma once
#include <limits>
// What fluid/piso_compressible and fluid/cvode_compressible share as plugins: the fluid's
// parameters (Table 1's water, the mesh, a drained face), the coupling to the grains
// (field_coupling.hpp), the pore pressure the servos and sinks read (per wall and the
// pore-volume mean), the metrics, the snapshot fields, the time scales and the verdict, and
// the checkpoint. A solver supplies only its cell-level numerics (the Core hooks below), so
// the two differ in the fluid model and in nothing else.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "grainlab/component.hpp"
#include "grainlab/fluid/field_coupling.hpp"

namespace grainlab::fluid {

// The parameters every field solver declares (appended to its own in its PluginInfo).
std::vector<ParamDecl> field_fluid_params();

class FieldFluid : public FluidSolver {
 public:
  void setup(Setup& s) override;
  void stage_begin(SimState& s) override;
  void advance(SimState& s, double dt) override;

  double pore_pressure() const override { return mean_p_; }
  double wall_pore_pressure(std::size_t k) const override;
  // Sealed: the lumped equivalent rho_f / (C_f n) (the servos' gain, state.hpp); with a
  // drained face the pressure does not follow the volume on the loading's time scale: 0.
  double volumetric_stiffness() const override;

  void write_fields(const SimState&, Recorder& r, const std::string& group) const override;
  void record(const SimState& s, Recorder& r, const std::string& group) const override;
  // The solver's own limit (acoustic, Courant...) and the drag's explicit hold (m / c).
  double max_time_step(const SimState& s) const override;
  std::vector<TimeScale> time_scales(const SimState& s) const override;
  std::vector<std::string> assess(const std::vector<TimeScale>& all) const override;

  json save() const override;
  void load(const json& j) override;

 protected:
  // ---- what a solver supplies ----
  virtual void core_setup(const Params& p, const BoxConditions& faces) = 0;
  // The fluid at rest at excess pressure p0 in the pores of the first coupling.
  virtual void core_initialise(const mesh::StructuredMesh& m, const SolidCells& s, double p0) = 0;
  // One coupling interval of length dt > 0 (the mesh already moved to its end).
  virtual void core_advance(const mesh::StructuredMesh& m, const SolidCells& s, double dt, FluidCells& out) = 0;
  virtual double core_time_limit(const mesh::StructuredMesh& m) const = 0;
  // This coupling's statistics, one row of /series/fluid_<id>.
  virtual std::vector<std::pair<std::string, double>> core_stats() const = 0;
  virtual double core_fluid_mass() const = 0;
  virtual json core_save() const = 0;
  virtual void core_load(const json& j) = 0;
  virtual const char* plugin_name() const = 0;
  // The largest acoustic Courant number the core's coupling interval may reach (+inf: the
  // core has no acoustic limit, as the Darcy core).
  virtual double acoustic_courant_limit() const { return std::numeric_limits<double>::infinity(); }

  const std::string& pointer() const { return ptr_; }
  double rho_f() const { return rho_; }
  double C_f() const { return cf_; }
  double mu_f() const { return mu_; }

 private:
  void publish(SimState& s, const std::array<double, 3>& total);
  std::vector<std::string> assess_coupling(const std::vector<TimeScale>& all) const;

  std::string ptr_;
  DragLaw* drag_ = nullptr;
  double rho_ = 1000, cf_ = 4.4e-7, mu_ = 1.5e-3, u0_ = 0, margin_ = 1000;
  double drag_hold_ = 1;   // max_drag_hold: the coupling interval's limit in units of m/c
  double servo_hold_ = 2;  // max_servo_hold: its limit in units of the servo's dt / alpha
  bool gradp_ = true, sealed_ = true, initialised_ = false, walls_feel_mean_ = false;
  mesh::Index3 n_{16, 16, 16};
  BoxConditions faces_{};
  std::optional<FieldCoupling> coupling_;
  FluidCells cells_;
  double mean_p_ = 0, porosity_ = 1;
  std::vector<double> wall_p_;
  std::int64_t couplings_ = 0;
  std::array<double, 3> wall_{0, 0, 0};  // the last coupling's gather, solve, apply (s)
  std::array<double, 3> total_{0, 0, 0};  // the fluid's force on the grains at the last coupling (N)
};

}  // namespace grainlab::fluid
