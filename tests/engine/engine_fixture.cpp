#include "engine_fixture.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "grainlab/errors.hpp"
#include "grainlab/experiment.hpp"
#include "grainlab/scheduler.hpp"

namespace grainlab::test {

Registry& registry() {
  static Registry r = [] {
    Registry reg;
    reg.scan({GRAINLAB_TEST_PLUGIN_DIR});
    return reg;
  }();
  return r;
}

void add_sand(SimState& s, double E, double mu_s) {
  s.materials.names = {"sand"};
  s.materials.props = {json{{"E", E}, {"nu", 0.22}, {"density", 2670.0}, {"restitution", 0.87},
                            {"mu_s", mu_s}, {"mu_r", 0.35}, {"eta_r", 0.13}, {"beta_r", 0.3}}};
}

void random_cloud(SimState& s, int n, double L, double r0, double vmax, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<std::array<double, 4>> placed;
  while (static_cast<int>(placed.size()) < n) {
    const double r = r0 * (0.8 + 0.4 * u(rng));
    std::array<double, 4> p{r + u(rng) * (L - 2 * r), r + u(rng) * (L - 2 * r), r + u(rng) * (L - 2 * r), r};
    bool ok = true;
    for (const auto& q : placed) {
      const double dx = p[0] - q[0], dy = p[1] - q[1], dz = p[2] - q[2], rr = p[3] + q[3];
      if (dx * dx + dy * dy + dz * dz < rr * rr) { ok = false; break; }
    }
    if (!ok) continue;
    placed.push_back(p);
    const auto id = static_cast<std::int64_t>(placed.size());
    s.particles.add(id, p[0], p[1], p[2], r, 2670.0, 0, vmax * (2 * u(rng) - 1),
                    vmax * (2 * u(rng) - 1), vmax * (2 * u(rng) - 1), 0, 0, 0);
  }
}

void cube_walls(SimState& s, double L) {
  s.walls = Walls{};
  s.walls.cell.present = true;
  for (int a = 0; a < 3; ++a)
    for (int side = 0; side < 2; ++side) {
      Wall w;
      w.name = std::string(1, "xyz"[a]) + (side ? "_hi" : "_lo");
      w.n = {0, 0, 0};
      w.n[a] = side ? -1.0 : 1.0;
      w.offset = side ? -L : 0.0;
      s.walls.cell.index[a][side] = static_cast<int>(s.walls.list.size());
      s.walls.list.push_back(w);
    }
}

std::vector<ContactModel*> Models::list() const {
  std::vector<ContactModel*> l{dynamic_cast<ContactModel*>(hertz.get())};
  if (rolling) l.push_back(dynamic_cast<ContactModel*>(rolling.get()));
  return l;
}

Models make_models(SimState& s, bool with_rolling) {
  Models m;
  auto make = [&](const std::string& name, json params) {
    auto c = registry().create(name);
    const auto& info = registry().get(name).info;
    std::vector<std::string> errors;
    validate_and_fill(info.params, params, "/components/0/params", errors);
    Setup su;
    su.id = name;
    su.params = Params(params, "/components/0/params");
    su.state = &s;
    su.use = [](const std::string&) -> Component* { return nullptr; };
    su.log = [](const std::string&) {};
    c->setup(su);
    dynamic_cast<ContactModel*>(c.get())->materials_changed(s.materials, s.walls);
    return c;
  };
  m.hertz = make("contact/hertz_mindlin", json::object());
  if (with_rolling) m.rolling = make("contact/epsd_rolling", json{{"stiffness", "epsd"}});
  return m;
}

std::unique_ptr<Component> make_component(const std::string& plugin, json params, SimState& s,
                                          std::map<std::string, Component*> uses) {
  std::vector<std::string> errors;
  validate_and_fill(registry().get(plugin).info.params, params, "/components/0/params", errors);
  if (!errors.empty()) throw InputError(errors);
  auto c = registry().create(plugin);
  Setup su;
  su.id = plugin;
  su.pointer = "/components/0";
  su.params = Params(params, "/components/0/params");
  su.state = &s;
  su.use = [uses](const std::string& role) -> Component* {
    auto it = uses.find(role);
    return it == uses.end() ? nullptr : it->second;
  };
  su.log = [](const std::string&) {};
  c->setup(su);
  return c;
}

void run_into(json doc, const std::string& out, const std::string& resume,
              std::vector<std::int64_t> checkpoint_at) {
  auto errors = validate_experiment(doc, registry());
  if (!errors.empty()) throw InputError(errors);
  RunOptions o;
  o.out_dir = out;
  o.quiet = true;
  o.resume = resume;
  o.checkpoint_at_steps = std::move(checkpoint_at);
  run_experiment(doc, registry(), o);
}

std::string run_quietly(json doc, const std::string& tag) {
  const auto out = std::filesystem::temp_directory_path() /
                   ("grainlab_" + tag + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(out);
  run_into(doc, out.string());
  return out.string();
}

double checkpoint_cell_volume(const json& c) {
  const auto& w = c.at("walls");  // upper walls' offsets are negated face positions
  double v = 1;
  for (int a = 0; a < 3; ++a)
    v *= -w[2 * a + 1].at("offset").get<double>() - w[2 * a].at("offset").get<double>();
  return v;
}

}  // namespace grainlab::test
