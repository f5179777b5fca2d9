// DEM engine behaviour: history across rebuilds and reordering, thread-count independence,
// momentum conservation, blow-up diagnostics.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdlib>
#include <functional>
#include <memory>
#include <random>

#include "../../framework/src/engine/boundary_choice.hpp"
#include "engine_fixture.hpp"
#include "grainlab/errors.hpp"
#include "grainlab/simd.hpp"
#include "grainlab/stepper.hpp"

using namespace grainlab;
using namespace grainlab::test;

namespace {

// A compressed random cloud in a closed cube: many sliding contacts with live springs.
// positions and spins by global id (independent of the particles' order in memory)
std::vector<double> state_by_id(const Particles& P) {
  std::vector<double> out(P.size() * 6);
  for (std::size_t a = 0; a < P.size(); ++a) {
    const auto k = static_cast<std::size_t>(P.id[a] - 1) * 6;
    out[k] = P.x[a]; out[k + 1] = P.y[a]; out[k + 2] = P.z[a];
    out[k + 3] = P.wx[a]; out[k + 4] = P.wy[a]; out[k + 5] = P.wz[a];
  }
  return out;
}

struct Scene {
  SimState s;
  Models models;
  std::unique_ptr<DemEngine> engine;
  Scene(EngineOptions opt, int n = 300, bool rolling = true) {
    add_sand(s, 1e8, 0.5);
    random_cloud(s, n, 0.016, 1e-3, 1.0, 42);
    cube_walls(s, 0.016);
    s.dt = 2e-6;
    models = make_models(s, rolling);
    engine = std::make_unique<DemEngine>(s, opt);
    engine->set_contact_models(models.list());
    engine->setup_forces();
  }
  void run(int steps) {
    for (int k = 0; k < steps; ++k) {
      engine->step();
      engine->check_health();
    }
  }
  std::vector<double> by_id() const { return state_by_id(s.particles); }
};

// An engine on `s` with the models attached and the starting forces computed.
std::unique_ptr<DemEngine> started_engine(SimState& s, const Models& m) {
  auto e = std::make_unique<DemEngine>(s, EngineOptions{});
  e->set_contact_models(m.list());
  e->setup_forces();
  return e;
}

}  // namespace

TEST(Engine, ResultsDoNotDependOnThreadCount) {
  // Every reduction has a fixed order (pair loops independent, per-particle gather in pair
  // order, serial wall sums): 1 and 2 threads must agree bit for bit.
  EngineOptions opt;
  omp_set_num_threads(1);
  Scene a(opt);
  a.run(400);
  omp_set_num_threads(2);
  Scene b(opt);
  b.run(400);
  ASSERT_GT(a.engine->stats().contacts, 15u);
  const auto xa = a.by_id(), xb = b.by_id();
  for (std::size_t k = 0; k < xa.size(); ++k) ASSERT_EQ(xa[k], xb[k]) << "entry " << k;
}

TEST(Engine, LargeChunksDoNotDependOnThreadCountEither) {
  // From 16,384 particles on, the force pass works in chunks of 512 (engine_impl.hpp,
  // chunk_for), where most pairs hand their partner the load inside the chunk and the
  // rest go through records and the gather. A compressed jittered lattice of 17,576
  // grains, 150 steps with rebuilds: 1, 2 and 3 threads must agree bit for bit, whichever
  // way the threads hand each other their boundary (boundary_choice.hpp): the shared
  // arrays, or streamed views and mailboxes (thread_views.hpp), where a wrong head, a
  // mailbox entry out of order or a load missed would change the sums; and the measured
  // choice, which switches between the two during the run.
  auto scene = [](int threads) {
    omp_set_num_threads(threads);
    auto sc = std::make_unique<SimState>();
    SimState& s = *sc;
    add_sand(s, 1e8, 0.5);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(0, 1);
    const int m = 26;
    const double h = 2e-3;
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < m; ++j)
        for (int k = 0; k < m; ++k) {
          const double r = 1e-3 * (0.97 + 0.06 * u(rng));  // neighbours overlap up to 3 %
          s.particles.add(1 + (i * m + j) * m + k, (i + 0.5) * h, (j + 0.5) * h, (k + 0.5) * h, r,
                          2670.0, 0, 0.5 * (2 * u(rng) - 1), 0.5 * (2 * u(rng) - 1),
                          0.5 * (2 * u(rng) - 1), 0, 0, 0);
        }
    cube_walls(s, m * h);
    s.dt = 2e-6;
    return sc;
  };
  struct Case { int threads; const char* way; };
  const Case cases[] = {{1, "auto"}, {2, "streamed"}, {3, "streamed"}, {2, "shared"}, {2, "auto"}};
  std::vector<double> end[5];
  for (int run = 0; run < 5; ++run) {
    const int t = cases[run].threads;
    setenv("GRAINLAB_BOUNDARY", cases[run].way, 1);
    auto sc = scene(t);
    SimState& s = *sc;
    auto models = make_models(s, true);
    auto engine = started_engine(s, models);
    for (int k = 0; k < 150; ++k) {
      engine->step();
      engine->check_health();
    }
    EXPECT_EQ(engine->stats().chunk, 512u);
    EXPECT_GT(engine->stats().contacts, 10000u);
    EXPECT_GT(engine->stats().rebuilds, 1);
    const std::string way = cases[run].way;
    const auto views = engine->stats().boundary_views;  // passes through the views, of 151
    if (t == 1 || way == "shared") EXPECT_EQ(views, 0) << t << " threads, " << way;
    if (way == "streamed") EXPECT_GT(views, 140) << t << " threads";
    if (way == "auto" && t == 2) {  // its trials: both ways, kTrial passes each at least
      EXPECT_GE(views, detail::BoundaryChoice::kTrial);
      EXPECT_LE(views, 151 - detail::BoundaryChoice::kTrial);
    }
    end[run] = state_by_id(s.particles);
  }
  unsetenv("GRAINLAB_BOUNDARY");
  for (int run = 1; run < 5; ++run)
    for (std::size_t k = 0; k < end[0].size(); ++k)
      ASSERT_EQ(end[0][k], end[run][k]) << "entry " << k << ", " << cases[run].threads << " threads, "
                                        << cases[run].way;
}

TEST(Engine, AnIdOutsideTheListsRangeIsNamedWhateverTheThreads) {
  // The rebuild checks ids (its pairs' roles go by id, in 32 bits) on each thread's range;
  // the message names the first bad particle in index order, as a serial check would.
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    SimState s;
    add_sand(s, 1e8, 0.5);
    random_cloud(s, 300, 0.016, 1e-3, 1.0, 42);
    cube_walls(s, 0.016);
    s.dt = 2e-6;
    s.particles.id[120] = std::int64_t(1) << 32;
    s.particles.id[250] = -3;
    auto models = make_models(s, false);
    try {
      started_engine(s, models);
      ADD_FAILURE() << "no error, " << threads << " threads";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("particle id 4294967296 outside [0, 2^32)"), std::string::npos)
          << e.what() << ", " << threads << " threads";
    }
  }
}

TEST(Engine, ResultsDoNotDependOnTheVectorLevel) {
  // The contact kernels and the neighbour search's inner loop run at the CPU's widest
  // vector level (grainlab/simd.hpp), each lane doing the scalar operations, no FMA: a
  // whole run at the baseline level (SSE2) and one at the widest must agree bit for bit,
  // walls, rolling and rebuilds included (a search that listed other partners, or the
  // same in another order, would change the sums).
  const SimdLevel best = simd_level_supported();
  if (best == SimdLevel::baseline) GTEST_SKIP() << "this CPU has no AVX2: one level only";
  omp_set_num_threads(1);
  setenv("GRAINLAB_SIMD", "baseline", 1);
  Scene a(EngineOptions{});
  unsetenv("GRAINLAB_SIMD");
  a.run(400);
  Scene b(EngineOptions{});  // the widest level
  b.run(400);
  ASSERT_GT(a.engine->stats().contacts, 15u);
  ASSERT_GT(a.engine->stats().rebuilds, 1);
  EXPECT_EQ(a.engine->stats().contacts, b.engine->stats().contacts);
  EXPECT_EQ(a.engine->stats().pairs, b.engine->stats().pairs);
  const auto xa = a.by_id(), xb = b.by_id();
  for (std::size_t k = 0; k < xa.size(); ++k) ASSERT_EQ(xa[k], xb[k]) << "entry " << k << ", " << simd_name(best);
}

TEST(Engine, TheKickInTheForcePassGivesTheSameBits) {
  // With no post_force action the Stepper kicks each chunk inside the force pass
  // (compute_forces_and_kick); an empty post_force action makes it take the separate
  // passes. Same arithmetic, same order: the trajectories agree bit for bit, on one thread
  // and on two.
  const int before = omp_get_max_threads();
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    Scene a(EngineOptions{}), b(EngineOptions{});
    Stepper fused(*a.engine, a.s), separate(*b.engine, b.s);
    int calls = 0;
    separate.add(Phase::post_force, [&](SimState&) { ++calls; });
    for (int k = 0; k < 400; ++k) {
      fused.step();
      separate.step();
    }
    EXPECT_EQ(calls, 400);
    ASSERT_GT(a.engine->stats().contacts, 15u);
    const auto xa = a.by_id(), xb = b.by_id();
    for (std::size_t k = 0; k < xa.size(); ++k) ASSERT_EQ(xa[k], xb[k]) << "entry " << k << ", " << threads << " threads";
    // and the kick did happen: the particles moved
    double moved = 0;
    for (std::size_t a0 = 0; a0 < a.s.particles.size(); ++a0) moved = std::max(moved, std::abs(a.s.particles.vz[a0]));
    EXPECT_GT(moved, 0.0);
  }
  omp_set_num_threads(before);
}

TEST(Engine, AKickAndDriftDeferredToTheForcePassGiveTheSameBits) {
  // A Stepper told that nothing changes the particles between its steps (the scheduler's)
  // leaves each step's first half kick and drift to the force pass, and makes the
  // neighbour check from a bound on the displacements; near the check's limit it kicks
  // and drifts first, as a Stepper without the promise always does (engine_impl.hpp,
  // drift_deferred). Trajectories and rebuilds must agree bit for bit, on one thread and
  // on two: 600 steps of the falling cloud rebuild several times, so both ways of the
  // check are taken.
  const int before = omp_get_max_threads();
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    Scene a(EngineOptions{}), b(EngineOptions{});
    Stepper deferring(*a.engine, a.s, true), plain(*b.engine, b.s);
    const int steps = 600;
    for (int k = 0; k < steps; ++k) {
      deferring.step();
      plain.step();
    }
    const EngineStats &sa = a.engine->stats(), &sb = b.engine->stats();
    EXPECT_EQ(sa.rebuilds, sb.rebuilds);
    EXPECT_GE(sb.rebuilds, 4);
    EXPECT_EQ(sb.deferred_drifts, 0);
    // the first step has no bound yet, and a step near a rebuild drifts first
    EXPECT_GT(sa.deferred_drifts, steps / 2);
    EXPECT_LT(sa.deferred_drifts, steps - 1);
    const auto xa = a.by_id(), xb = b.by_id();
    for (std::size_t k = 0; k < xa.size(); ++k) ASSERT_EQ(xa[k], xb[k]) << "entry " << k << ", " << threads << " threads";
  }
  omp_set_num_threads(before);
}

TEST(Engine, AnActionBetweenThePassesKeepsTheKickAndDriftApart) {
  // The deferral needs the particles untouched from one force pass to the next but for the
  // neighbour check: an action that may change them after the kick, or any action before
  // the forces (it would read them undrifted), keeps the kick and drift a pass of their
  // own. An action that says it only reads them (the scheduler's sinks) does not.
  auto deferred = [](Phase p, bool changes) {
    Scene a(EngineOptions{});
    Stepper st(*a.engine, a.s, true);
    st.add(p, [](SimState&) {}, changes);
    for (int k = 0; k < 40; ++k) st.step();
    return a.engine->stats().deferred_drifts;
  };
  EXPECT_EQ(deferred(Phase::end_of_step, true), 0);
  EXPECT_EQ(deferred(Phase::final_integrate, true), 0);
  EXPECT_EQ(deferred(Phase::pre_force, false), 0);
  EXPECT_EQ(deferred(Phase::post_integrate, false), 0);
  EXPECT_GT(deferred(Phase::end_of_step, false), 30);
}

TEST(Engine, TheKickSumsTheKineticEnergyAPassWould) {
  // The fused pass sums each chunk's kinetic energy as it kicks it, and the chunks in
  // order: the scheduler's metric takes that sum instead of a pass of its own, so it must
  // be kinetic_energy()'s bits exactly, at every step, on one thread and on two (a
  // different grouping of the same terms differs in the last bits: 300 particles make
  // five chunks). Without a fused kick this step it is kinetic_energy() itself.
  const int before = omp_get_max_threads();
  std::vector<double> series[2];
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    Scene a(EngineOptions{});
    EXPECT_EQ(a.engine->kinetic_energy_after_kick(), a.engine->kinetic_energy());  // setup: no kick
    Stepper fused(*a.engine, a.s);
    for (int k = 0; k < 300; ++k) {
      fused.step();
      const double kicked = a.engine->kinetic_energy_after_kick(), pass = a.engine->kinetic_energy();
      ASSERT_EQ(kicked, pass) << "step " << k << ", " << threads << " threads";
      series[threads - 1].push_back(kicked);
    }
    ASSERT_GT(a.engine->stats().contacts, 15u);
    ASSERT_GT(series[threads - 1].back(), 0.0);
    // the separate passes (a post_force action): no energy from the kick, the pass's value
    Stepper separate(*a.engine, a.s);
    separate.add(Phase::post_force, [](SimState&) {});
    separate.step();
    a.s.particles.vx[0] += 1.0;  // after the kick: only a pass sees it
    EXPECT_EQ(a.engine->kinetic_energy_after_kick(), a.engine->kinetic_energy());
  }
  EXPECT_EQ(series[0], series[1]);
  omp_set_num_threads(before);
}

TEST(Engine, HistorySurvivesRebuildAndReorder) {
  // Run A rebuilds only when the skin requires it and never sorts; run B rebuilds and
  // re-sorts the particles every step. If a tangential or rolling spring were lost at a
  // rebuild, B's trajectory would leave A's at the first rebuild by far more than
  // round-off (the springs carry forces of order mu F_n). Only the summation order
  // differs, so after 300 steps they agree to ~1e-12 relative; we allow 1e-9 of the box.
  EngineOptions oa; oa.sort_every = 0;
  EngineOptions ob; ob.sort_every = 1;
  Scene a(oa), b(ob);
  for (int k = 0; k < 300; ++k) {
    a.engine->step();
    b.engine->force_rebuild();
    b.engine->step();
  }
  EXPECT_GT(b.engine->stats().sorts, 250);
  const auto xa = a.by_id(), xb = b.by_id();
  double worst = 0;
  for (std::size_t k = 0; k < xa.size(); k += 6)
    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(xa[k + c] - xb[k + c]));
  EXPECT_LT(worst, 0.016 * 1e-9);

  // Control: clearing the history at each rebuild must make a visible difference, or the
  // test above could not fail.
  Scene c(oa);
  for (int k = 0; k < 300; ++k) {
    c.engine->step();
    for (auto& col : c.s.pp.history) std::fill(col.begin(), col.end(), 0.0);
  }
  const auto xc = c.by_id();
  double diff = 0;
  for (std::size_t k = 0; k < xa.size(); k += 6)
    for (int q = 0; q < 3; ++q) diff = std::max(diff, std::abs(xa[k + q] - xc[k + q]));
  EXPECT_GT(diff, 1e3 * worst + 1e-12);
}

TEST(Engine, PairForcesConserveMomentum) {
  // No walls, no gravity: particle-particle forces are equal and opposite, so total
  // momentum stays at its initial value to round-off (relative 1e-12 of sum |p|).
  SimState s;
  add_sand(s, 1e8, 0.5);
  random_cloud(s, 200, 0.016, 1e-3, 1.0, 7);
  s.dt = 2e-6;
  auto m = make_models(s, true);
  auto engine = started_engine(s, m);
  DemEngine& e = *engine;
  auto momentum = [&] {
    std::array<double, 4> p{0, 0, 0, 0};
    for (std::size_t a = 0; a < s.particles.size(); ++a) {
      p[0] += s.particles.mass[a] * s.particles.vx[a];
      p[1] += s.particles.mass[a] * s.particles.vy[a];
      p[2] += s.particles.mass[a] * s.particles.vz[a];
      p[3] += s.particles.mass[a] * std::abs(s.particles.vx[a]) + s.particles.mass[a] * std::abs(s.particles.vy[a]);
    }
    return p;
  };
  const auto p0 = momentum();
  std::size_t max_contacts = 0;
  for (int k = 0; k < 600; ++k) {
    e.step();
    max_contacts = std::max(max_contacts, e.stats().contacts);
  }
  ASSERT_GT(max_contacts, 5u);
  const auto p1 = momentum();
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(p1[c], p0[c], 1e-12 * p0[3]);
  // the sum of all contact forces is zero at every step
  double fx = 0, fy = 0, fz = 0, fabs = 0;
  for (std::size_t a = 0; a < s.particles.size(); ++a) {
    fx += s.particles.fx[a]; fy += s.particles.fy[a]; fz += s.particles.fz[a];
    fabs += std::abs(s.particles.fx[a]) + std::abs(s.particles.fy[a]) + std::abs(s.particles.fz[a]);
  }
  EXPECT_NEAR(fx, 0, 1e-12 * fabs + 1e-300);
  EXPECT_NEAR(fy, 0, 1e-12 * fabs + 1e-300);
  EXPECT_NEAR(fz, 0, 1e-12 * fabs + 1e-300);
}

TEST(Engine, OverlapExplosionStopsWithDiagnostic) {
  // Two spheres thrown at each other at 50 m/s with a soft material: the overlap passes
  // 10 % of the radius and the run must stop naming the particle and the step.
  SimState s;
  add_sand(s, 1e5, 0.5);
  s.particles.add(1, 0.0, 0, 0, 1e-3, 2670, 0, 25, 0, 0);
  s.particles.add(2, 2.2e-3, 0, 0, 1e-3, 2670, 0, -25, 0, 0);
  s.dt = 1e-6;
  auto m = make_models(s, false);
  auto engine = started_engine(s, m);
  DemEngine& e = *engine;
  try {
    for (int k = 0; k < 200; ++k) {
      e.step();
      e.check_health();
    }
    FAIL() << "no error raised";
  } catch (const RunError& err) {
    const std::string msg = err.what();
    EXPECT_NE(msg.find("overlap explosion"), std::string::npos) << msg;
    EXPECT_NE(msg.find("particle id"), std::string::npos) << msg;
    EXPECT_NE(msg.find("step"), std::string::npos) << msg;
  }
}

TEST(Engine, NonFiniteStateStopsWithDiagnostic) {
  SimState s;
  add_sand(s);
  s.particles.add(1, 0.0, 0, 0, 1e-3, 2670, 0);
  s.particles.vx[0] = std::nan("");
  s.dt = 1e-6;
  auto m = make_models(s, false);
  auto engine = started_engine(s, m);
  DemEngine& e = *engine;
  EXPECT_THROW(e.check_health(), RunError);
  EXPECT_THROW(e.step(), RunError);  // the step order ends with the health check
}

TEST(Engine, ParticleLeavingTheDomainIsNamedWithItsWall) {
  // A particle 10 radii beyond the upper z wall (margin: 4 x the largest radius).
  SimState s;
  add_sand(s);
  cube_walls(s, 0.01);
  s.particles.add(1, 0.005, 0.005, 0.005, 5e-4, 2670, 0);
  s.particles.add(2, 0.005, 0.005, 0.015, 5e-4, 2670, 0);
  s.dt = 1e-6;
  auto m = make_models(s, false);
  auto engine = started_engine(s, m);
  DemEngine& e = *engine;
  auto expect_named = [](const std::function<void()>& act, const char* what) {
    try {
      act();
      ADD_FAILURE() << "no error raised by " << what;
    } catch (const RunError& err) {
      const std::string msg = err.what();
      EXPECT_NE(msg.find("left the domain through wall 'z_hi'"), std::string::npos) << what << ": " << msg;
      EXPECT_NE(msg.find("particle id 2"), std::string::npos) << what << ": " << msg;
    }
  };
  expect_named([&] { e.check_health(); }, "check_health");
  // a step with no components runs the tests inside the force pass (Stepper): the same verdict
  expect_named([&] { e.step(); }, "the step's own scan");
}
