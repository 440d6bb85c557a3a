// SPDX-License-Identifier: MIT
// Motorcycle tracing: forced complexes of synthetic inputs (mc.md §9.3 (22)), invariants after
// tracing, determinism, integer-grid maps without splits (and a valid MC on them), and real
// datasets traced from scratch.
#include <gtest/gtest.h>

#include <map>
#include <random>

#include "core/predicates.h"
#include "fixtures.h"
#include "mc/mc.h"
#include "support/test_support.h"
#include "trace/blocks.h"
#include "trace/refine_mesh.h"
#include "trace/trace.h"

namespace hexquant {
namespace {

// Exact parametric length of an axis-aligned edge in the chart of tet t.
Rational edge_length(const ParamMesh& pm, int t, int a, int b) {
  const Vec3Q d = pm.param_of(t, b) - pm.param_of(t, a);
  Rational l = 0;
  for (int c = 0; c < 3; ++c) l += sgn(d[c]) < 0 ? Rational(-d[c]) : d[c];
  return l;
}

// Number of refinement vertices on singular edges checked by check_singular_invariants.
int g_pierced_checked = 0;

// Invariants of mc.md §4.6 that validate_trace does not cover: singular edges stay singular with
// the same total exact length, and (before reduction) the walls at a singular edge are exactly
// its axis half-planes: q wall faces at an interior edge of q quarter turns, q - 1 interior wall
// faces at a boundary edge of q >= 3 quarter turns, none at a convex crease. A wall never passes
// a singular edge in its plane; it can only meet it orthogonally at a vertex.
void check_singular_invariants(const ParamMesh& input, const TraceResult& res, bool reduced,
                               bool keep_singular) {
  const ParamAnalysis in = analyze(input);
  const ParamAnalysis out = analyze(res.mesh);
  std::map<int, Rational> len_in, len_out;
  for (int e : in.singular_edges) {
    const auto& ev = input.mesh.edge_vertices(e);
    len_in[in.edges[e].quarter_turns] += edge_length(input, input.mesh.edge_tets(e)[0], ev[0], ev[1]);
  }
  const TetMesh& m = res.mesh.mesh;
  for (int e : out.singular_edges) {
    const auto& ev = m.edge_vertices(e);
    const EdgeInfo& info = out.edges[e];
    EXPECT_GE(info.axis, 0) << "refined singular edge " << e << " is not axis-aligned";
    len_out[info.quarter_turns] += edge_length(res.mesh, m.edge_tets(e)[0], ev[0], ev[1]);
    int walls = 0;
    for (int f : m.edge_faces(e)) walls += res.mesh.wall_face[f] && !m.is_boundary_face(f);
    const int q = info.quarter_turns;
    const int expected = info.boundary ? (q >= 3 ? q - 1 : 0) : q;
    if (reduced && !keep_singular) {
      EXPECT_LE(walls, expected) << "edge " << e;
    } else {
      EXPECT_EQ(walls, expected) << "walls at singular edge " << e << " (" << q << " quarter turns)";
    }
  }
  // A wall meets a singular edge only orthogonally: a vertex that refinement put on a singular
  // edge lies on a wall face whose normal is the edge's axis (the axis is the same in every
  // frame reached around the vertex, because the holonomy rotates about it).
  if (!reduced) {
    for (int e : out.singular_edges) {
      const auto& ev = m.edge_vertices(e);
      const int t0 = m.edge_tets(e)[0];
      const Vec3Q d = res.mesh.param_of(t0, ev[1]) - res.mesh.param_of(t0, ev[0]);
      int axis = 0;
      while (sgn(d[axis]) == 0) ++axis;
      for (int v : ev) {
        if (res.input_vertex[v] >= 0) continue;
        std::map<int, Rotation> frame{{t0, Rotation::identity()}};  // t0 chart -> tet chart
        std::vector<int> todo{t0};
        bool pierced = false;
        while (!todo.empty() && !pierced) {
          const int t = todo.back();
          todo.pop_back();
          for (int i = 0; i < 4; ++i) {
            if (m.tet(t)[i] == v) continue;
            const int h = m.tet_halfface(t, i);
            if (res.mesh.wall_face[h >> 1]) {
              const int nd = trace::normal_dir(res.mesh, t, i);
              if (nd >= 0 && (trace::rotate_dir(frame[t].inverse(), nd) >> 1) == axis) pierced = true;
            }
            const int y = m.halfface_tet(h ^ 1);
            if (y < 0 || frame.count(y)) continue;
            frame[y] = out.rotation(h) * frame[t];
            todo.push_back(y);
          }
        }
        ++g_pierced_checked;
        EXPECT_TRUE(pierced) << "new vertex " << v << " on singular edge " << e << " is not on an orthogonal wall";
      }
    }
  }
  EXPECT_EQ(len_in.size(), len_out.size());
  for (const auto& [q, l] : len_in) EXPECT_EQ(l, len_out[q]) << "singular length, " << q << " quarter turns";
}

TraceResult run(const ParamMesh& pm, TraceOptions o = {}) {
  auto r = trace_motorcycle_complex(pm, o);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
  if (!r.ok()) return {};
  auto ok = validate_trace(pm, *r, !o.split_self_adjacent);
  EXPECT_TRUE(ok.ok()) << (ok.ok() ? "" : ok.error().message);
  check_singular_invariants(pm, *r, o.reduce, o.keep_singular_walls);
  // mc.md §9.3 (31), (32): nothing removable is left, and the block count never grows.
  EXPECT_EQ(r->stats.removable_left, 0);
  EXPECT_LE(r->stats.after_reduction.blocks, r->stats.before_reduction.blocks);
  if (!o.reduce) {
    EXPECT_EQ(r->stats.after_reduction.blocks, r->stats.before_reduction.blocks);
  }
  return std::move(r).value();
}

TraceOptions no_reduce() {
  TraceOptions o;
  o.reduce = false;
  return o;
}

void expect_counts(const ComplexCounts& c, int blocks, int patches, int arcs, int nodes) {
  EXPECT_EQ(c.blocks, blocks);
  EXPECT_EQ(c.patches, patches);
  EXPECT_EQ(c.arcs, arcs);
  EXPECT_EQ(c.nodes, nodes);
}

// --- refinement primitives -------------------------------------------------------------------

TEST(RefineMesh, RandomSplitsKeepExactInvariants) {
  ParamMesh pm = test::cube(2);
  test::scramble(pm, 7);
  const ParamAnalysis pa = analyze(pm);
  trace::RefineMesh rm(pm, pa);
  const std::vector<Rational> before = rm.volume6_per_origin(pm.mesh.n_tets());
  std::mt19937 rng(3);
  auto rnd = [&](int lo, int hi) { return lo + static_cast<int>(rng() % static_cast<unsigned>(hi - lo + 1)); };
  for (int step = 0; step < 300; ++step) {
    int t;
    do t = rnd(0, rm.n_tets() - 1);
    while (!rm.alive(t));
    const int kind = step % 3;
    if (kind == 0) {
      const int e = rnd(0, 5);
      rm.split_edge(t, rm.tet(t)[kTetEdge[e][0]], rm.tet(t)[kTetEdge[e][1]], Rational(rnd(1, 6), 7));
    } else if (kind == 1) {
      std::array<Rational, 3> w{Rational(1, 3), Rational(1, 4), Rational(5, 12)};
      rm.split_face(t, rnd(0, 3), w);
    } else {
      std::array<Rational, 4> w{Rational(1, 4), Rational(1, 8), Rational(1, 2), Rational(1, 8)};
      rm.split_tet(t, w);
    }
  }
  EXPECT_EQ(rm.volume6_per_origin(pm.mesh.n_tets()), before);
  for (int t = 0; t < rm.n_tets(); ++t) {
    if (!rm.alive(t)) {
      std::vector<int> kids;
      rm.leaves(t, kids);
      EXPECT_FALSE(kids.empty());
      continue;
    }
    EXPECT_EQ(orient3d(rm.param(t, 0), rm.param(t, 1), rm.param(t, 2), rm.param(t, 3)), Sign::Positive);
    for (int i = 0; i < 4; ++i) {
      const int nb = rm.adj(t, i);
      if (nb < 0) continue;
      ASSERT_TRUE(rm.alive(nb));
      const int j = rm.twin_local(t, i);
      EXPECT_EQ(rm.adj(nb, j), t);
      // The transition maps the shared corners exactly.
      for (int k = 0; k < 4; ++k) {
        if (k == i) continue;
        const int v = rm.tet(t)[k];
        const int l = rm.local(nb, v);
        ASSERT_GE(l, 0);
        EXPECT_EQ(rm.transition(t, i).apply(rm.param(t, k)), rm.param(nb, l));
      }
    }
  }
  auto snap = trace::make_snapshot(rm, pm);
  ASSERT_TRUE(snap.ok()) << snap.error().message;
  trace::restore_charts(rm, *snap);
  EXPECT_EQ(rm.volume6_per_origin(pm.mesh.n_tets()), before);
  EXPECT_TRUE(analyze(snap->pm).seamless());
  EXPECT_EQ(snap->pm.mesh.n_tets(), rm.n_alive_tets());
}

// --- forced complexes (mc.md §9.3 (22)) --------------------------------------------------------

TEST(Trace, CubeIsOneBlock) {
  for (int n : {1, 2}) {
    const TraceResult r = run(test::cube(n), no_reduce());
    expect_counts(r.stats.before_reduction, 1, 6, 12, 8);
    EXPECT_EQ(r.stats.interior_walls, 0);
    EXPECT_EQ(r.stats.tets, r.stats.tets_in);
  }
}

TEST(Trace, LPrism) {
  for (int n : {1, 3}) {
    const ParamMesh pm = test::l_prism(n);
    const TraceResult r = run(pm, no_reduce());
    expect_counts(r.stats.before_reduction, 3, 16, 28, 16);
    TraceOptions keep;
    keep.keep_singular_walls = true;
    EXPECT_EQ(run(pm, keep).stats.after_reduction.blocks, 3);
    EXPECT_EQ(run(pm).stats.after_reduction.blocks, 2);
  }
}

TEST(Trace, PerturbedLPrismNeedsSplits) {
  // Interior vertices moved off the wall planes: the walls u = 1 and v = 1 cut through tets.
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    ParamMesh pm = test::l_prism(3, seed);
    ASSERT_EQ(analyze(pm).inverted_tets, 0);
    const TraceResult r = run(pm, no_reduce());
    EXPECT_GT(r.stats.edge_splits, 0);
    EXPECT_GT(r.stats.tets, r.stats.tets_in);
    expect_counts(r.stats.before_reduction, 3, 16, 28, 16);
    EXPECT_EQ(run(pm).stats.after_reduction.blocks, 2);
    test::scramble(pm, seed);
    const TraceResult s = run(pm, no_reduce());
    expect_counts(s.stats.before_reduction, 3, 16, 28, 16);
    EXPECT_EQ(s.stats.tets, r.stats.tets);  // the walls do not depend on the charts' frames
  }
}

TEST(Trace, UPrismHasFiveBlocks) {
  const TraceResult r = run(test::u_prism(2), no_reduce());
  EXPECT_EQ(r.stats.before_reduction.blocks, 5);
  const TraceResult p = run(test::grid_prism({{0, 0}, {1, 0}, {2, 0}, {0, 1}, {2, 1}}, 2, 5), no_reduce());
  EXPECT_EQ(p.stats.before_reduction.blocks, 5);
  EXPECT_GT(p.stats.edge_splits, 0);
}

TEST(Trace, Valence3Prism) {
  const ParamMesh pm = test::sector_prism(3, 2);
  const TraceResult r = run(pm, no_reduce());
  expect_counts(r.stats.before_reduction, 3, 15, 25, 14);
  TraceOptions keep;
  keep.keep_singular_walls = true;
  EXPECT_EQ(run(pm, keep).stats.after_reduction.blocks, 3);
}

TEST(Trace, Valence5Prism) {
  const ParamMesh pm = test::sector_prism(5, 2);
  const TraceResult r = run(pm, no_reduce());
  expect_counts(r.stats.before_reduction, 5, 25, 41, 22);
  TraceOptions keep;
  keep.keep_singular_walls = true;
  EXPECT_EQ(run(pm, keep).stats.after_reduction.blocks, 5);
}

TEST(Trace, RingTorusIsSplit) {
  const ParamMesh pm = test::ring(4, 2);
  const TraceResult r = run(pm, no_reduce());
  EXPECT_EQ(r.stats.toroidal_found, 1);
  EXPECT_EQ(r.stats.torus_splits, 1);
  EXPECT_EQ(r.stats.before_reduction.blocks, 1);
  EXPECT_EQ(r.stats.before_reduction.self_adjacent_blocks, 1);  // the cut wall has the block on both sides
  TraceOptions split;
  split.split_self_adjacent = true;
  split.reduce = false;
  const TraceResult s = run(pm, split);
  EXPECT_EQ(s.stats.torus_splits, 1);
  EXPECT_EQ(s.stats.self_adjacent_splits, 1);
  EXPECT_EQ(s.stats.before_reduction.blocks, 2);
  EXPECT_EQ(s.stats.before_reduction.self_adjacent_blocks, 0);
  split.reduce = true;
  const TraceResult sr = run(pm, split);  // reduction must not merge them back into a torus
  EXPECT_EQ(sr.stats.after_reduction.blocks, 2);
  EXPECT_EQ(sr.stats.after_reduction.self_adjacent_blocks, 0);
}

TEST(Trace, ScrambledChartsGiveTheSameCounts) {
  struct Case {
    ParamMesh pm;
    int blocks, patches, arcs, nodes;
  };
  std::vector<Case> cases;
  cases.push_back({test::cube(2), 1, 6, 12, 8});
  cases.push_back({test::l_prism(2), 3, 16, 28, 16});
  cases.push_back({test::sector_prism(3, 2), 3, 15, 25, 14});
  cases.push_back({test::sector_prism(5, 1), 5, 25, 41, 22});
  for (std::uint64_t seed : {1u, 2u}) {
    for (Case& c : cases) {
      ParamMesh pm = c.pm;
      test::scramble(pm, seed);
      ASSERT_GT(analyze(pm).non_identity_transitions(), 0);
      const TraceResult r = run(pm, no_reduce());
      expect_counts(r.stats.before_reduction, c.blocks, c.patches, c.arcs, c.nodes);
    }
    ParamMesh ringm = test::ring(4, 2);
    test::scramble(ringm, seed);
    const TraceResult r = run(ringm, no_reduce());
    EXPECT_EQ(r.stats.toroidal_found, 1);
    EXPECT_EQ(r.stats.before_reduction.blocks, 1);
  }
}

TEST(Trace, FeatureVertexSpawnsWalls) {
  // A feature vertex at the centre of the top face of the unit cube: walls u = 1/2 and v = 1/2
  // leave it downwards and cut the cube into 4 blocks, which the reduction keeps (features are
  // preserved). In the perturbed mesh no axis-aligned edge leaves the vertex, so tracing must
  // first refine around it.
  for (std::uint64_t perturb : {0u, 4u}) {
    ParamMesh pm = test::grid_prism({{0, 0}}, 2, perturb);
    pm.has_features = true;
    int centre = -1;
    for (int v = 0; v < pm.mesh.n_vertices(); ++v) {
      const Vec3d& p = pm.mesh.position(v);
      if (p[2] == 1.0 && std::abs(p[0] - 0.5) < 0.2 && std::abs(p[1] - 0.5) < 0.2) centre = v;
    }
    ASSERT_GE(centre, 0);
    pm.feature_vertex[centre] = 1;
    const TraceResult r = run(pm, no_reduce());
    EXPECT_EQ(r.stats.before_reduction.blocks, 4) << "perturb " << perturb;
    EXPECT_EQ(run(pm).stats.after_reduction.blocks, 4) << "perturb " << perturb;
    if (perturb != 0) {
      EXPECT_GT(r.stats.edge_splits + r.stats.face_splits, 0);
    }
  }
}

TEST(Trace, CountComplexOfOwnOutputMatchesStats) {
  const TraceResult r = run(test::l_prism(2), no_reduce());
  auto c = count_complex(r.mesh);
  ASSERT_TRUE(c.ok()) << c.error().message;
  expect_counts(*c, 3, 16, 28, 16);
}

TEST(Trace, RejectsInvalidInput) {
  ParamMesh pm = test::cube(1);
  pm.chart[0][0] += Rational(1, 1000);  // breaks seamlessness of the faces at that corner
  pm.chart_d[0] = to_double(pm.chart[0]);
  auto r = trace_motorcycle_complex(pm);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::InvalidInput);
}

// --- real data ---------------------------------------------------------------------------------

TEST(TraceData, Deterministic) {
  HEXQUANT_REQUIRE_DATA();
  auto pm = load_param_mesh(test::data_path("mc3d-samples/singularity-constrained-fields/fanpart_MC.hexex"));
  ASSERT_TRUE(pm.ok());
  const TraceResult a = run(*pm, no_reduce());
  const TraceResult b = run(*pm, no_reduce());
  ASSERT_EQ(a.mesh.mesh.n_tets(), b.mesh.mesh.n_tets());
  EXPECT_EQ(a.mesh.mesh.tets(), b.mesh.mesh.tets());
  EXPECT_EQ(a.mesh.chart, b.mesh.chart);
  EXPECT_EQ(a.mesh.wall_face, b.mesh.wall_face);
  EXPECT_EQ(a.mesh.wall_distance, b.mesh.wall_distance);
  EXPECT_EQ(a.input_tet, b.input_tet);
}

TEST(TraceData, IntegerGridMapsNeedNoSplits) {
  HEXQUANT_REQUIRE_DATA();
  // In an integer-grid map every wall plane x_k = c has integer c through integer vertices, and
  // these meshes are aligned with the integer grid, so every wall lies on tet faces.
  for (const char* f : {"hand_q", "fancy_ring_q", "rockerarm_q"}) {
    auto pm = load_param_mesh(test::data_path(std::string("mc3d-tests/") + f + ".hexex"));
    ASSERT_TRUE(pm.ok()) << pm.error().message;
    const TraceResult r = run(*pm, no_reduce());
    EXPECT_EQ(r.stats.tets, r.stats.tets_in) << f;
    EXPECT_EQ(r.stats.edge_splits, 0) << f;
    EXPECT_GT(r.stats.before_reduction.blocks, 1) << f;
    // The traced walls give a complex the MC builder accepts and its validator passes.
    const ParamAnalysis pa = analyze(r.mesh);
    auto mc = build_motorcycle_complex(r.mesh, pa);
    ASSERT_TRUE(mc.ok()) << f << ": " << mc.error().message;
    const McValidation v = validate(*mc, r.mesh, pa);
    EXPECT_TRUE(v.ok()) << f << ": " << (v.failures.empty() ? "" : v.failures[0]);
    EXPECT_EQ(mc->n_blocks(), r.stats.before_reduction.blocks) << f;
    EXPECT_EQ(euler_characteristic(*mc), euler_characteristic(r.mesh.mesh)) << f;
    if (std::string(f) == "fancy_ring_q") {
      // A ring without interior singularities: its blocks wrap around the hole (toroidal), and
      // one cut per torus makes every block a cuboid.
      EXPECT_GT(r.stats.toroidal_found, 0);
      EXPECT_EQ(r.stats.torus_splits, r.stats.toroidal_found);
    }
  }
}

TEST(TraceData, SmallSamplesTracedFromScratch) {
  HEXQUANT_REQUIRE_DATA();
  struct Sample {
    const char* path;
    int stored_blocks;  // flood fill of the walls stored in the file
  };
  const Sample samples[] = {
      {"mc3d-samples/hex-me/s01c_cube_MC.hexex", 1},
      {"mc3d-samples/hex-me/s02c_prism_MC.hexex", -1},
      {"mc3d-samples/metamesh-guided-hexalab/"
       "2017_-_Explicit_Cylindrical_Maps_for_General_Tubular_Shapes_cylinder_grid_MC.hexex",
       1},
      {"mc3d-samples/singularity-constrained-fields/fanpart_MC.hexex", -1},
      {"mc3d-samples/hex-me/s07c_notch_MC.hexex", -1},
  };
  g_pierced_checked = 0;
  for (const Sample& s : samples) {
    auto pm = load_param_mesh(test::data_path(s.path));
    ASSERT_TRUE(pm.ok()) << pm.error().message;
    auto stored = count_complex(*pm);
    ASSERT_TRUE(stored.ok()) << stored.error().message;
    if (s.stored_blocks > 0) {
      EXPECT_EQ(stored->blocks, s.stored_blocks) << s.path;
    }
    run(*pm, no_reduce());
    const TraceResult r = run(*pm);
    if (s.stored_blocks == 1) {
      EXPECT_EQ(r.stats.after_reduction.blocks, 1) << s.path;
    }
    std::printf("%-40.40s stored %d blocks, traced %d before / %d after reduction\n", s.path,
                stored->blocks, r.stats.before_reduction.blocks, r.stats.after_reduction.blocks);
  }
  EXPECT_GT(g_pierced_checked, 0);  // s07c_notch has singular edges split by orthogonal walls
}

TEST(TraceData, EveryFlagCombinationGivesValidComplexes) {
  HEXQUANT_REQUIRE_DATA();
  auto pm = load_param_mesh(test::data_path("mc3d-samples/hex-me/s07c_notch_MC.hexex"));
  ASSERT_TRUE(pm.ok());
  for (int flags = 0; flags < 4; ++flags) {
    TraceOptions o;
    o.keep_singular_walls = (flags & 1) != 0;
    o.split_self_adjacent = (flags & 2) != 0;
    const TraceResult r = run(*pm, o);  // validated, singular walls kept exactly when asked
    if (o.split_self_adjacent) {
      EXPECT_EQ(r.stats.after_reduction.self_adjacent_blocks, 0);
    }
  }
}

// --- CLI ---------------------------------------------------------------------------------------

TEST(TraceCli, JsonAndWriteWalls) {
  HEXQUANT_REQUIRE_DATA();
  const std::string out = test::temp_dir() + "/walls.hexex";
  const auto r = test::run_cli({"trace", test::data_path("mc3d-samples/hex-me/s02c_prism_MC.hexex"), "--json",
                                "--no-reduce", "--write-walls", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  for (const char* k : {"tets_in", "tets", "walls", "blocks_before_reduction", "blocks", "splits", "seconds",
                        "stage_seconds", "peak_memory_mb"})
    EXPECT_TRUE(j.contains(k)) << k;
  auto back = load_param_mesh(out);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_TRUE(back->has_walls);
  EXPECT_EQ(back->n_walls(), j["walls"].get<int>());
  EXPECT_EQ(back->mesh.n_tets(), j["tets"].get<int>());
  auto c = count_complex(*back);
  ASSERT_TRUE(c.ok()) << c.error().message;
  EXPECT_EQ(c->blocks, j["blocks_before_reduction"].get<int>());
  EXPECT_EQ(c->patches, j["before_reduction"]["patches"].get<int>());
}

TEST(TraceCli, BadInputExitCode) {
  HEXQUANT_REQUIRE_DATA();
  const auto r = test::run_cli({"trace", test::data_path("mc3d-tests/minimal_invalid_charts.hexex")});
  EXPECT_EQ(r.exit_code, 3) << r.err;
}

}  // namespace
}  // namespace hexquant
