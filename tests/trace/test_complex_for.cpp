// SPDX-License-Identifier: MIT
// motorcycle_complex_for: traced complexes through the full MC builder and its independent
// validator (forced complexes of generated shapes, integer-grid maps, every dataset file), and
// quantization on traced complexes.
#include <gtest/gtest.h>

#include <cctype>
#include <cstdio>

#include "generate/generate.h"
#include "mc/mc.h"
#include "quantize/quantize.h"
#include "support/test_support.h"
#include "trace/trace.h"

namespace hexquant {
namespace {

ComplexSource no_reduce() {
  ComplexSource s;
  s.reduce = false;
  return s;
}

// Obtains the MC and checks what holds for every complex: the validator accepts it, its Euler
// characteristic is the tet mesh's, the tet map covers the mesh, and the tracer's own counts
// (trace/complex.cpp) agree with the MC builder's (src/mc), two independent implementations.
TracedComplex complex_of(const ParamMesh& pm, const ComplexSource& source, const std::string& what) {
  auto r = motorcycle_complex_for(pm, source);
  EXPECT_TRUE(r.ok()) << what << ": " << (r.ok() ? "" : r.error().message);
  if (!r.ok()) return {};
  const McValidation v = validate(r->mc, r->mesh, r->analysis);
  EXPECT_TRUE(v.ok()) << what << ": " << (v.failures.empty() ? "" : v.failures[0]);
  EXPECT_EQ(euler_characteristic(r->mc), euler_characteristic(r->mesh.mesh)) << what;
  EXPECT_EQ(static_cast<int>(r->input_tet.size()), r->mesh.mesh.n_tets()) << what;
  EXPECT_EQ(r->traced, !source.walls_from_input) << what;
  if (r->traced) {
    const ComplexCounts& c = r->trace.after_reduction;
    EXPECT_EQ(r->mc.n_blocks(), c.blocks) << what;
    EXPECT_EQ(r->mc.n_patches(), c.patches) << what;
    EXPECT_EQ(r->mc.n_arcs(), c.arcs) << what;
    EXPECT_EQ(r->mc.n_nodes(), c.nodes) << what;
    EXPECT_EQ(r->trace.tets, r->mesh.mesh.n_tets()) << what;
    EXPECT_EQ(r->trace.tets_in, pm.mesh.n_tets()) << what;
    for (int o : r->input_tet) {
      EXPECT_TRUE(o >= 0 && o < pm.mesh.n_tets()) << what;
      if (!(o >= 0 && o < pm.mesh.n_tets())) break;
    }
  }
  int self_adjacent = 0;
  for (const Block& b : r->mc.blocks) self_adjacent += b.self_adjacent;
  if (source.split_self_adjacent) {
    EXPECT_EQ(self_adjacent, 0) << what;
  }
  return std::move(r).value();
}

void expect_counts(const MotorcycleComplex& mc, int blocks, int patches, int arcs, int nodes,
                   const std::string& what) {
  EXPECT_EQ(mc.n_blocks(), blocks) << what;
  EXPECT_EQ(mc.n_patches(), patches) << what;
  EXPECT_EQ(mc.n_arcs(), arcs) << what;
  EXPECT_EQ(mc.n_nodes(), nodes) << what;
}

ParamMesh shape(ShapeKind kind, int valence = 3, std::uint64_t scramble = 0, int resolution = 1) {
  GenerateOptions o;
  o.shape = kind;
  o.prism_valence = valence;
  o.resolution = resolution;
  if (kind == ShapeKind::Polycube) o.boxes = {{{0, 0, 0}, {1, 1, 1}}, {{1, 0, 0}, {2, 1, 1}}, {{0, 1, 0}, {1, 2, 1}}};
  if (kind == ShapeKind::Ring) o.ring_segments = 8;
  o.scramble = scramble != 0;
  o.scramble_seed = scramble;
  auto g = generate(o);
  EXPECT_TRUE(g.ok()) << g.error().message;
  EXPECT_EQ(g->mesh.n_walls(), 0);  // no walls given: the complex must be traced
  return std::move(g->mesh);
}

// --- forced complexes (mc.md §9.3) ------------------------------------------------------------

struct Forced {
  const char* name;
  ShapeKind kind;
  int valence;
  int blocks, patches, arcs, nodes;  // before reduction, from the construction
};
// L-polycube: the concave edge's two half-planes cut it into 3 boxes. Prism-k: the k half-planes
// from the singular axis. Counts as in mc.md §9.3 (22).
const Forced kForced[] = {
    {"box", ShapeKind::Box, 3, 1, 6, 12, 8},
    {"L-polycube", ShapeKind::Polycube, 3, 3, 16, 28, 16},
    {"prism-3", ShapeKind::Prism, 3, 3, 15, 25, 14},
    {"prism-5", ShapeKind::Prism, 5, 5, 25, 41, 22},
};

TEST(ComplexFor, ForcedComplexesThroughTheMcBuilder) {
  for (const Forced& f : kForced) {
    for (std::uint64_t scramble : {0u, 5u, 11u}) {
      for (int res : {1, 2}) {
        const std::string what = std::string(f.name) + " scramble " + std::to_string(scramble) +
                                 " resolution " + std::to_string(res);
        const ParamMesh pm = shape(f.kind, f.valence, scramble, res);
        if (scramble != 0) {
          EXPECT_GT(analyze(pm).non_identity_transitions(), 0) << what;
        }
        const TracedComplex c = complex_of(pm, no_reduce(), what);
        expect_counts(c.mc, f.blocks, f.patches, f.arcs, f.nodes, what);
        EXPECT_EQ(c.trace.before_reduction.blocks, f.blocks) << what;
        // The quantizer's default keeps the walls at singularities: every forced wall here
        // touches the singular axis or the concave edge, so nothing is removed.
        const TracedComplex d = complex_of(pm, ComplexSource{}, what + " default");
        expect_counts(d.mc, f.blocks, f.patches, f.arcs, f.nodes, what + " default");
        // Reducing everything removable never adds blocks.
        ComplexSource all;
        all.keep_singular_walls = false;
        EXPECT_LE(complex_of(pm, all, what + " full reduction").mc.n_blocks(), f.blocks) << what;
      }
    }
  }
}

TEST(ComplexFor, RingTorusIsSplitIntoValidBlocks) {
  for (std::uint64_t scramble : {0u, 3u, 8u}) {
    const std::string what = "ring scramble " + std::to_string(scramble);
    const ParamMesh pm = shape(ShapeKind::Ring, 3, scramble);
    // One cut makes the toroidal block a self-adjacent box (the cut wall has the block on both
    // sides); the builder represents it natively and the validator accepts it.
    ComplexSource one_cut = no_reduce();
    one_cut.split_self_adjacent = false;
    const TracedComplex a = complex_of(pm, one_cut, what + " one cut");
    EXPECT_EQ(a.trace.toroidal_found, 1) << what;
    EXPECT_EQ(a.trace.torus_splits, 1) << what;
    ASSERT_EQ(a.mc.n_blocks(), 1) << what;
    EXPECT_TRUE(a.mc.blocks[0].self_adjacent) << what;
    // The default also splits self-adjacency: two boxes between two cut walls. Nodes: the 4
    // corners of each cut; arcs: 4 per cut plus the 4 boundary circles, each cut twice; patches:
    // 2 cuts plus the 4 boundary surfaces, each cut twice. chi = 8 - 16 + 10 - 2 = 0 (solid torus).
    for (bool reduce : {false, true}) {
      ComplexSource s;
      s.reduce = reduce;
      const TracedComplex b = complex_of(pm, s, what + (reduce ? " reduced" : ""));
      EXPECT_EQ(b.trace.torus_splits, 1) << what;
      EXPECT_EQ(b.trace.self_adjacent_splits, 1) << what;
      expect_counts(b.mc, 2, 10, 16, 8, what);
      EXPECT_EQ(euler_characteristic(b.mc), 0) << what;
    }
  }
}

TEST(ComplexFor, StoredWallsOfATracedMeshGiveTheSameComplex) {
  const ParamMesh pm = shape(ShapeKind::Prism, 5, 7, 2);
  const TracedComplex t = complex_of(pm, ComplexSource{}, "prism-5");
  ASSERT_TRUE(t.mesh.has_walls);
  ComplexSource stored;
  stored.walls_from_input = true;
  const TracedComplex w = complex_of(t.mesh, stored, "prism-5 walls from input");
  EXPECT_FALSE(w.traced);
  expect_counts(w.mc, t.mc.n_blocks(), t.mc.n_patches(), t.mc.n_arcs(), t.mc.n_nodes(), "round trip");
  EXPECT_EQ(w.mc.singular_links.size(), t.mc.singular_links.size());
  EXPECT_EQ(w.mc.boundary_regions.size(), t.mc.boundary_regions.size());
  EXPECT_EQ(w.mesh.mesh.n_tets(), t.mesh.mesh.n_tets());
}

TEST(ComplexFor, WallsFromInputNeedWalls) {
  const ParamMesh pm = shape(ShapeKind::Box);
  ComplexSource stored;
  stored.walls_from_input = true;
  auto r = motorcycle_complex_for(pm, stored);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::InvalidInput);
  EXPECT_NE(r.error().message.find("no wall section"), std::string::npos) << r.error().message;
}

// --- real data ---------------------------------------------------------------------------------

std::string test_name(const std::string& path) {
  std::string n = path.substr(path.find_last_of('/') + 1);
  n = n.substr(0, n.find('.'));
  for (char& ch : n)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return n;
}

class ComplexForSample : public ::testing::TestWithParam<std::string> {};

// Every dataset file traced from scratch (its stored walls ignored): the trace invariants hold
// (validate_trace inside motorcycle_complex_for: exact volume conservation, walls on iso-planes,
// no wall through a singular edge, cuboid blocks) and the quantizer's complex passes the MC
// validator. The fully reduced traced complex never has more blocks than the stored walls (checked
// on all 38 files; with singular walls kept, 8 files have more blocks than stored, see
// bench_trace); only its block count is used, so the MC is not built for it.
TEST_P(ComplexForSample, TracedFromScratchIsValid) {
  const std::string rel = GetParam();
  auto pm = load_param_mesh(test::data_path(rel));
  ASSERT_TRUE(pm.ok()) << pm.error().message;
  ASSERT_TRUE(pm->has_walls);
  auto stored = count_complex(*pm);
  ASSERT_TRUE(stored.ok()) << stored.error().message;
  const TracedComplex c = complex_of(*pm, ComplexSource{}, rel);
  ComplexSource all;
  all.keep_singular_walls = false;
  auto r = trace_motorcycle_complex(*pm, trace_options(all));
  ASSERT_TRUE(r.ok()) << r.error().message;
  const int reduced = r->stats.after_reduction.blocks;
  EXPECT_LE(reduced, stored->blocks) << rel;
  EXPECT_LE(reduced, c.mc.n_blocks()) << rel;
  std::string name = test_name(rel);
  if (name.size() > 44) name = name.substr(name.size() - 44);
  std::printf("%-44s tets %6d -> %6d, blocks: stored %3d, traced %3d before / %3d after reduction "
              "(%3d fully reduced)\n",
              name.c_str(), c.trace.tets_in, c.trace.tets, stored->blocks, c.trace.before_reduction.blocks,
              c.mc.n_blocks(), reduced);
}

INSTANTIATE_TEST_SUITE_P(Datasets, ComplexForSample, ::testing::ValuesIn(test::sample_files()),
                         [](const ::testing::TestParamInfo<std::string>& i) { return test_name(i.param); });
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(ComplexForSample);

TEST(ComplexForData, EveryDatasetFileIsCovered) {
  HEXQUANT_REQUIRE_DATA();
  EXPECT_EQ(test::sample_files().size(), 38u);
}

// --- quantization on traced complexes ----------------------------------------------------------

void expect_quantizes(const TracedComplex& c, const std::string& what) {
  for (double s : {0.0, 1.0}) {
    QuantizeOptions qo;
    qo.scale = s;
    qo.range = ArcRange::Integer;
    const auto q = quantize(c.mc, qo);
    ASSERT_TRUE(q.ok()) << what << " s=" << s << ": " << q.error().message;
    EXPECT_GE(q->hexes, 1) << what << " s=" << s;
    EXPECT_EQ(q->hexes, quantized_hexes(c.mc, q->length)) << what << " s=" << s;
    const QuantizationCheck check = check_quantization(c.mc, q->length);
    EXPECT_TRUE(check.consistent) << what << " s=" << s;
    EXPECT_TRUE(check.valid) << what << " s=" << s << ": "
                             << (check.violations.empty() ? "" : check.violations[0]);
  }
}

TEST(ComplexForQuantize, SyntheticShapes) {
  for (const Forced& f : kForced) {
    for (std::uint64_t scramble : {0u, 5u}) {
      const std::string what = std::string(f.name) + " scramble " + std::to_string(scramble);
      expect_quantizes(complex_of(shape(f.kind, f.valence, scramble), ComplexSource{}, what), what);
    }
  }
  expect_quantizes(complex_of(shape(ShapeKind::Ring, 3, 2), ComplexSource{}, "ring"), "ring");
}

TEST(ComplexForQuantize, SmallDatasetFiles) {
  HEXQUANT_REQUIRE_DATA();
  for (const char* rel : {"mc3d-samples/hex-me/s02c_prism_MC.hexex", "mc3d-samples/hex-me/s07c_notch_MC.hexex",
                          "mc3d-samples/singularity-constrained-fields/fanpart_MC.hexex",
                          "mc3d-samples/metamesh-guided-hexalab/"
                          "2012_-_All-Hex_Meshing_using_Singularity-Restricted_Field_fandisk_MC.hexex",
                          "mc3d-samples/hex-me/s10c_cyl_cutsphere_MC.hexex"}) {
    auto pm = load_param_mesh(test::data_path(rel));
    ASSERT_TRUE(pm.ok()) << pm.error().message;
    expect_quantizes(complex_of(*pm, ComplexSource{}, rel), rel);
  }
}

}  // namespace
}  // namespace hexquant
