// SPDX-License-Identifier: MIT
// The whole pipeline on every dev file (../shared/data/mc3d-samples) at N = 1000, and the
// integer-grid maps of other tools through the extraction.
#include <gtest/gtest.h>

#include "pipeline/pipeline.h"
#include "support/test_support.h"

namespace hexquant {
namespace {

class PipelineOnSample : public ::testing::TestWithParam<std::string> {};

// The paper's claim on real data: a valid hex mesh whose hex count is the quantized volume, from
// the stored walls (tracing is covered on a subset below, it refines the mesh).
TEST_P(PipelineOnSample, ValidHexMeshAtThousandHexes) {
  HEXQUANT_REQUIRE_DATA();
  auto pm = load_param_mesh(test::data_path(GetParam()));
  ASSERT_TRUE(pm.ok()) << pm.error().message;
  PipelineOptions o;
  o.target_hexes = 1000;
  o.walls_from_input = true;
  auto r = run_pipeline(std::move(*pm), o);
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_TRUE(r->ok()) << r->failed_stage << ": " << r->verdict;
  ASSERT_TRUE(r->mesh && r->mesh_report && r->quantization);
  EXPECT_TRUE(r->quantization_check.valid);
  EXPECT_TRUE(r->igm->report.valid_igm);
  EXPECT_EQ(r->igm->report.inverted_tets, 0);
  EXPECT_EQ(r->mesh->n_hexes(), r->quantization->hexes);
  EXPECT_TRUE(r->mesh_report->valid_mesh);
  for (const auto& c : r->mesh_report->checks) EXPECT_TRUE(c.pass) << c.name << ": " << c.detail;
  // The geometry stage (on by default, issue 14): every hex positive, the mean scaled Jacobian
  // not lower than the extracted mesh's by more than 0.01.
  ASSERT_TRUE(r->optimize_report && r->extracted_report);
  EXPECT_EQ(r->mesh_report->quality.nonpositive, 0);
  EXPECT_GE(r->mesh_report->quality.mean_sj, r->extracted_report->quality.mean_sj - 0.01);
  // A coarse target, not an exact one: the quantization rounds the arc lengths.
  EXPECT_GT(r->mesh->n_hexes(), 500);
  EXPECT_LT(r->mesh->n_hexes(), 2000);
  RecordProperty("hexes", std::to_string(r->mesh->n_hexes()));
  RecordProperty("min_scaled_jacobian", std::to_string(r->mesh_report->quality.min_sj));
  RecordProperty("negative_jacobian_hexes", std::to_string(r->mesh_report->quality.negative));
}

std::vector<std::string> samples() {
  auto s = test::sample_files();
  if (s.empty()) s.push_back("absent");  // one instance that skips with the message
  return s;
}

std::string param_name(const ::testing::TestParamInfo<std::string>& info) {
  std::string n = info.param;
  const auto slash = n.find_last_of('/');
  if (slash != std::string::npos) n = n.substr(slash + 1);
  if (n.size() > 40) n = n.substr(n.size() - 40);
  for (char& c : n)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return n + "_" + std::to_string(info.index);
}

INSTANTIATE_TEST_SUITE_P(DevFiles, PipelineOnSample, ::testing::ValuesIn(samples()), param_name);

// Traced complexes (the default) on a few dev files with interior singularities and features.
TEST(PipelineTraced, ValidHexMeshesOnTracedComplexes) {
  HEXQUANT_REQUIRE_DATA();
  for (const char* rel : {"mc3d-samples/hex-me/s02c_prism_MC.hexex",
                          "mc3d-samples/hex-me/n04c_transition_prism_MC.hexex",
                          "mc3d-samples/singularity-constrained-fields/fanpart_MC.hexex"}) {
    auto pm = load_param_mesh(test::data_path(rel));
    ASSERT_TRUE(pm.ok()) << pm.error().message;
    const int input_tets = pm->mesh.n_tets();
    PipelineOptions o;
    o.target_hexes = 800;
    auto r = run_pipeline(std::move(*pm), o);
    ASSERT_TRUE(r.ok()) << rel << ": " << r.error().message;
    ASSERT_TRUE(r->ok()) << rel << ": " << r->failed_stage << ": " << r->verdict;
    EXPECT_GE(r->tets, input_tets) << rel;  // tracing refines, never coarsens
    EXPECT_EQ(r->mesh->n_hexes(), r->quantization->hexes) << rel;
    EXPECT_TRUE(r->mesh_report->valid_mesh) << rel;
  }
}

}  // namespace
}  // namespace hexquant
