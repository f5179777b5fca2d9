// fluid/constant_volume: the classical constant-volume "undrained" test. An incompressible
// pore fluid in a sealed cell keeps the sample's volume constant; the shear servo enforces
// that (its lateral walls keep V while holding b) and the pore pressure is the reaction of
// the constraint: u = sigma_3 (cell pressure, total) - sigma_3' (the walls' contact stress),
// reported by the servo through set_reaction(). It is the limit K_f -> inf of
// fluid/lumped_undrained, and swaps against it in one line of the graph.
//
// A stage with this fluid needs a servo that enforces the constraint (servo/true_triaxial
// or servo/constant_p); without one the run stops, rather than shear a "constant-volume"
// sample whose volume is free and whose u stays 0.
#include <cmath>
#include <limits>
#include <sstream>

#include "grainlab/errors.hpp"
#include "grainlab/plugin.hpp"

namespace {

using namespace grainlab;

class ConstantVolume : public FluidSolver {
 public:
  void setup(Setup& s) override {
    ptr_ = s.pointer;
    log_ = s.log;
    drift_tol_ = s.params.num("volume_tol");
  }

  void stage_begin(SimState& s) override {
    if (!s.walls.cell.present)
      throw InputError(ptr_ + ": fluid/constant_volume needs a closed cuboid cell (six walls)");
    if (!sealed_) {  // sealed once, at its first stage (or restored from a checkpoint)
      v0_ = s.walls.volume();
      sealed_ = true;
      u_ = 0;
      if (log_) {
        std::ostringstream o;
        o << "sealed at cell volume " << v0_ << " m^3 (porosity "
          << 1 - s.particles.solid_volume() / v0_ << ")";
        log_(o.str());
      }
    }
    advances_ = 0;
    publish(s);
  }

  void advance(SimState& s, double dt) override {
    // The stage-start coupling (dt = 0) comes after every stage_begin, the servos' included,
    // and before any step: it is not one of the steps a servo reports after.
    if (dt == 0) {
      publish(s);
      return;
    }
    // The servo reports u after every step; two advances without a report: nobody holds V.
    if (advances_ > 0 && !reported_)
      throw RunError(ptr_ + ": fluid/constant_volume in stage '" + s.stage + "' at step " + std::to_string(s.step) +
                     " but no servo enforces the constant volume (add servo/true_triaxial or "
                     "servo/constant_p to the stage, or use fluid/lumped_undrained)");
    ++advances_;
    reported_ = false;
    const double drift = std::abs(s.walls.volume() / v0_ - 1);
    if (drift > drift_tol_) {
      std::ostringstream o;
      o << ptr_ << ": the cell volume drifted " << drift << " from the sealed volume at step "
        << s.step << " (volume_tol " << drift_tol_ << "): the servo cannot keep V (its "
        << "lateral walls are at their speed cap; lower the strain rate or raise speed_factor)";
      throw RunError(o.str());
    }
    publish(s);
  }

  double pore_pressure() const override { return u_; }
  double volumetric_stiffness() const override { return std::numeric_limits<double>::infinity(); }
  void set_reaction(double u) override {
    u_ = u;
    reported_ = true;
  }

  json save() const override {
    return {{"sealed", sealed_}, {"V0", v0_}, {"u", u_}, {"reported", reported_}};
  }
  void load(const json& j) override {
    sealed_ = j.value("sealed", false);
    v0_ = j.value("V0", 0.0);
    u_ = j.value("u", 0.0);
    reported_ = j.value("reported", false);
  }

 private:
  void publish(SimState& s) const {
    s.metrics["u"] = u_;
    s.metrics["volume_drift"] = s.walls.volume() / v0_ - 1;
  }
  double v0_ = 0, u_ = 0, drift_tol_ = 1e-6;
  bool sealed_ = false, reported_ = false;
  long long advances_ = 0;
  std::string ptr_;
  std::function<void(const std::string&)> log_;
};

PluginInfo info() {
  return make_plugin<ConstantVolume>(
      "fluid/constant_volume", "1.0",
      "Constant-volume undrained test: an incompressible pore fluid; the shear servo keeps "
      "the cell volume while holding b, and u = sigma_3 (total target) - sigma_3' is the "
      "constraint's reaction. The limit K_f -> inf of fluid/lumped_undrained. Publishes u, "
      "volume_drift (V / V_sealed - 1).",
      {P("volume_tol", ParamType::Number, "1",
         "largest relative drift of the cell volume from the sealed volume before the run "
         "stops (the servo holds V to round-off unless its walls hit their speed cap)")
           .def(1e-6).min(0, true)});
}

}  // namespace

GRAINLAB_PLUGIN(info)
