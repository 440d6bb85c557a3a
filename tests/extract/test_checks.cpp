// SPDX-License-Identifier: MIT
// check_hex_mesh() (linear, per vertex, parallel) against the previous sorting-based checks on
// valid and deliberately broken hex meshes: same verdicts, counts and measurements.
#include <gtest/gtest.h>

#include <random>

#include "extract/extract.h"
#include "extract/igm_builders.h"
#include "extract/reference_checks.h"

namespace hexquant {
namespace {

/// Compares the two reports; returns the reference's verdict.
bool expect_same_report(const HexMesh& m, const MapReference& ref, const std::string& what) {
  const HexMeshReport a = check_hex_mesh(m, ref);
  const HexMeshReport b = test::reference_check_hex_mesh(m, ref);
  EXPECT_EQ(a.checks.size(), b.checks.size()) << what;
  if (a.checks.size() != b.checks.size()) return b.valid_mesh;
  for (std::size_t i = 0; i < a.checks.size(); ++i) {
    EXPECT_EQ(a.checks[i].name, b.checks[i].name) << what;
    EXPECT_EQ(a.checks[i].pass, b.checks[i].pass)
        << what << ": " << a.checks[i].name << ": " << a.checks[i].detail << " | "
        << b.checks[i].detail;
    if (a.checks[i].pass) {
      EXPECT_EQ(a.checks[i].detail, b.checks[i].detail) << what;
    }
  }
  EXPECT_EQ(a.valid_mesh, b.valid_mesh) << what;
  if (!a.checks.front().pass) return b.valid_mesh;  // invalid cells: nothing else is computed
  EXPECT_EQ(a.interior_quads, b.interior_quads) << what;
  EXPECT_EQ(a.boundary_quads, b.boundary_quads) << what;
  EXPECT_EQ(a.edges, b.edges) << what;
  EXPECT_EQ(a.singular_edges, b.singular_edges) << what;
  EXPECT_NEAR(a.hex_volume, b.hex_volume, 1e-9 * std::abs(b.hex_volume)) << what;
  EXPECT_EQ(a.hausdorff, b.hausdorff) << what;
  return b.valid_mesh;
}

HexMesh extracted(const ParamMesh& pm, MapReference& ref) {
  const ParamAnalysis pa = analyze(pm);
  ref = map_reference(pm, pa);
  auto r = extract_hex_mesh(pm, pa);
  EXPECT_TRUE(r.ok());
  return r.ok() ? r->mesh : HexMesh{};
}

TEST(Checks, SameAsReferenceOnValidMeshes) {
  MapReference ref;
  for (int k : {3, 5}) {
    const HexMesh m = extracted(test::prism(k, 2, 3, 1), ref);
    EXPECT_TRUE(expect_same_report(m, ref, "prism " + std::to_string(k)));
  }
  const HexMesh box = extracted(test::kuhn_box(3, 2, 2, 1, 2), ref);
  EXPECT_TRUE(expect_same_report(box, ref, "box"));
}

TEST(Checks, SameAsReferenceOnBrokenMeshes) {
  MapReference ref;
  const HexMesh good = extracted(test::prism(5, 2, 2, 1), ref);
  std::mt19937 rng(7);
  int invalid = 0;
  for (int trial = 0; trial < 40; ++trial) {
    HexMesh m = good;
    const int h = static_cast<int>(rng() % m.hexes.size());
    switch (trial % 5) {
      case 0:  // mirrored hex: misoriented quads
        for (int i = 0; i < 4; ++i) std::swap(m.hexes[h][i], m.hexes[h][i + 4]);
        break;
      case 1:  // duplicate hex with the opposite orientation
        m.hexes.push_back(m.hexes[h]);
        for (int i = 0; i < 4; ++i) std::swap(m.hexes.back()[i], m.hexes.back()[i + 4]);
        break;
      case 2:  // a hole: the boundary gains quads, the count drops
        m.hexes.erase(m.hexes.begin() + h);
        break;
      case 3:  // two hexes glued at one vertex only: a non-manifold boundary vertex
        m.hexes.erase(m.hexes.begin() + h);
        m.hexes.erase(m.hexes.begin() + static_cast<int>(rng() % m.hexes.size()));
        break;
      default:  // a repeated corner
        m.hexes[h][1] = m.hexes[h][0];
        break;
    }
    invalid += expect_same_report(m, ref, "trial " + std::to_string(trial)) ? 0 : 1;
  }
  EXPECT_EQ(invalid, 40);  // every mutation breaks a check
  // A quad shared by three hexes: a translated copy of one hex glued onto its top face.
  HexMesh m = good;
  std::array<int, 8> extra = m.hexes[0];
  for (int i = 0; i < 4; ++i) {
    m.vertices.push_back(m.vertices[extra[i + 4]] + Vec3d{0, 0, 1});
    extra[i] = extra[i + 4];
    extra[i + 4] = m.n_vertices() - 1;
  }
  m.hexes.push_back(extra);
  m.hexes.push_back(extra);
  EXPECT_FALSE(expect_same_report(m, ref, "quad shared by three"));
}

}  // namespace
}  // namespace hexquant
