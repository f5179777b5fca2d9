#pragma once
// Test scaffolding for the contact plugins: loads the built plugin libraries through the
// Registry, builds a small SimState in code and drives it with the DemEngine, so the tests
// exercise exactly what an experiment runs.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include <omp.h>

#include "grainlab/component.hpp"
#include "grainlab/dem_engine.hpp"
#include "grainlab/errors.hpp"
#include "grainlab/params.hpp"
#include "grainlab/registry.hpp"
#include "grainlab/state.hpp"

namespace ct {

using grainlab::json;

inline grainlab::Registry& registry() {
  static grainlab::Registry r = [] {
    grainlab::Registry reg;
    for (const char* name : {"hertz_mindlin", "epsd_rolling", "linear_spring_dashpot"})
      reg.load_library(std::string(GRAINLAB_TEST_PLUGIN_DIR) + "/libgrainlab_contact_" + name +
                       ".so");
    return reg;
  }();
  return r;
}

struct Model {
  std::unique_ptr<grainlab::Component> owner;
  grainlab::ContactModel* m = nullptr;
};

// A plugin instance with validated parameters, as the experiment loader makes it.
inline Model make_model(const std::string& plugin, json params, grainlab::SimState& s) {
  const auto& lp = registry().get(plugin);
  std::vector<std::string> errors;
  grainlab::validate_and_fill(lp.info.params, params, "/components/0/params", errors);
  if (!errors.empty()) throw grainlab::InputError(errors);
  Model out;
  out.owner = registry().create(plugin);
  grainlab::Setup su;
  su.id = plugin;
  su.pointer = "/components/0";
  su.params = grainlab::Params(params, "/components/0/params");
  su.state = &s;
  su.use = [](const std::string&) -> grainlab::Component* { return nullptr; };
  su.log = [](const std::string&) {};
  out.owner->setup(su);
  out.m = dynamic_cast<grainlab::ContactModel*>(out.owner.get());
  if (!out.m) throw std::runtime_error(plugin + " is not a contact model");
  return out;
}

// A tiny scene: materials, spheres, planar walls, contact models, the engine.
struct Scene {
  grainlab::SimState s;
  std::vector<Model> models;
  std::unique_ptr<grainlab::DemEngine> engine;

  std::uint16_t material(const std::string& name, json props) {
    s.materials.names.push_back(name);
    s.materials.props.push_back(std::move(props));
    return static_cast<std::uint16_t>(s.materials.size() - 1);
  }
  void sphere(std::int64_t id, std::array<double, 3> x, double r, double rho, std::uint16_t mat,
              std::array<double, 3> v = {0, 0, 0}, std::array<double, 3> w = {0, 0, 0}) {
    s.particles.add(id, x[0], x[1], x[2], r, rho, mat, v[0], v[1], v[2], w[0], w[1], w[2]);
  }
  void wall(const std::string& name, std::array<double, 3> n, double offset, std::uint16_t mat) {
    grainlab::Wall w;
    w.name = name;
    w.n = n;
    w.offset = offset;
    w.material = mat;
    s.walls.list.push_back(w);
  }
  void add_model(const std::string& plugin, json params = json::object()) {
    models.push_back(make_model(plugin, std::move(params), s));
  }
  // Pair tables, engine, first forces (as the scheduler does at a stage start).
  // One thread: the machine is shared and these scenes are tiny (results do not depend on
  // the thread count; test_contact_kernels checks that).
  void start(double dt, grainlab::EngineOptions opt = {}) {
    omp_set_num_threads(1);
    s.dt = dt;
    std::vector<grainlab::ContactModel*> ms;
    for (auto& m : models) {
      m.m->materials_changed(s.materials, s.walls);
      ms.push_back(m.m);
    }
    engine = std::make_unique<grainlab::DemEngine>(s, opt);
    engine->set_contact_models(ms);
    engine->force_rebuild();
    engine->compute_forces();
  }
  void step() { engine->step(); }

  // Index of the particle with global id `gid` (the engine may reorder particles).
  std::size_t at(std::int64_t gid) const {
    for (std::size_t a = 0; a < s.particles.size(); ++a)
      if (s.particles.id[a] == gid) return a;
    throw std::runtime_error("no particle " + std::to_string(gid));
  }
};

inline double sphere_mass(double r, double rho) {
  return rho * 4.0 / 3.0 * std::numbers::pi * r * r * r;
}
inline double e_star(double E1, double nu1, double E2, double nu2) {
  return 1.0 / ((1 - nu1 * nu1) / E1 + (1 - nu2 * nu2) / E2);
}

// Undamped Hertz impact at approach speed v (analytic, e.g. Johnson 1985 sec. 11.4):
// K = (4/3) E* sqrt(R*), d_max = (5 m* v^2 / (4 K))^(2/5), F_max = K d_max^(3/2),
// t_c = 2 (d_max / v) int_0^1 dx / sqrt(1 - x^(5/2)) = (d_max / v) 0.8 B(2/5, 1/2).
struct HertzImpact {
  double d_max, f_max, t_c;
};
inline HertzImpact hertz_impact(double mstar, double rstar, double estar, double v) {
  const double K = 4.0 / 3.0 * estar * std::sqrt(rstar);
  HertzImpact h;
  h.d_max = std::pow(5 * mstar * v * v / (4 * K), 0.4);
  h.f_max = K * std::pow(h.d_max, 1.5);
  const double B = std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
  h.t_c = h.d_max / v * 0.8 * B;
  return h;
}

}  // namespace ct

namespace ct {

// What one collision did: duration (overlap sign changes, interpolated between steps),
// largest overlap and contact force, steps taken.
struct Collision {
  double t_c = 0, d_max = 0, f_max = 0;
  long steps = 0;
  bool ended = false;
};

// Steps until the overlap returned to <= 0 after a contact (or max_steps).
inline Collision collide(Scene& sc, const std::function<double()>& overlap,
                         const std::function<double()>& force, long max_steps) {
  Collision c;
  double prev = overlap(), t_prev = sc.s.time, t_start = -1;
  for (long k = 0; k < max_steps; ++k) {
    sc.step();
    const double d = overlap(), t = sc.s.time;
    if (prev <= 0 && d > 0 && t_start < 0) t_start = t_prev + (t - t_prev) * (-prev) / (d - prev);
    if (t_start >= 0) {
      c.d_max = std::max(c.d_max, d);
      c.f_max = std::max(c.f_max, force());
      if (d <= 0) {
        c.t_c = t_prev + (t - t_prev) * prev / (prev - d) - t_start;
        c.steps = k + 1;
        c.ended = true;
        return c;
      }
    }
    prev = d;
    t_prev = t;
  }
  c.steps = max_steps;
  return c;
}

}  // namespace ct
