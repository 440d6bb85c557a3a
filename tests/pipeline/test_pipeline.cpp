// SPDX-License-Identifier: MIT
// The whole pipeline on synthetic inputs whose answers are known by construction.
#include <gtest/gtest.h>

#include "generate/generate.h"
#include "pipeline/pipeline.h"

namespace hexquant {
namespace {

ParamMesh shape(ShapeKind kind, int valence = 3, int resolution = 1) {
  GenerateOptions g;
  g.shape = kind;
  g.prism_valence = valence;
  g.resolution = resolution;
  if (kind == ShapeKind::Box) g.extents = {Rational(3), Rational(2), Rational(2)};
  if (kind == ShapeKind::Polycube) g.random_boxes = 5;
  auto s = generate(g);
  EXPECT_TRUE(s.ok()) << s.error().message;
  return std::move(s->mesh);
}

PipelineResult run(ParamMesh pm, const PipelineOptions& o) {
  auto r = run_pipeline(std::move(pm), o);
  EXPECT_TRUE(r.ok()) << r.error().message;
  return r.ok() ? std::move(r).value() : PipelineResult{};
}

// The paper's method and the baseline agree on a 3x2x2 box at scale 1: 12 perfect cubes.
TEST(Pipeline, BoxGivesTwelvePerfectHexes) {
  for (Quantizer qz : {Quantizer::Qgp, Quantizer::Rounding}) {
    PipelineOptions o;
    o.quantizer = qz;
    const PipelineResult r = run(shape(ShapeKind::Box), o);
    ASSERT_TRUE(r.ok()) << to_string(qz) << ": " << r.failed_stage << ": " << r.verdict;
    ASSERT_TRUE(r.mesh && r.mesh_report);
    EXPECT_EQ(r.mesh->n_hexes(), 12) << to_string(qz);
    EXPECT_EQ(r.quantized_hexes(), 12) << to_string(qz);
    EXPECT_TRUE(r.mesh_report->valid_mesh);
    EXPECT_NEAR(r.mesh_report->quality.min_sj, 1.0, 1e-12);
    EXPECT_EQ(r.mesh_report->quality.negative, 0);
    EXPECT_EQ(r.mesh->n_vertices(), 4 * 3 * 3);
    if (qz == Quantizer::Qgp) {
      EXPECT_EQ(r.blocks, 1);
      EXPECT_EQ(r.arcs, 12);
      EXPECT_TRUE(r.quantization_check.valid);
    }
  }
}

// prism-k: one interior singular edge of valence k; the hex mesh has interior singular edges of
// valence k only, and as many hexes as the quantization says.
TEST(Pipeline, PrismGivesOneSingularLineOfItsValence) {
  for (int k : {3, 5, 6}) {
    PipelineOptions o;
    o.target_hexes = 150;
    const PipelineResult r = run(shape(ShapeKind::Prism, k, 2), o);
    ASSERT_TRUE(r.ok()) << "prism-" << k << ": " << r.failed_stage << ": " << r.verdict;
    const auto& sing = r.mesh_report->singular_edges;
    std::int64_t interior = 0;
    for (const auto& [key, n] : sing) {
      if (key.first) continue;  // boundary edges
      EXPECT_EQ(key.second, k) << "prism-" << k << ": interior edge with " << key.second
                               << " hexes";
      interior += n;
    }
    EXPECT_GT(interior, 0) << "prism-" << k;
    EXPECT_EQ(r.mesh->n_hexes(), r.quantization->hexes) << "prism-" << k;
    EXPECT_GT(r.mesh_report->quality.min_sj, 0) << "prism-" << k;
  }
}

// Every generated family, traced (not from stored walls), at a moderate target: a valid hex mesh
// whose count is the quantized volume, and an integer-grid map whose path constraints hold
// exactly (the integers of the map reproduce the quantization).
TEST(Pipeline, GeneratedShapesGiveValidMeshes) {
  struct Case {
    ShapeKind kind;
    int valence;
    bool scramble;
  };
  for (const Case& c : {Case{ShapeKind::Polycube, 0, false}, Case{ShapeKind::Ring, 0, false},
                        Case{ShapeKind::Prism, 5, true}, Case{ShapeKind::Box, 0, true}}) {
    GenerateOptions g;
    g.shape = c.kind;
    g.prism_valence = c.valence;
    g.random_boxes = 5;
    g.resolution = 2;
    g.scramble = c.scramble;
    g.scramble_seed = 7;
    auto s = generate(g);
    ASSERT_TRUE(s.ok()) << s.error().message;
    PipelineOptions o;
    o.target_hexes = 200;
    const PipelineResult r = run(std::move(s->mesh), o);
    ASSERT_TRUE(r.ok()) << s->name << ": " << r.failed_stage << ": " << r.verdict;
    EXPECT_EQ(r.mesh->n_hexes(), r.quantization->hexes) << s->name;
    EXPECT_TRUE(r.igm->report.valid_igm) << s->name;
    EXPECT_EQ(r.igm->report.inverted_tets, 0) << s->name;
    EXPECT_EQ(Rational(r.quantization->hexes), r.igm->report.volume) << s->name;
    const ParamAnalysis pa = analyze(r.igm->map);
    EXPECT_TRUE(check_integer_grid_map(r.igm->map, pa).valid) << s->name;
    EXPECT_GT(r.path_constraints, 0) << s->name;
    EXPECT_GT(r.mesh_report->quality.min_sj, 0) << s->name;
  }
}

// Stopping after the integer-grid map (hexquant igm) gives the map and no mesh.
TEST(Pipeline, StopsAfterTheMapWhenAsked) {
  PipelineOptions o;
  o.extract = false;
  const PipelineResult r = run(shape(ShapeKind::Box), o);
  ASSERT_TRUE(r.ok()) << r.verdict;
  EXPECT_TRUE(r.igm.has_value());
  EXPECT_FALSE(r.mesh.has_value());
  EXPECT_EQ(r.igm->report.hexes, 12);
}

// A map that is not seamless is refused before any stage runs when sanitization is off.
TEST(Pipeline, RefusesANonSeamlessMapWithoutSanitization) {
  ParamMesh pm = shape(ShapeKind::Box);
  pm.chart[0][0] += Rational(1, 1000);  // vertex 0 of tet 0 moves in that chart only
  pm.chart_d[0][0] = pm.chart[0][0].get_d();
  PipelineOptions o;
  o.sanitize = false;
  auto r = run_pipeline(std::move(pm), o);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::InvalidInput) << r.error().message;
}

}  // namespace
}  // namespace hexquant
