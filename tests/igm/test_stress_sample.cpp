// SPDX-License-Identifier: MIT
// A small sample of the integer-grid-map stress corpus (bench_igm, bench/igm_corpus.cpp): jittered
// random polycubes, prism-k at coarse resolution and scrambled charts through `hexquant igm`
// (quantized in-process, traced walls). Each must give a valid map (exact Def. 3 check) whose
// volume is the quantized hex count, and report how it was made.
#include <gtest/gtest.h>

#include <map>

#include "core/predicates.h"
#include "generate/generate.h"
#include "support/test_support.h"

namespace hexquant {
namespace {

using test::run_cli;

void expect_valid_map(const std::vector<std::string>& generate_args, const std::string& hexes) {
  const std::string dir = test::temp_dir();
  const std::string in = dir + "/shape.hexex";
  std::vector<std::string> g = {"generate"};
  g.insert(g.end(), generate_args.begin(), generate_args.end());
  g.insert(g.end(), {"-o", in, "-q"});
  ASSERT_EQ(run_cli(g).exit_code, 0) << generate_args[0];
  const auto r = run_cli({"igm", in, "--hexes", hexes, "--json"});
  SCOPED_TRACE(generate_args[0] + " at N = " + hexes);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_TRUE(j["valid_igm"].get<bool>()) << j["check"].dump();
  EXPECT_EQ(j["hexes"].get<long>(), j["quantization"]["quantized_hexes"].get<long>());
  // method: which map the pipeline took (global / blockwise); global_method: how the global one
  // was obtained (global, or refined when tets were split).
  EXPECT_TRUE(j["method"] == "global" || j["method"] == "blockwise");
  EXPECT_TRUE(j["global_method"] == "global" || j["global_method"] == "refined");
  EXPECT_EQ(j["global_method"] == "refined", j["tets_added"].get<int>() > 0);
  EXPECT_TRUE(j["untangle"].contains("ran"));
  if (j["untangle"]["ran"].get<bool>()) {
    EXPECT_FALSE(j["untangle"]["eps_schedule"].empty());
    EXPECT_GT(j["untangle"]["newton_iterations"].get<int>(), 0);
  }
  EXPECT_TRUE(j["step_seconds"].contains("solve"));
}

TEST(IgmStressSample, JitteredRandomPolycube) {
  expect_valid_map(
      {"polycube", "--random", "6", "--seed", "3", "--resolution", "2", "--jitter", "0.3"}, "100");
}

TEST(IgmStressSample, CoarsePrisms) {
  expect_valid_map({"prism-5"}, "8");
  expect_valid_map({"prism-3"}, "1");
}

TEST(IgmStressSample, ScrambledCharts) {
  expect_valid_map({"prism-6", "--scramble", "2", "--resolution", "2"}, "27");
  expect_valid_map({"ring", "--scramble", "5"}, "100");
}

// The corpus variants of any map (jitter_positions, scramble_charts) change J_in or the charts but
// not the map's structure: same tets, walls, exact volume, singular edges by valence.
std::map<int, int> singular_by_valence(const ParamAnalysis& pa) {
  std::map<int, int> m;
  for (int e : pa.singular_edges) ++m[pa.edges[e].quarter_turns];
  return m;
}

TEST(IgmStressSample, CorpusVariantsKeepTheMapStructure) {
  GenerateOptions g;
  g.shape = ShapeKind::Prism;
  g.prism_valence = 5;
  g.resolution = 2;
  g.walls = true;
  auto shape = generate(g);
  ASSERT_TRUE(shape) << shape.error().message;
  const ParamMesh& pm = shape->mesh;
  const ParamAnalysis pa = analyze(pm);
  int moved = 0;
  auto jit = jitter_positions(pm, 0.5, 11, &moved);
  ASSERT_TRUE(jit) << jit.error().message;
  EXPECT_GT(moved, 0);
  EXPECT_EQ(jit->mesh.tets(), pm.mesh.tets());
  EXPECT_EQ(jit->chart, pm.chart);
  EXPECT_EQ(jit->wall_face, pm.wall_face);
  int changed = 0;
  for (int v = 0; v < pm.mesh.n_vertices(); ++v)
    for (int k = 0; k < 3; ++k)
      if (jit->mesh.position(v)[k] != pm.mesh.position(v)[k]) {
        ++changed;
        break;
      }
  EXPECT_EQ(changed, moved);
  for (int t = 0; t < jit->mesh.n_tets(); ++t) {
    const auto& tv = jit->mesh.tet(t);
    ASSERT_EQ(orient3d(jit->mesh.position(tv[0]), jit->mesh.position(tv[1]),
                       jit->mesh.position(tv[2]), jit->mesh.position(tv[3])),
              Sign::Positive);
  }
  EXPECT_FALSE(jitter_positions(pm, 0.6, 1));  // out of the generator's range

  const ParamMesh scr = scramble_charts(pm, 3);
  EXPECT_NE(scr.chart, pm.chart);
  const ParamAnalysis sa = analyze(scr);
  EXPECT_TRUE(sa.seamless());
  EXPECT_GT(sa.non_identity_transitions(), pa.non_identity_transitions());
  EXPECT_EQ(singular_by_valence(sa), singular_by_valence(pa));
  Rational v0, v1;
  for (int t = 0; t < pm.mesh.n_tets(); ++t) {
    v0 += det3(pm.param(t, 0), pm.param(t, 1), pm.param(t, 2), pm.param(t, 3));
    v1 += det3(scr.param(t, 0), scr.param(t, 1), scr.param(t, 2), scr.param(t, 3));
  }
  EXPECT_EQ(v0, v1);
}

}  // namespace
}  // namespace hexquant
