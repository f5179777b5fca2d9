// The DEM engine's public face: integration (velocity Verlet, as LIGGGHTS' nve/sphere),
// health checks, checkpoints of contact history. The neighbour list and the force pass
// live in neighbour_list.cpp and force_pass.cpp.
#include "grainlab/dem_engine.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <unordered_map>

#include <omp.h>

#include "engine_impl.hpp"
#include "grainlab/errors.hpp"
#include "grainlab/stepper.hpp"

namespace grainlab {

namespace {
std::uint64_t pair_key(std::int64_t a, std::int64_t b) {
  return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint64_t>(b);
}

// For each wanted history column, the index of the column of that name in `have` (-1:
// none, it starts at zero). How springs carry between stages and out of a checkpoint.
std::vector<int> columns_by_name(const std::vector<std::string>& wanted,
                                 const std::vector<std::string>& have) {
  std::vector<int> from(wanted.size(), -1);
  for (std::size_t c = 0; c < wanted.size(); ++c)
    for (std::size_t o = 0; o < have.size(); ++o)
      if (have[o] == wanted[c]) from[c] = int(o);
  return from;
}
}  // namespace

// ---------------------------------------------------------------- integration
void DemEngine::Impl::half_kick() {
  Particles& P = s.particles;
  const double h = 0.5 * s.dt;
#pragma omp parallel
  {
    const auto [a0, a1] = own_particles();
    steps.half_kick(P, a0, a1, h);
  }
}

// The first half kick and the drift: in one pass over the particles, or deferred to the
// force pass (engine_impl.hpp, drift_deferred). The walls move now either way.
void DemEngine::Impl::kick_and_drift(bool defer) {
  kicked_energy_step = -1;  // the velocities change
  const std::size_t n = s.particles.size();
  drift_deferred = defer && drift_bound >= 0 && drift_bound_dt == s.dt && x0.size() == n &&
                   !need_build;
  if (!drift_deferred) kick_and_drift_now();
  for (auto& w : s.walls.list) w.advance(s.dt);
}

void DemEngine::Impl::kick_and_drift_now() {
  Particles& P = s.particles;
  const std::size_t n = P.size();
  const double dt = s.dt, h = 0.5 * s.dt;
  if (x0.size() != n) {  // particles added since the build: measure from here, rebuild
    x0 = P.x; y0 = P.y; z0 = P.z;
    need_build = true;
  }
  double worst = 0;
#pragma omp parallel reduction(max : worst)
  {
    const auto [a0, a1] = own_particles();
    worst = std::max(worst, steps.kick_drift(P, x0.data(), y0.data(), z0.data(), a0, a1, dt, h));
  }
  max_disp = std::sqrt(worst);
}

void DemEngine::Impl::drift_now() {
  if (!drift_deferred) return;
  drift_deferred = false;
  kick_and_drift_now();
}

std::size_t DemEngine::Impl::declare_models(std::vector<ContactModel*> m) {
  std::vector<std::string> names;
  history_base.clear();
  for (ContactModel* model : m) {
    history_base.push_back(names.size());
    for (const auto& h : model->history()) names.push_back(h.name);
  }
  // Carry columns over by name (a stage that keeps the same models keeps its springs).
  if (names != history_names) {
    const std::vector<int> from = columns_by_name(names, history_names);
    pp.remap_history(from);
    pw.remap_history(from);
  }
  history_names = names;
  history_columns = names.size();
  models = std::move(m);
  return history_columns;
}

// ---------------------------------------------------------------- public API
DemEngine::DemEngine(SimState& s, EngineOptions opt) : impl_(std::make_unique<Impl>(s, opt)) {
  if (opt.max_overlap_fraction <= 0)
    throw InputError("/dem/max_overlap_fraction: must be > 0");
}
DemEngine::~DemEngine() = default;

void DemEngine::set_contact_models(std::vector<ContactModel*> models) {
  impl_->declare_models(std::move(models));
  impl_->bind_batches();
}
const std::vector<ContactModel*>& DemEngine::contact_models() const { return impl_->models; }

void DemEngine::initial_integrate(bool defer_to_force_pass) {
  impl_->kick_and_drift(defer_to_force_pass);
  impl_->s.time += impl_->s.dt;
  ++impl_->s.step;
  ++impl_->s.stage_step;
}

void DemEngine::update_neighbours() {
  Impl& m = *impl_;
  double wall_disp = 0;
  for (const auto& w : m.s.walls.list) wall_disp = std::max(wall_disp, w.displacement_since_build);
  if (m.drift_deferred) {
    // no particle can have moved further than the bound: certainly no rebuild (its margin,
    // a billionth of the skin, covers the rounding of the displacements it bounds)
    if (m.drift_bound + wall_disp + 1e-9 * m.opt.skin <= 0.5 * m.opt.skin) return;
    m.drift_now();  // near the limit: the particles' own displacements decide
  }
  if (m.need_build || m.max_disp + wall_disp > 0.5 * m.opt.skin) m.build();
}

void DemEngine::compute_forces() {
  Impl& m = *impl_;
  m.ensure_list();
  m.forces();
}

void DemEngine::final_integrate() { impl_->half_kick(); }

void DemEngine::compute_forces_and_kick(bool scan_health) {
  Impl& m = *impl_;
  m.ensure_list();
  m.forces(true, scan_health);
}

void DemEngine::setup_forces() {
  Impl& m = *impl_;
  // Sort at every stage start, so a resumed run and an uninterrupted one order their
  // particles, pairs and sums alike from here on (bit-identical restarts).
  if (m.opt.sort_every > 0) m.builds_since_sort = m.opt.sort_every;
  m.build();
  const double dt = m.s.dt;
  m.s.dt = 0;  // springs do not advance
  try {
    m.forces();
  } catch (...) {
    m.s.dt = dt;
    throw;
  }
  m.s.dt = dt;
  m.bind_batches();
}

void DemEngine::step() { Stepper(*this, impl_->s).step(); }

void DemEngine::check_health(bool scanned) const {
  const Impl& m = *impl_;
  const Particles& P = m.s.particles;
  auto where = [&](std::size_t a) {
    std::ostringstream o;
    o << "particle id " << P.id[a] << " at (" << P.x[a] << ", " << P.y[a] << ", " << P.z[a]
      << ") m, step " << m.s.step << ", t = " << m.s.time << " s";
    return o.str();
  };
  // One parallel scan flags trouble (non-finite state, or beyond a wall by more than the
  // margin); only then a serial scan finds the lowest offending particle, so the message
  // is the same whatever the thread count.
  const std::size_t n = P.size();
  const double margin = m.escape_margin();
  const auto& W = m.s.walls.list;
  const std::size_t nw = W.size();
  auto outside = [&](std::size_t a, std::size_t k) {
    const auto& w = W[k];
    return w.n[0] * P.x[a] + w.n[1] * P.y[a] + w.n[2] * P.z[a] - w.offset < -margin;
  };
  // Escape is tested on the wall candidates only: a particle within the margin of a wall
  // at the last rebuild is one (r + skin), and none moves skin/2 before the next.
  // Both tests in the one scan, each particle on the thread that integrates it: a serial
  // read of the wall candidates' positions here made the other thread's next drift wait
  // for those cache lines (measured: its drift 2.2 x the first thread's).
  // With `scanned`, the fused force pass has run these tests as it kicked.
  int trouble = m.pw_cand.start.size() == n + 1 ? 0 : 1;  // no list for these particles: the full scan decides
  if (scanned && !trouble) {
    trouble = m.scanned_trouble;
  } else if (!trouble) {
#pragma omp parallel reduction(| : trouble)
    {
      const auto [a0, a1] = m.own_particles();
      trouble |= m.unhealthy(a0, a1);
    }
  }
  if (trouble) {
    for (std::size_t a = 0; a < n; ++a)
      if (m.steps.non_finite(P, a, a + 1))  // the scan's own test, one particle
        throw RunError("numerical blow-up: non-finite state for " + where(a) +
                       "; the time step is probably above critical");
    // escape (checked before overlaps: an escaped particle also overlaps its wall hugely)
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t k = 0; k < nw; ++k)
        if (outside(a, k))
          throw RunError("particle left the domain through wall '" + W[k].name + "': " +
                         where(a) + "; the contact stiffness or time step cannot hold it");
  }
  if (m.worst_overlap > m.opt.max_overlap_fraction) {
    // name the worst pair
    double worst = 0; std::size_t who = 0;
    for (std::size_t q = 0; q < m.pp.n; ++q) {
      const double f = m.pp.overlap[q] / std::min(P.radius[m.pp.i[q]], P.radius[m.pp.j[q]]);
      if (f > worst) { worst = f; who = m.pp.i[q]; }
    }
    for (std::size_t q = 0; q < m.pw.n; ++q) {
      const double f = m.pw.overlap[q] / P.radius[m.pw.i[q]];
      if (f > worst) { worst = f; who = m.pw.i[q]; }
    }
    std::ostringstream o;
    o << "overlap explosion: overlap " << worst << " x radius (limit "
      << m.opt.max_overlap_fraction << ", /dem/max_overlap_fraction) for " << where(who)
      << "; reduce the time step or the loading rate, or check the stiffness";
    throw RunError(o.str());
  }
}

void DemEngine::force_rebuild() { impl_->need_build = true; }

std::vector<std::pair<std::string, std::size_t>> DemEngine::memory_bytes() const {
  const Impl& m = *impl_;
  auto cap = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  const Particles& P = m.s.particles;
  std::size_t particles = cap(P.id) + cap(P.x) + cap(P.y) + cap(P.z) + cap(P.vx) + cap(P.vy) +
                          cap(P.vz) + cap(P.wx) + cap(P.wy) + cap(P.wz) + cap(P.fx) + cap(P.fy) +
                          cap(P.fz) + cap(P.tx) + cap(P.ty) + cap(P.tz) + cap(P.radius) +
                          cap(P.mass) + cap(P.inertia) + cap(P.inv_mass) + cap(P.inv_inertia) +
                          cap(P.material);
  for (const auto& f : P.fields)
    for (const auto& c : f.columns) particles += cap(c);
  auto candidates = [&](const detail::Candidates& c) {
    return cap(c.start) + cap(c.i) + cap(c.j) + cap(c.pair_type) + cap(c.slot);
  };
  const std::size_t work = cap(m.xr) + cap(m.pk) + cap(m.touch_pp) + cap(m.touch_pw) +
                           cap(m.count_pp) + cap(m.count_pw) + cap(m.src_pp) + cap(m.src_pw) +
                           cap(m.loads) + cap(m.chunk_worst);
  std::size_t rest = cap(m.pj_start) + cap(m.pj_list) + cap(m.pj_owner) + cap(m.gather_from) +
                     cap(m.reach) + cap(m.x0) + cap(m.y0) + cap(m.z0) +
                     cap(m.cell_cols) + cap(m.cell_top);
  for (const auto* v : {&m.found, &m.pj_count, &m.wall_found})
    for (const auto& b : *v) rest += cap(b);
  return {{"particles", particles},
          {"candidates", candidates(m.pp_cand) + candidates(m.pw_cand)},
          {"contact_sets", m.pp.bytes() + m.pw.bytes()},
          {"force_work", work},
          {"other", rest}};
}

double DemEngine::kinetic_energy() const {
  // Fixed blocks (the force pass's chunks) summed in order: the same value for any thread
  // count. Each thread sums the chunks of its own particles, which it has just integrated.
  const Impl& m = *impl_;
  const Particles& P = m.s.particles;
  const std::size_t n = P.size(), block = m.chunk, nb = (n + block - 1) / block;
  std::vector<double> part(nb, 0.0);
#pragma omp parallel
  {
    const auto [a0, a1] = m.own_particles();
    for (std::size_t b = a0 / block; b * block < a1; ++b)
      part[b] = detail::kinetic_energy_of(P, b * block, std::min(n, (b + 1) * block));
  }
  return std::accumulate(part.begin(), part.end(), 0.0);
}

double DemEngine::kinetic_energy_after_kick() const {
  const Impl& m = *impl_;
  return m.kicked_energy_step == m.s.step ? m.kicked_energy : kinetic_energy();
}

double DemEngine::max_overlap_fraction() const { return impl_->worst_overlap; }
const EngineStats& DemEngine::stats() const { return impl_->stats; }
double DemEngine::skin() const { return impl_->opt.skin; }

// ---------------------------------------------------------------- checkpoints
// The last force pass's contacts, keyed by particle ids (walls by index).
json DemEngine::save_history() const {
  const Impl& m = *impl_;
  const Particles& P = m.s.particles;
  json out = json::object();
  out["columns"] = m.history_names;
  auto dump = [&](const detail::ContactSet& set, bool wall) {
    json keys = json::array(), cols = json::array();
    std::vector<std::vector<double>> c(set.hist.size());
    for (std::size_t q = 0; q < set.n; ++q) {
      if (set.i[q] == detail::kNoParticle) continue;
      keys.push_back(pair_key(P.id[set.i[q]], wall ? std::int64_t(set.j[q]) : P.id[set.j[q]]));
      for (std::size_t h = 0; h < set.hist.size(); ++h) c[h].push_back(set.hist[h][q]);
    }
    for (auto& v : c) cols.push_back(v);
    return json{{"keys", keys}, {"history", cols}};
  };
  out["pp"] = dump(m.pp, false);
  out["pw"] = dump(m.pw, true);
  // The state the neighbour list was built from, so a run resumed inside a stage rebuilds
  // the very same list (same candidates, same order, same sums: bit-identical).
  json walls_disp = json::array(), walls_reach = json::array();
  for (const auto& w : m.s.walls.list) {
    walls_disp.push_back(w.displacement_since_build);
    walls_reach.push_back(w.reach);
  }
  out["build"] = {{"x0", m.x0}, {"y0", m.y0}, {"z0", m.z0}, {"wall_offset0", m.wall_offset0},
                  {"wall_n0", m.wall_n0}, {"wall_point0", m.wall_point0},
                  {"wall_displacement", walls_disp}, {"wall_reach", walls_reach},
                  {"builds_since_sort", m.builds_since_sort}};
  return out;
}

// Builds the neighbour list of a checkpoint: from the positions and wall offsets of the
// list's own build, in the saved particle order (no sort), then the walls' travel since.
// Without that record (an older checkpoint, or particles added since) a fresh build.
void DemEngine::Impl::rebuild_saved_list(const json& b) {
  Impl& m = *this;
  Particles& P = m.s.particles;
  auto& W = m.s.walls.list;
  m.drift_bound = -1;  // the state is a checkpoint's
  if (b.is_null() || b.at("x0").size() != P.size() || b.at("wall_offset0").size() != W.size() ||
      P.size() == 0) {
    m.build();
    return;
  }
  std::vector<double> x0 = b.at("x0").get<std::vector<double>>(),
                      y0 = b.at("y0").get<std::vector<double>>(),
                      z0 = b.at("z0").get<std::vector<double>>();
  const auto off0 = b.at("wall_offset0").get<std::vector<double>>();
  const auto disp = b.at("wall_displacement").get<std::vector<double>>();
  // planes as they were at the build (older checkpoints: as now, walls only translated)
  using V3 = std::array<double, 3>;
  const auto n0 = b.value("wall_n0", json::array()).get<std::vector<V3>>();
  const auto p0 = b.value("wall_point0", json::array()).get<std::vector<V3>>();
  const auto reach = b.value("wall_reach", json::array()).get<std::vector<double>>();
  const bool planes = n0.size() == W.size() && p0.size() == W.size() && reach.size() == W.size();
  std::vector<double> off(W.size());
  std::vector<V3> n(W.size()), p(W.size());
  for (std::size_t k = 0; k < W.size(); ++k) {
    off[k] = W[k].offset;
    n[k] = W[k].n;
    p[k] = W[k].point;
    W[k].offset = off0[k];
    if (planes) { W[k].n = n0[k]; W[k].point = p0[k]; }
  }
  P.x.swap(x0); P.y.swap(y0); P.z.swap(z0);
  m.no_sort_once = true;
  m.build();  // sets the reference to these positions, as the original build did
  P.x.swap(x0); P.y.swap(y0); P.z.swap(z0);
  for (std::size_t k = 0; k < W.size(); ++k) {
    W[k].offset = off[k];
    W[k].n = n[k];
    W[k].point = p[k];
    W[k].displacement_since_build = disp[k];
    if (planes) W[k].reach = reach[k];
  }
  m.builds_since_sort = b.at("builds_since_sort").get<std::int64_t>();
}

// Puts the saved contacts into the contact set, then builds: the build's carry-over gives
// them their candidates exactly as after an uninterrupted step.
void DemEngine::load_history(const json& j) {
  Impl& m = *impl_;
  const Particles& P = m.s.particles;
  std::unordered_map<std::int64_t, std::uint32_t> index;
  index.reserve(P.size());
  for (std::size_t a = 0; a < P.size(); ++a) index[P.id[a]] = static_cast<std::uint32_t>(a);
  // saved columns by name (as declare_models carries them between stages); a column the
  // stage's models declare but the checkpoint lacks starts at zero
  std::vector<std::string> saved_names;
  if (j.contains("columns")) saved_names = j.at("columns").get<std::vector<std::string>>();
  else saved_names = m.history_names;  // a checkpoint without names: by position
  const std::vector<int> from = columns_by_name(m.history_names, saved_names);
  auto fill = [&](detail::ContactSet& set, const json& d, bool wall) {
    const auto keys = d.at("keys").get<std::vector<std::uint64_t>>();
    std::vector<std::vector<double>> cols;
    for (const auto& c : d.at("history")) cols.push_back(c.get<std::vector<double>>());
    set.reserve(keys.size(), m.history_columns);
    std::size_t q = 0;
    for (std::size_t e = 0; e < keys.size(); ++e) {
      const auto ia = index.find(static_cast<std::int64_t>(keys[e] >> 32));
      const std::int64_t low = static_cast<std::int64_t>(keys[e] & 0xffffffffu);
      const auto ib = wall ? index.end() : index.find(low);
      if (ia == index.end() || (!wall && ib == index.end())) continue;  // particle gone
      set.i[q] = ia->second;
      set.j[q] = wall ? static_cast<std::uint32_t>(low) : ib->second;
      for (std::size_t h = 0; h < set.hist.size(); ++h)
        set.hist[h][q] = from[h] >= 0 && std::size_t(from[h]) < cols.size()
                             ? cols[from[h]].at(e) : 0.0;
      ++q;
    }
    set.n = q;
  };
  fill(m.pp, j.at("pp"), false);
  fill(m.pw, j.at("pw"), true);
  m.rebuild_saved_list(j.value("build", json()));
  m.bind_batches();
}

}  // namespace grainlab
