// SPDX-License-Identifier: MIT
// The blockwise map through the pipeline (igm_method auto|global|blockwise) and the CLI
// (--igm-method): every produced map and mesh is judged by the independent checks, and a map that
// is tampered with after the stage is rejected by the exact Def. 3 checker.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "blockwise/blockwise.h"
#include "generate/generate.h"
#include "pipeline/pipeline.h"
#include "quantize/quantize.h"
#include "support/test_support.h"
#include "trace/trace.h"

namespace hexquant {
namespace {

namespace fs = std::filesystem;
using test::run_cli;

ParamMesh shape(const GenerateOptions& g) {
  auto s = generate(g);
  EXPECT_TRUE(s.ok()) << s.error().message;
  return std::move(s->mesh);
}

// At the coarsest target (N = 1) the blockwise method gives a mesh that passes every pipeline
// check, with as many hexes as the quantization it was built for.
TEST(BlockwisePipeline, GeneratedShapesAtTheCoarsestTarget) {
  std::vector<std::pair<std::string, GenerateOptions>> inputs;
  GenerateOptions prism;
  prism.shape = ShapeKind::Prism;
  prism.prism_valence = 5;
  prism.jitter = 0.3;
  inputs.emplace_back("prism-5 jitter", prism);
  for (int seed : {2, 5}) {
    GenerateOptions g;
    g.shape = ShapeKind::Polycube;
    g.random_boxes = 3 + seed % 3;
    g.seed = static_cast<std::uint64_t>(seed);
    g.jitter = 0.3;
    inputs.emplace_back("polycube seed " + std::to_string(seed), g);
  }
  for (const auto& [what, g] : inputs) {
    PipelineOptions o;
    o.target_hexes = 1;
    o.igm_method = IgmMethod::Blockwise;
    auto r = run_pipeline(shape(g), o);
    ASSERT_TRUE(r.ok()) << what << ": " << r.error().message;
    EXPECT_TRUE(r->ok()) << what << ": " << r->failed_stage << ": " << r->verdict;
    EXPECT_EQ(r->igm_method, "blockwise") << what;
    ASSERT_TRUE(r->blockwise.has_value()) << what;
    ASSERT_TRUE(r->mesh.has_value()) << what;
    ASSERT_TRUE(r->mesh_report.has_value()) << what;
    EXPECT_TRUE(r->mesh_report->valid_mesh) << what;
    EXPECT_EQ(r->mesh->n_hexes(), r->quantization->hexes) << what;
    EXPECT_GE(r->first_quantized_hexes, 1) << what;
  }
}

// auto keeps the global map where it is valid (a box: no blockwise run).
TEST(BlockwisePipeline, AutoKeepsAValidGlobalMap) {
  GenerateOptions g;
  g.extents = {Rational(3), Rational(2), Rational(2)};
  PipelineOptions o;
  o.scale = 1;
  o.igm_method = IgmMethod::Auto;
  auto r = run_pipeline(shape(g), o);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_TRUE(r->ok()) << r->verdict;
  EXPECT_EQ(r->igm_method, "global");
  EXPECT_FALSE(r->blockwise.has_value());
  EXPECT_EQ(r->global_verdict, "");
  ASSERT_TRUE(r->mesh.has_value());
  EXPECT_EQ(r->mesh->n_hexes(), 12);
}

// The verdict is the checker's, not the construction's: one corner of one tet moved by 1/3 after
// the stage makes the map fail Def. 3.
TEST(BlockwiseVerdict, TamperedMapIsRejected) {
  GenerateOptions g;
  g.shape = ShapeKind::Polycube;
  g.random_boxes = 4;
  g.seed = 3;
  const ParamMesh input = shape(g);
  auto c = motorcycle_complex_for(input, {});
  ASSERT_TRUE(c.ok()) << c.error().message;
  QuantizeOptions qo;
  qo.scale = 0;
  qo.range = ArcRange::Positive;
  auto q = quantize(c->mc, qo);
  ASSERT_TRUE(q.ok()) << q.error().message;
  auto b = compute_blockwise_igm(c->mesh, c->analysis, c->mc, q->length);
  ASSERT_TRUE(b.ok()) << b.error().message;
  ASSERT_TRUE(b->igm.report.valid_igm) << b->igm.report.check.reason;
  ParamMesh map = b->igm.map;
  const ParamAnalysis pa = analyze(map);
  ASSERT_TRUE(check_integer_grid_map(map, pa).valid);
  map.chart[0][0] += Rational(1, 3);
  map.chart_d[0][0] += 1.0 / 3;
  const IgmCheck bad = check_integer_grid_map(map, analyze(map));
  EXPECT_FALSE(bad.valid);
  EXPECT_FALSE(bad.reason.empty());
}

std::string generated_box(const std::string& dir) {
  const std::string path = dir + "/box.hexex";
  const auto g = run_cli({"generate", "box", "--extents", "3", "2", "2", "-o", path, "-q"});
  EXPECT_EQ(g.exit_code, 0) << g.err;
  return path;
}

// --igm-method in mesh and igm: the JSON names the method that produced the map.
TEST(BlockwiseCli, IgmMethodFlag) {
  const std::string dir = test::temp_dir();
  const std::string in = generated_box(dir);
  const auto m =
      run_cli({"mesh", in, "-o", dir + "/b.mesh", "--igm-method", "blockwise", "--json", "-q"});
  ASSERT_EQ(m.exit_code, 0) << m.err;
  EXPECT_EQ(m.json()["igm"]["method"].get<std::string>(), "blockwise");
  EXPECT_EQ(m.json()["hexes"].get<int>(), 12);
  EXPECT_TRUE(m.json()["valid_mesh"].get<bool>());
  EXPECT_TRUE(fs::exists(dir + "/b.mesh"));
  const auto a =
      run_cli({"mesh", in, "-o", dir + "/a.mesh", "--igm-method", "auto", "--json", "-q"});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_EQ(a.json()["igm"]["method"].get<std::string>(), "global");
  const auto i = run_cli({"igm", in, "--hexes", "12", "--igm-method", "blockwise", "-o",
                          dir + "/b.hexex", "--json", "-q"});
  ASSERT_EQ(i.exit_code, 0) << i.err;
  EXPECT_EQ(i.json()["method"].get<std::string>(), "blockwise");
  EXPECT_TRUE(i.json()["valid_igm"].get<bool>());
  // The written map passes the independent checker of `igm --check`.
  const auto chk = run_cli({"igm", dir + "/b.hexex", "--check", "--json", "-q"});
  EXPECT_EQ(chk.exit_code, 0) << chk.out;
  const auto bad =
      run_cli({"mesh", in, "-o", dir + "/x.mesh", "--igm-method", "sideways", "--json"});
  EXPECT_EQ(bad.exit_code, 64);
  EXPECT_FALSE(fs::exists(dir + "/x.mesh"));
}

}  // namespace
}  // namespace hexquant
