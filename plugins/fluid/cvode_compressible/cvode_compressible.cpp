// fluid/cvode_compressible: the Darcy limit of the pore fluid (fluid inertia neglected), the
// pore-pressure diffusion of a compressible liquid in a deforming skeleton (Goren et al.
// 2010) on the mesh that moves with the sample (Eq. 19), integrated by SUNDIALS CVODE (BDF,
// Newton, KLU or preconditioned SPGMR): a stiff implicit alternative to the paper's PISO that
// steps far past the acoustic and explicit diffusion limits where the physics allows. The
// numerics are darcy_core.hpp's (docs/fluid-darcy.md); the grains, walls and checkpoint are
// field_fluid.hpp's, shared with fluid/piso_compressible.
#include <limits>

#include "darcy_core.hpp"
#include "grainlab/fluid/field_fluid.hpp"
#include "grainlab/plugin.hpp"

namespace {

using namespace grainlab;
using namespace grainlab::fluid;

class CvodeCompressible : public FieldFluid {
 protected:
  void core_setup(const Params& p, const BoxConditions& faces) override {
    DarcyOptions o;
    o.rho0 = p.num("rho_f");
    o.C_f = p.num("C_f");
    o.mu = p.num("mu_f");
    o.linear_solver = p.str("linear_solver");
    o.rtol = p.num("rtol");
    o.atol = p.num("atol");
    o.max_steps = long(p.integer("max_steps"));
    o.max_order = int(p.integer("max_order"));
    o.faces = faces;
    o.who = pointer();
    core_.emplace(o);
  }
  void core_initialise(const mesh::StructuredMesh& m, const SolidCells& s, double p0) override {
    core_->initialise(m, s, p0);
  }
  void core_advance(const mesh::StructuredMesh& m, const SolidCells& s, double dt, FluidCells& out) override {
    core_->advance(m, s, dt, out);
    explicit_ = core_->explicit_limit(m, s);
  }
  // Implicit in time: no step limit of its own (CVODE controls its error); the coupling
  // interval is bounded by the drag's explicit hold on the grains only.
  double core_time_limit(const mesh::StructuredMesh&) const override {
    return std::numeric_limits<double>::infinity();
  }
  std::vector<std::pair<std::string, double>> core_stats() const override {
    const DarcyStats& st = core_->stats();
    return {{"steps", double(st.steps)},
            {"last_order", double(st.last_order)},
            {"last_step", st.last_step},
            {"explicit_limit", explicit_},
            {"rhs_evals", double(st.rhs_evals)},
            {"jac_evals", double(st.jac_evals)},
            {"lin_setups", double(st.lin_setups)},
            {"nonlin_iters", double(st.nonlin_iters)},
            {"nonlin_conv_fails", double(st.nonlin_conv_fails)},
            {"err_test_fails", double(st.err_test_fails)},
            {"lin_iters", double(st.lin_iters)},
            {"seconds", st.seconds}};
  }
  double core_fluid_mass() const override { return core_ ? core_->fluid_mass() : 0.0; }
  json core_save() const override { return core_->save(); }
  void core_load(const json& j) override { core_->load(j); }
  const char* plugin_name() const override { return "fluid/cvode_compressible"; }

 private:
  std::optional<DarcyCore> core_;
  double explicit_ = 0;
};

PluginInfo info() {
  std::vector<ParamDecl> params = field_fluid_params();
  const std::vector<ParamDecl> own{
      P("linear_solver", ParamType::String, "",
        "Newton's linear solver: \"klu\" (sparse direct, the 7-point Jacobian) or \"spgmr\" "
        "(GMRES preconditioned by ILU(0) of the same Jacobian)")
          .def("klu").choices({"klu", "spgmr"}),
      P("rtol", ParamType::Number, "1", "CVODE's relative tolerance").def(1e-6).min(0, true).max(1e-1),
      P("atol", ParamType::Number, "Pa", "CVODE's absolute tolerance on the pressure").def(1e-3).min(0, true),
      P("max_steps", ParamType::Integer, "1",
        "CVODE steps per coupling interval before the run stops (CV_TOO_MUCH_WORK)").def(100000).min(1),
      P("max_order", ParamType::Integer, "1", "highest BDF order").def(5).min(1).max(5),
  };
  params.insert(params.end(), own.begin(), own.end());
  return make_plugin<CvodeCompressible>(
      "fluid/cvode_compressible", "1.0",
      "The Darcy limit of the pore fluid: pore-pressure diffusion of a compressible liquid "
      "(Eq. 18) in the deforming skeleton (Goren et al. 2010), the fluid mass per cell of "
      "the mesh that moves with the walls (Eq. 19) integrated by SUNDIALS CVODE (BDF, "
      "Newton, KLU or SPGMR); permeability k = mu a_f^2 / B from the `uses: drag` law, so "
      "drag and flow agree; drag and the pressure-gradient force on the grains per cell "
      "piece (Eqs. 20-23), the pore pressure per wall. Publishes u (pore-volume mean), "
      "pore_pressure_spread, porosity, fluid_mass, fluid_force_x/y/z; one row per coupling "
      "in /series/fluid_<id> (CVODE's steps, order, step size, evaluations, failures). "
      "docs/fluid-darcy.md.",
      params);
}

}  // namespace

GRAINLAB_PLUGIN(info)
