#pragma once
// One grain on a plane, driven by the engine directly (so a test can hold a grain's rotation
// fixed, which no input can), and the closed forms the wall tests compare against.
#include <cmath>
#include <memory>
#include <numbers>

#include "../engine/engine_fixture.hpp"
#include "grainlab/dem_engine.hpp"

namespace grainlab::test {

// E low so that dt can be large; restitution low so that bounces die out quickly.
inline json wall_test_material(double mu) {
  return {{"E", 1e7}, {"nu", 0.3}, {"density", 2500.0}, {"restitution", 0.3},
          {"mu_s", mu}, {"mu_r", 0.0}, {"eta_r", 0.0}, {"beta_r", 0.0}};
}

// The Hertz overlap that carries `load` for a sphere of radius r on a plane of the same
// material: load = 4/3 E* sqrt(r) d^(3/2), E* = E / (2 (1 - nu^2)).
inline double rest_overlap(double r, double load, double E = 1e7, double nu = 0.3) {
  const double es = E / (2 * (1 - nu * nu));
  return std::pow(3 * load / (4 * es * std::sqrt(r)), 2.0 / 3.0);
}

inline double sphere_mass(double r, double rho = 2500.0) { return rho * 4.0 / 3.0 * std::numbers::pi * r * r * r; }

// A plane through p with normal n (unit), moving at v and turning at w about p.
inline Wall moving_plane(std::array<double, 3> p, std::array<double, 3> n, std::array<double, 3> v,
                         std::array<double, 3> w = {0, 0, 0}) {
  Wall wl;
  wl.name = "floor";
  wl.n = n;
  wl.point = p;
  wl.offset = n[0] * p[0] + n[1] * p[1] + n[2] * p[2];
  wl.prescribed = true;
  wl.velocity = v;
  wl.omega = w;
  wl.speed = n[0] * v[0] + n[1] * v[1] + n[2] * v[2];
  return wl;
}

// A scene with the real contact/hertz_mindlin; the model outlives the engine. Its Coulomb
// cap is on spring + dashpot (coulomb_cap: total): with LIGGGHTS' cap on the spring alone,
// the dashpot is unchecked while the spring loads, and a grain put on a belt already
// running at 0.05 m/s gets a kick of 1 % of the belt speed in its first steps (measured).
struct GrainScene {
  SimState s;
  std::unique_ptr<Component> hertz;
  std::unique_ptr<DemEngine> engine;

  explicit GrainScene(double mu) {
    s.materials.names = {"sand"};
    s.materials.props = {wall_test_material(mu)};
  }
  // Starts the engine (after the particles and walls are in): the start state's forces.
  void start(double dt) {
    hertz = make_component("contact/hertz_mindlin", json{{"coulomb_cap", "total"}}, s);
    auto* model = dynamic_cast<ContactModel*>(hertz.get());
    model->materials_changed(s.materials, s.walls);
    engine = std::make_unique<DemEngine>(s, EngineOptions{});
    s.dt = dt;
    engine->set_contact_models({model});
    engine->setup_forces();
  }
  // The grain cannot turn: its angular velocity stays at w (infinite inertia).
  void lock_rotation(std::size_t a) { s.particles.inv_inertia[a] = 0; }
  void step() { engine->step(); }
  // The tangential force of the grain's one wall contact over mu_s |F_n| (0 without one).
  double friction_use(double mu) const {
    if (s.pw.n != 1) return 0;
    const double ft = std::hypot(s.pw.ftx[0], s.pw.fty[0], s.pw.ftz[0]);
    return ft / (mu * std::abs(s.pw.fn[0]));
  }
};

}  // namespace grainlab::test
