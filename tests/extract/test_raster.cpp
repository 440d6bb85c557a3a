// SPDX-License-Identifier: MIT
// The rasterizing extractor against the piece extractor (the independent verifier): the same
// mesh (vertex positions bit for bit, hexes with orientation) on synthetic maps, re-charted maps
// and the dataset's integer-grid maps.
#include <gtest/gtest.h>

#include "extract/extract.h"
#include "extract/igm_builders.h"
#include "extract/mesh_compare.h"
#include "support/test_support.h"

namespace hexquant {
namespace {

ExtractResult extract_with(const ParamMesh& pm, const ParamAnalysis& pa, ExtractMethod method) {
  ExtractOptions o;
  o.method = method;
  auto r = extract_hex_mesh(pm, pa, o);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
  return r.ok() ? std::move(r).value() : ExtractResult{};
}

/// Raster and pieces give the same valid mesh; returns the raster result.
ExtractResult expect_same_mesh(const ParamMesh& pm, const std::string& what) {
  const ParamAnalysis pa = analyze(pm);
  ExtractResult raster = extract_with(pm, pa, ExtractMethod::Raster);
  const ExtractResult pieces = extract_with(pm, pa, ExtractMethod::Pieces);
  EXPECT_EQ(raster.stats.method, "raster") << what;
  EXPECT_EQ(pieces.stats.method, "pieces") << what;
  EXPECT_GT(raster.mesh.n_hexes(), 0) << what;
  EXPECT_EQ(test::mesh_difference(raster.mesh, pieces.mesh), "") << what;
  const HexMeshReport rep = check_hex_mesh(raster.mesh, map_reference(pm, pa));
  for (const auto& c : rep.checks)
    EXPECT_TRUE(c.pass) << what << ": " << c.name << ": " << c.detail;
  return raster;
}

TEST(Raster, UnitCubesScaled) {
  for (int n : {1, 2, 3, 5}) {
    expect_same_mesh(test::cube5(n), "cube5(" + std::to_string(n) + ")");
    expect_same_mesh(test::cube6(n), "cube6(" + std::to_string(n) + ")");
  }
}

TEST(Raster, BoxesWithFineAndCoarseTets) {
  expect_same_mesh(test::kuhn_box(3, 2, 2), "box 3x2x2");
  expect_same_mesh(test::kuhn_box(2, 2, 1, 3, 1), "box, 3^3 Kuhn cubes per hex");
  expect_same_mesh(test::kuhn_box(1, 1, 1, 1, 4), "box, 64 hexes per Kuhn cube");
}

TEST(Raster, SingularPrismsAndRecharting) {
  for (int k : {3, 5, 6}) {
    const ParamMesh p = test::prism(k, 2, 2, 2);
    expect_same_mesh(p, "prism k=" + std::to_string(k));
    for (std::uint32_t seed : {1u, 2u})
      expect_same_mesh(test::rechart(p, seed, 7),
                       "recharted prism k=" + std::to_string(k) + " seed " + std::to_string(seed));
  }
  expect_same_mesh(test::rechart(test::kuhn_box(2, 2, 2, 2, 2), 9, 100), "recharted box");
}

TEST(Raster, FallsBackOnDefects) {
  // A flat sliver (degenerate tet): Auto uses the piece extractor; Raster refuses.
  const ParamMesh pm = test::cube5_with_sliver();
  const ParamAnalysis pa = analyze(pm);
  auto a = extract_hex_mesh(pm, pa);
  ASSERT_TRUE(a.ok());
  EXPECT_EQ(a->stats.method, "pieces");
  ExtractOptions o;
  o.method = ExtractMethod::Raster;
  EXPECT_FALSE(extract_hex_mesh(pm, pa, o).ok());
}

TEST(Raster, DatasetIntegerGridMaps) {
  HEXQUANT_REQUIRE_DATA();
  for (const char* f : {"hand_q", "fancy_ring_q", "rockerarm_q"}) {
    auto pm = load_param_mesh(test::data_path(std::string("mc3d-tests/") + f + ".hexex"));
    ASSERT_TRUE(pm.ok()) << pm.error().message;
    expect_same_mesh(*pm, f);
    expect_same_mesh(test::rechart(*pm, 3, 20), std::string(f) + " recharted");
  }
}

}  // namespace
}  // namespace hexquant

namespace hexquant {
namespace {

TEST(Raster, ComparisonSeesOrientationAndPositions) {
  const ParamMesh pm = test::cube5(2);
  const ExtractResult r = extract_with(pm, analyze(pm), ExtractMethod::Raster);
  HexMesh mirrored = r.mesh;  // same vertex set per hex, opposite orientation
  auto& h = mirrored.hexes[0];
  std::swap(h[0], h[4]);
  std::swap(h[1], h[5]);
  std::swap(h[2], h[6]);
  std::swap(h[3], h[7]);
  EXPECT_NE(test::mesh_difference(r.mesh, mirrored), "");
  HexMesh moved = r.mesh;
  moved.vertices[0][0] += 1e-12;
  EXPECT_NE(test::mesh_difference(r.mesh, moved), "");
  EXPECT_EQ(test::mesh_difference(r.mesh, r.mesh), "");
}

}  // namespace
}  // namespace hexquant
