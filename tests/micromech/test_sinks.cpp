// The four sinks end to end: a SimState with contact batches built by hand (a loaded cubic
// lattice in a cuboid cell, plus non-touching candidate pairs that must be ignored), the
// plugins loaded from their shared libraries, records in an in-memory Recorder.
#include <gtest/gtest.h>

#include <numbers>

#include "grainlab/component.hpp"
#include "grainlab/errors.hpp"
#include "grainlab/micromech/sphere_bins.hpp"
#include "grainlab/registry.hpp"
#include "lattice.hpp"
#include "memory_recorder.hpp"

using namespace grainlab;

namespace {

// Owns the arrays the batches' spans point into.
struct Scene {
  synth::Lattice L;
  SimState s;
  std::vector<std::uint32_t> pi, pj, wi, wj;
  std::vector<std::uint16_t> ppt, wpt;
  std::vector<double> p[8], w[8];  // nx ny nz overlap fn ftx fty ftz

  Scene() {
    const int n = L.n;
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b)
        for (int c = 0; c < n; ++c)
          s.particles.add(L.id(a, b, c), L.centre(a), L.centre(b), L.centre(c), L.r, 2650, 0);
    // Six walls: lower (normal +axis, offset = face) and upper (normal -axis, offset = -face).
    const double hi = L.length();
    const char* names[3][2] = {{"x_lo", "x_hi"}, {"y_lo", "y_hi"}, {"z_lo", "z_hi"}};
    for (int axis = 0; axis < 3; ++axis)
      for (int side = 0; side < 2; ++side) {
        Wall wall;
        wall.name = names[axis][side];
        wall.n = {0, 0, 0};
        wall.n[axis] = side ? -1 : 1;
        wall.offset = side ? -hi : 0.0;
        s.walls.cell.index[axis][side] = int(s.walls.list.size());
        s.walls.list.push_back(wall);
      }
    s.walls.cell.present = true;

    auto pair = [&](int i, int j, const double nv[3], double overlap, double fn) {
      pi.push_back(i); pj.push_back(j); ppt.push_back(0);
      const double v[8] = {nv[0], nv[1], nv[2], overlap, fn, 0, 0, 0};
      for (int k = 0; k < 8; ++k) p[k].push_back(v[k]);
    };
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b)
        for (int c = 0; c < n; ++c) {
          const int idx[3] = {a, b, c};
          for (int axis = 0; axis < 3; ++axis) {
            if (idx[axis] + 1 >= n) continue;
            int up[3] = {a, b, c};
            up[axis] += 1;
            double nv[3] = {0, 0, 0};
            nv[axis] = 1;  // from j (lower) to i (upper)
            pair(L.id(up[0], up[1], up[2]), L.id(a, b, c), nv, L.overlap, L.F[axis]);
          }
          // A diagonal candidate pair: in the neighbour list, not touching, must not count.
          if (a + 1 < n && b + 1 < n) {
            const double nv[3] = {std::sqrt(0.5), std::sqrt(0.5), 0};
            pair(L.id(a + 1, b + 1, c), L.id(a, b, c), nv, -0.4 * L.r, 123.0);
          }
          for (int axis = 0; axis < 3; ++axis)
            for (int side = 0; side < 2; ++side)
              if (idx[axis] == (side ? n - 1 : 0)) {
                wi.push_back(L.id(a, b, c));
                wj.push_back(s.walls.cell.index[axis][side]);
                wpt.push_back(0);
                const auto& nn = s.walls.list[wj.back()].n;
                const double v[8] = {nn[0], nn[1], nn[2], L.wall_overlap, L.F[axis], 0, 0, 0};
                for (int k = 0; k < 8; ++k) w[k].push_back(v[k]);
              }
        }
    bind(s.pp, false, pi, pj, ppt, p);
    bind(s.pw, true, wi, wj, wpt, w);
    s.time = 0.5;
    s.stage = "shear";
    s.metrics["axial_strain"] = 0.01;
    s.metrics["q"] = 1000.0;
  }

  void bind(ContactBatch& b, bool wall, std::vector<std::uint32_t>& i,
            std::vector<std::uint32_t>& j, std::vector<std::uint16_t>& t, std::vector<double> (&a)[8]) {
    b.wall = wall;
    b.n = i.size();
    b.particles = &s.particles;
    b.i = i; b.j = j; b.pair_type = t;
    b.nx = a[0]; b.ny = a[1]; b.nz = a[2]; b.overlap = a[3];
    b.fn = a[4]; b.ftx = a[5]; b.fty = a[6]; b.ftz = a[7];
  }
};

const Registry& registry() {
  static Registry reg = [] {
    Registry r;
    for (const char* name : {"fabric_anisotropy", "sff", "strong_weak_fabric",
                             "orientation_histograms"})
      r.load_library(std::string(GRAINLAB_TEST_PLUGIN_DIR) + "/libgrainlab_sink_" + name + ".so");
    return r;
  }();
  return reg;
}

// Validated params, a Setup, and the component as a Sink.
struct Made {
  std::unique_ptr<Component> obj;
  Sink* sink = nullptr;
};
Made make(const std::string& name, SimState& s, json params = json::object()) {
  const LoadedPlugin& lp = registry().get(name);
  std::vector<std::string> errors;
  validate_and_fill(lp.info.params, params, "/components/0/params", errors);
  if (!errors.empty()) throw InputError(errors);
  Made m;
  m.obj = registry().create(name);
  Setup setup;
  setup.id = "c0";
  setup.pointer = "/components/0";
  setup.params = Params(params, "/components/0/params");
  setup.state = &s;
  setup.use = [](const std::string&) -> Component* { return nullptr; };
  setup.log = [](const std::string&) {};
  m.obj->setup(setup);
  m.sink = dynamic_cast<Sink*>(m.obj.get());
  if (!m.sink) throw std::logic_error(name + " is not a sink");
  return m;
}

}  // namespace

TEST(MicromechSinks, SffRecordsTheExactLoveWeberStressAndEq40) {
  Scene sc;
  synth::MemoryRecorder rec;
  Made m = make("sink/sff", sc.s);
  m.sink->observe(sc.s, rec);
  ASSERT_EQ(rec.rows("sff").size(), 1u);
  const synth::Lattice& L = sc.L;
  const double sx = L.exact_stress(0), sy = L.exact_stress(1), sz = L.exact_stress(2);
  auto v = [&](const char* col) { return rec.value("sff", 0, col); };
  EXPECT_NEAR(v("volume"), L.volume(), 1e-12 * L.volume());
  EXPECT_NEAR(v("p_lw"), (sx + sy + sz) / 3, 1e-9 * sz);  // walls included: exact
  EXPECT_NEAR(v("q_lw"), sz - sx, 1e-9 * sz);
  EXPECT_NEAR(v("sin_phi_lw"), (sz - sx) / (sz + sx), 1e-9);
  EXPECT_NEAR(v("axial_strain"), 0.01, 0);
  // The lattice's fabric is isotropic (equal counts per axis) and it carries no tangential
  // force, so Eq. 40 with the direct estimates reduces to m_v l0 F^n = the Love-Weber sum
  // over particle pairs only: (n-1) spacing / L of the boundary value.
  const double frac = (L.n - 1) * L.spacing() / L.length();
  EXPECT_NEAR(v("p_sff_direct"), frac * (sx + sy + sz) / 3, 1e-9 * sz);
  EXPECT_NEAR(v("q_sff_direct"), frac * (sz - sx), 1e-9 * sz);
  EXPECT_NEAR(v("l0"), L.spacing() / 2, 1e-15);
  EXPECT_NEAR(v("m_v"), 2.0 * 3 * L.n * L.n * (L.n - 1) / L.volume(), 1e-9 * v("m_v"));
  EXPECT_TRUE(std::isfinite(v("p_sff")));

  // Without wall contacts Love-Weber is the pair sum: equal to the direct SFF here.
  synth::MemoryRecorder rec2;
  Made m2 = make("sink/sff", sc.s, {{"lw_walls", false}});
  m2.sink->observe(sc.s, rec2);
  EXPECT_NEAR(rec2.value("sff", 0, "p_lw"), v("p_sff_direct"), 1e-9 * sz);
}

TEST(MicromechSinks, SffNeedsAVolumeWithoutACell) {
  Scene sc;
  sc.s.walls.cell.present = false;
  synth::MemoryRecorder rec;
  Made m = make("sink/sff", sc.s);
  try {
    m.sink->observe(sc.s, rec);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/components/0/params/volume"), std::string::npos)
        << e.what();
  }
  Made m2 = make("sink/sff", sc.s, {{"volume", sc.L.volume()}});
  m2.sink->observe(sc.s, rec);
  EXPECT_NEAR(rec.value("sff", 0, "p_lw"),
              (sc.L.exact_stress(0) + sc.L.exact_stress(1) + sc.L.exact_stress(2)) / 3,
              1e-9 * sc.L.exact_stress(2));
}

TEST(MicromechSinks, FabricRecordsIsotropicFabricAndTheNormalForceAnisotropy) {
  Scene sc;
  synth::MemoryRecorder rec;
  Made m = make("sink/fabric_anisotropy", sc.s, {{"polar_axis", "z"}});
  m.sink->observe(sc.s, rec);
  m.sink->observe(sc.s, rec);  // a second row: same columns (checked by the recorder)
  ASSERT_EQ(rec.rows("fabric").size(), 2u);
  auto v = [&](const char* col) { return rec.value("fabric", 0, col); };
  const int n = sc.L.n;
  EXPECT_EQ(v("contacts"), 3.0 * n * n * (n - 1));  // diagonal candidates ignored
  EXPECT_NEAR(v("coordination"), 2.0 * 3 * n * n * (n - 1) / (n * n * n), 1e-12);
  EXPECT_NEAR(v("a_r_d"), 0.0, 1e-12);
  for (const char* k : {"R_1", "R_2", "R_3"}) EXPECT_NEAR(v(k), 1.0 / 3.0, 1e-12);
  // Direct a^n with isotropic weights: a^n = 2.5 (diag(F)/f0 - I), f0 = mean F = 7/3:
  // principal values 2.5 (12/7 - 1), 2.5 (6/7 - 1), 2.5 (3/7 - 1); a_d = (2.5/7) sqrt(63).
  EXPECT_NEAR(v("f0_direct"), 7.0 / 3.0, 1e-12);
  EXPECT_NEAR(v("a_n_direct_1"), 2.5 * 5.0 / 7.0, 1e-12);
  EXPECT_NEAR(v("a_n_direct_3"), -2.5 * 4.0 / 7.0, 1e-12);
  EXPECT_NEAR(v("a_n_d_direct"), 2.5 / 7.0 * std::sqrt(63.0), 1e-12);
  EXPECT_NEAR(v("a_t_d_direct"), 0.0, 1e-15);
  EXPECT_NEAR(v("a_n_direct_zz"), 2.5 * 5.0 / 7.0, 1e-12);
  // The major direction of a^n is z, the minor x.
  EXPECT_NEAR(v("a_n_direct_v1_z"), 1.0, 1e-12);
  EXPECT_NEAR(v("a_n_direct_v3_x"), 1.0, 1e-12);
  // Binned: the lattice's normals are six points, so 642 of 648 bins are empty and
  // filled with the mean; the estimate is finite and the empty bins are counted.
  EXPECT_EQ(v("empty_bins"), 642.0);
  EXPECT_TRUE(std::isfinite(v("a_n_d")));
}

TEST(MicromechSinks, StrongWeakSplitsTheLattice) {
  Scene sc;
  synth::MemoryRecorder rec;
  Made m = make("sink/strong_weak_fabric", sc.s);
  m.sink->observe(sc.s, rec);
  auto v = [&](const char* col) { return rec.value("strong_weak", 0, col); };
  const int n = sc.L.n;
  EXPECT_EQ(v("n_strong"), double(n * n * (n - 1)));  // the z contacts (F = 4 >= 7/3)
  EXPECT_NEAR(v("R_s_1"), 1.0, 1e-12);
  EXPECT_NEAR(v("R_s_v1_z"), 1.0, 1e-12);
  EXPECT_NEAR(v("R_w_1"), 0.5, 1e-12);
  EXPECT_NEAR(v("R_w_3"), 0.0, 1e-12);
  EXPECT_NEAR(v("mean_fn"), 7.0 / 3.0, 1e-12);
}

TEST(MicromechSinks, HistogramsAtStrainsStageEndsAndPeak) {
  Scene sc;
  synth::MemoryRecorder rec;
  Made m = make("sink/orientation_histograms", sc.s,
                {{"at_strains", {0.005, 0.02}}, {"polar_axis", "z"}});
  m.sink->observe(sc.s, rec);  // strain 0.01: passes 0.005 only; q = 1000 is the best so far
  const std::string g = "/histograms/strain_0.005";
  ASSERT_TRUE(rec.has_array(g + "/normals"));
  EXPECT_FALSE(rec.has_array("/histograms/strain_0.02"));
  const auto& E = rec.array(g + "/normals");
  ASSERT_EQ(E.shape, (std::vector<std::size_t>{18, 36}));
  micromech::SphereBins bins(2);
  double total = 0, occupied = 0;
  for (std::size_t k = 0; k < E.data.size(); ++k) {
    total += E.data[k] * bins.solid_angle(k);
    occupied += E.data[k] > 0;
  }
  EXPECT_NEAR(total, 1.0, 1e-12);
  EXPECT_EQ(occupied, 6.0);  // +-x, +-y, +-z
  // The z contacts fall in the first polar row (n = +z) and the last (n = -z).
  const auto& fn = rec.array(g + "/mean_fn");
  const std::size_t top = bins.index(0, 0, 1), bottom = bins.index(0, 0, -1);
  EXPECT_NEAR(fn.data[top], 4.0, 1e-12);
  EXPECT_NEAR(fn.data[bottom], 4.0, 1e-12);
  EXPECT_TRUE(std::isnan(fn.data[bins.index(std::sqrt(0.5), 0.5, 0.5)]));  // empty bin
  EXPECT_NEAR(rec.num_attr(g, "axial_strain"), 0.01, 0);
  EXPECT_EQ(rec.str_attr(g, "polar_axis"), "z");

  // The peak is written once q has fallen 2 % below its maximum, with the peak's state.
  EXPECT_FALSE(rec.has_array("/histograms/peak/normals"));
  sc.s.metrics["q"] = 1200.0;
  sc.s.metrics["axial_strain"] = 0.015;
  m.sink->observe(sc.s, rec);
  EXPECT_FALSE(rec.has_array("/histograms/peak/normals"));
  sc.s.metrics["q"] = 1190.0;  // within 2 %: not yet
  sc.s.metrics["axial_strain"] = 0.018;
  m.sink->observe(sc.s, rec);
  EXPECT_FALSE(rec.has_array("/histograms/peak/normals"));
  sc.s.metrics["q"] = 1100.0;
  sc.s.metrics["axial_strain"] = 0.03;  // also passes 0.02
  m.sink->observe(sc.s, rec);
  ASSERT_TRUE(rec.has_array("/histograms/peak/normals"));
  EXPECT_NEAR(rec.num_attr("/histograms/peak", "axial_strain"), 0.015, 0);
  EXPECT_NEAR(rec.num_attr("/histograms/peak", "q"), 1200.0, 0);
  EXPECT_NEAR(rec.num_attr("/histograms/strain_0.02", "axial_strain"), 0.03, 0);

  // Stage end: written from stage_end through the run's recorder.
  const std::size_t before = rec.array_writes();
  m.sink->stage_end(sc.s);
  EXPECT_TRUE(rec.has_array("/histograms/shear_end/mean_ft"));
  EXPECT_EQ(rec.array_writes(), before + 3);  // the peak is not written twice
  EXPECT_EQ(rec.str_attr("/histograms/shear_end", "stage"), "shear");

  // Checkpoint: the restored sink does not record a strain it already passed.
  const json saved = m.obj->save();
  Made m2 = make("sink/orientation_histograms", sc.s, {{"at_strains", {0.005, 0.02}}});
  m2.obj->load(saved);
  synth::MemoryRecorder rec2;
  m2.sink->observe(sc.s, rec2);
  EXPECT_FALSE(rec2.has_array("/histograms/strain_0.005/normals"));
}
