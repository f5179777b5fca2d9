// fluid/piso_compressible: the paper's fluid (Eqs. 16-18, a compressible liquid by PISO on
// the mesh that moves with the sample, Eq. 19; CFDEMcoupling's cfdemSolverPiso family with
// a liquid equation of state and mesh motion). The numerics are piso_core.hpp's
// (docs/fluid-piso.md); the grains, walls and checkpoint are field_fluid.hpp's, shared with
// fluid/cvode_compressible.
#include "grainlab/fluid/field_fluid.hpp"
#include "grainlab/plugin.hpp"
#include "piso_core.hpp"

namespace {

using namespace grainlab;
using namespace grainlab::fluid;

class PisoCompressible : public FieldFluid {
 protected:
  void core_setup(const Params& p, const BoxConditions& faces) override {
    PisoOptions o;
    o.rho0 = p.num("rho_f");
    o.C_f = p.num("C_f");
    o.mu = p.num("mu_f");
    o.correctors = int(p.integer("correctors"));
    o.pressure_tolerance = p.num("pressure_tolerance");
    o.momentum_tolerance = p.num("momentum_tolerance");
    o.max_iterations = int(p.integer("max_iterations"));
    o.max_courant = p.num("max_courant");
    o.max_acoustic_courant = p.num("max_acoustic_courant");
    o.convection = p.flag("convection");
    o.viscous = p.flag("viscous");
    o.faces = faces;
    o.who = pointer();
    core_.emplace(o);
  }
  void core_initialise(const mesh::StructuredMesh& m, const SolidCells& s, double p0) override {
    core_->initialise(m, s, p0);
  }
  void core_advance(const mesh::StructuredMesh& m, const SolidCells& s, double dt, FluidCells& out) override {
    core_->advance(m, s, dt, out);
  }
  double core_time_limit(const mesh::StructuredMesh& m) const override { return core_->max_time_step(m); }
  double acoustic_courant_limit() const override { return core_->options().max_acoustic_courant; }
  std::vector<std::pair<std::string, double>> core_stats() const override {
    const PisoStats& st = core_->stats();
    std::vector<std::pair<std::string, double>> row{
        {"momentum_iterations", double(st.momentum_iterations)},
        {"momentum_residual", st.momentum_residual}};
    // One pair of columns per corrector (a fixed count: every row has the same columns).
    for (int k = 0; k < correctors(); ++k) {
      const std::string n = std::to_string(k + 1);
      const bool have = std::size_t(k) < st.pressure_iterations.size();
      row.emplace_back("pressure_iterations_" + n, have ? double(st.pressure_iterations[k]) : 0.0);
      row.emplace_back("pressure_residual_" + n, have ? st.pressure_residual[k] : 0.0);
    }
    row.emplace_back("continuity_error", st.continuity_error);
    row.emplace_back("courant", st.courant);
    row.emplace_back("acoustic_courant", st.acoustic_courant);
    return row;
  }
  double core_fluid_mass() const override { return core_ ? core_->fluid_mass() : 0.0; }
  json core_save() const override { return core_->save(); }
  void core_load(const json& j) override { core_->load(j); }
  const char* plugin_name() const override { return "fluid/piso_compressible"; }

 private:
  int correctors() const { return core_->options().correctors; }
  std::optional<PisoCore> core_;
};

PluginInfo info() {
  std::vector<ParamDecl> params = field_fluid_params();
  const std::vector<ParamDecl> own{
      P("correctors", ParamType::Integer, "1", "PISO pressure corrections per step (2: Issa's PISO)")
          .def(2).min(1).max(10),
      P("pressure_tolerance", ParamType::Number, "1",
        "relative residual at which each pressure solve stops (conjugate gradients)")
          .def(1e-10).min(0, true).max(1e-2),
      P("momentum_tolerance", ParamType::Number, "1",
        "relative residual of the momentum predictor's solves").def(1e-10).min(0, true).max(1e-2),
      P("max_iterations", ParamType::Integer, "1",
        "iterations per linear solve before the run stops with the residual reached").def(2000).min(1),
      P("max_courant", ParamType::Number, "1",
        "largest convective Courant number dt |u| / h a coupling interval may reach").def(1.0).min(0, true),
      P("max_acoustic_courant", ParamType::Number, "1",
        "largest acoustic Courant number dt c / h (c = 1 / sqrt(C_f)) of a coupling interval. "
        "The stability map (docs/speed-accuracy.md) on the small undrained scene: u within 1 % "
        "of the Darcy solver up to 3, wrong by 3x at 4 and by 150x at 10 with no other guard "
        "tripping; the default keeps a factor 2 from the first failure")
          .def(2.0).min(0, true),
      P("convection", ParamType::Bool, "", "keep the convective term of Eq. 17 (upwind, relative to the mesh)")
          .def(true),
      P("viscous", ParamType::Bool, "", "keep the viscous term div(a_f mu grad u) of Eq. 17").def(true),
  };
  params.insert(params.end(), own.begin(), own.end());
  return make_plugin<PisoCompressible>(
      "fluid/piso_compressible", "1.0",
      "The paper's pore fluid: the compressible volume-averaged Navier-Stokes equations "
      "(Eqs. 16-18, rho = rho_f + C_f p) by PISO on a mesh between the walls that moves "
      "with them (Eq. 19), drag from the `uses: drag` law (implicit in the momentum "
      "predictor) and the pressure-gradient force on the grains per cell piece (Eqs. 20-23), "
      "the pore pressure per wall from the boundary cells. Publishes u (pore-volume mean), "
      "pore_pressure_spread, porosity, fluid_mass, fluid_force_x/y/z; one row per coupling "
      "in /series/fluid_<id> (iterations, residuals, Courant numbers). docs/fluid-piso.md.",
      params);
}

}  // namespace

GRAINLAB_PLUGIN(info)
