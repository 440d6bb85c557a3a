// SPDX-License-Identifier: MIT
// Float-born inputs end to end (issue 16): an exact map from the synthetic generators, written as
// doubles with noise (as a floating-point solver would hand it over), then sanitize -> trace ->
// quantize -> map -> mesh. The sanitized map must be truly seamless and snapped to its structure,
// so that tracing meets existing vertices instead of cutting needles.
#include <gtest/gtest.h>

#include <cstdio>

#include "generate/generate.h"
#include "pipeline/pipeline.h"
#include "seamless/seamless.h"
#include "seamless/synthetic.h"

namespace hexquant {
namespace {

struct Case {
  const char* name;
  ShapeKind kind;
  int valence;
  bool scramble;
  double jitter;
};

ParamMesh generated(const Case& c) {
  GenerateOptions g;
  g.shape = c.kind;
  g.prism_valence = c.valence;
  g.random_boxes = 4;
  g.resolution = 2;
  g.scramble = c.scramble;
  g.scramble_seed = 11;
  g.jitter = c.jitter;
  g.seed = 5;
  auto s = generate(g);
  EXPECT_TRUE(s.ok()) << s.error().message;
  return s.ok() ? std::move(s->mesh) : ParamMesh{};
}

// Noise relative to the parametric bounding box from 1e-9 to 1e-6 (the range of the issue's
// "done when"): every run gives a valid mesh with every check passed, the hex count is the
// quantized volume, and tracing at most doubles the tets (no needles at near-miss vertices).
TEST(FloatBorn, NoisyGeneratedMapsGiveValidMeshes) {
  for (const Case& c : {Case{"prism-5 scrambled", ShapeKind::Prism, 5, true, 0.0},
                        Case{"polycube jittered", ShapeKind::Polycube, 0, false, 0.3},
                        Case{"ring", ShapeKind::Ring, 0, false, 0.0}}) {
    const ParamMesh exact = generated(c);
    ASSERT_GT(exact.mesh.n_tets(), 0) << c.name;
    for (double noise : {1e-9, 1e-6}) {
      char what[64];
      std::snprintf(what, sizeof what, "%s, noise %.0e", c.name, noise);
      ParamMesh noisy = test::perturb(exact, noise, 31);
      ASSERT_NE(noisy.chart, exact.chart) << what;  // the input really is off the exact map
      PipelineOptions o;
      o.target_hexes = 200;
      auto r = run_pipeline(std::move(noisy), o);
      ASSERT_TRUE(r.ok()) << what << ": " << r.error().message;
      ASSERT_TRUE(r->ok()) << what << ": " << r->failed_stage << ": " << r->verdict;
      EXPECT_TRUE(r->sanitized) << what;
      ASSERT_TRUE(r->mesh && r->mesh_report && r->quantization) << what;
      EXPECT_TRUE(r->mesh_report->valid_mesh) << what;
      EXPECT_EQ(r->mesh->n_hexes(), r->quantization->hexes) << what;
      EXPECT_TRUE(r->igm->report.valid_igm) << what;
      EXPECT_LE(r->tets, 2 * r->input_tets) << what;
      EXPECT_GT(r->min_tet_volume_ratio, 0) << what;
    }
  }
}

// Floating-point noise is absolute (relative to the map, not to the elements): a finer mesh of the
// same map with the same noise must never be harder to sanitize (issue 16: the fandisk at 1e-7
// failed at refine level 2 with "rotation snapping is too far").
TEST(FloatBorn, AFinerMeshOfTheSameMapIsNeverHarder) {
  const ParamMesh exact = generated(Case{"prism-5 scrambled", ShapeKind::Prism, 5, true, 0.0});
  for (int levels : {0, 1, 2}) {
    auto fine = refine(exact, levels);
    ASSERT_TRUE(fine.ok()) << fine.error().message;
    for (double noise : {1e-7, 1e-6}) {
      char what[64];
      std::snprintf(what, sizeof what, "refine %d, noise %.0e", levels, noise);
      const ParamMesh noisy = test::perturb(*fine, noise, 17);
      auto r = sanitize(noisy);
      ASSERT_TRUE(r.ok()) << what << ": " << r.error().message;
      EXPECT_TRUE(r->report.verification.ok()) << what;
      EXPECT_TRUE(check_truly_seamless(r->mesh, analyze(r->mesh)).ok()) << what;
      EXPECT_EQ(test::singular_valences(analyze(r->mesh)), test::singular_valences(analyze(*fine)))
          << what;
    }
  }
}

}  // namespace
}  // namespace hexquant
