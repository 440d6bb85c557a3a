// SPDX-License-Identifier: MIT
// Every format is re-read by an independent reader: counts, exact positions, positive corner
// Jacobians in the reader's reconstruction of VTK order.
#include <gtest/gtest.h>

#include <filesystem>

#include "extract/extract.h"
#include "extract/igm_builders.h"
#include "extract/mesh_readers.h"
#include "support/test_support.h"

namespace hexquant {
namespace {

HexMesh extracted(const ParamMesh& pm) {
  auto r = extract_hex_mesh(pm, analyze(pm));
  EXPECT_TRUE(r.ok());
  return std::move(r).value().mesh;
}

// All 8 corner determinants positive (the orientation test of formats.md).
int inverted_corners(const HexMesh& m) {
  int bad = 0;
  constexpr int kTriples[8][4] = {{0, 1, 3, 4}, {1, 2, 0, 5}, {2, 3, 1, 6}, {3, 0, 2, 7},
                                  {4, 7, 5, 0}, {5, 4, 6, 1}, {6, 5, 7, 2}, {7, 6, 4, 3}};
  for (const auto& h : m.hexes)
    for (const auto& t : kTriples) {
      const Vec3d& o = m.vertices[h[t[0]]];
      bad += !(det3(m.vertices[h[t[1]]] - o, m.vertices[h[t[2]]] - o, m.vertices[h[t[3]]] - o) > 0);
    }
  return bad;
}

void expect_same(const HexMesh& a, const HexMesh& b, bool same_corner_order) {
  ASSERT_EQ(a.n_vertices(), b.n_vertices());
  ASSERT_EQ(a.n_hexes(), b.n_hexes());
  EXPECT_TRUE(a.vertices == b.vertices);  // shortest round-trip formatting: bitwise equal
  for (int h = 0; h < a.n_hexes(); ++h) {
    if (same_corner_order) {
      EXPECT_EQ(a.hexes[h], b.hexes[h]) << "hex " << h;
    } else {
      auto x = a.hexes[h], y = b.hexes[h];
      std::sort(x.begin(), x.end());
      std::sort(y.begin(), y.end());
      EXPECT_EQ(x, y) << "hex " << h;
    }
  }
}

void round_trip(const HexMesh& m, const std::string& name) {
  ASSERT_GT(m.n_hexes(), 0);
  ASSERT_EQ(inverted_corners(m), 0);
  const std::string dir = test::temp_dir();
  for (const char* ext : {".mesh", ".vtk", ".ovm"}) {
    const std::string path = dir + "/" + name + ext;
    ASSERT_TRUE(write_hex_mesh(path, m).ok()) << path;
    bool inward = false;
    const HexMesh r = std::string(ext) == ".mesh"  ? test::read_medit(path)
                      : std::string(ext) == ".vtk" ? test::read_vtk(path)
                                                   : test::read_ovm(path, &inward);
    expect_same(m, r, std::string(ext) != ".ovm");
    EXPECT_EQ(inverted_corners(r), 0) << path;
    if (std::string(ext) == ".ovm") {
      EXPECT_TRUE(inward) << "half-faces must point into cells";
    }
    // Same quality after the round trip (the OVM corner order may start at another corner).
    EXPECT_NEAR(hex_quality(r).min_sj, hex_quality(m).min_sj, 1e-12);
  }
}

TEST(Writers, RoundTripBox) { round_trip(extracted(test::kuhn_box(3, 2, 2)), "box"); }

TEST(Writers, RoundTripPrism) { round_trip(extracted(test::prism(5, 2, 2)), "prism5"); }

TEST(Writers, RoundTripDatasets) {
  HEXQUANT_REQUIRE_DATA();
  for (const char* f : {"hand_q", "rockerarm_q"}) {
    auto pm = load_param_mesh(test::data_path(std::string("mc3d-tests/") + f + ".hexex"));
    ASSERT_TRUE(pm.ok());
    const HexMesh m = extracted(*pm);
    // The readers reconstruct corner order independently; all corners positive also there.
    round_trip(m, f);
  }
}

TEST(Writers, FormatByExtension) {
  EXPECT_EQ(*hex_format_for("a/b.mesh"), HexFormat::Medit);
  EXPECT_EQ(*hex_format_for("X.VTK"), HexFormat::Vtk);
  EXPECT_EQ(*hex_format_for("x.ovm"), HexFormat::Ovm);
  const auto bad = hex_format_for("x.msh");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().code, ErrorCode::Usage);
}

TEST(Writers, MeditIsHexOnlyOneBased) {
  const HexMesh m = extracted(test::cube5(1));
  const std::string s = format_hex_mesh(m, HexFormat::Medit);
  EXPECT_EQ(s.find("Tetrahedra"), std::string::npos);
  EXPECT_EQ(s.find("Quadrilaterals"), std::string::npos);
  EXPECT_NE(s.find("Hexahedra\n1\n"), std::string::npos);
  // Corner indices are 1..8 for the single hex.
  const HexMesh r = [&] {
    const std::string path = test::temp_dir() + "/one.mesh";
    EXPECT_TRUE(write_hex_mesh(path, m).ok());
    return test::read_medit(path);
  }();
  for (int v : r.hexes[0]) EXPECT_TRUE(v >= 0 && v < 8);
}

TEST(Writers, FailedWriteLeavesNothing) {
  const std::string dir = test::temp_dir();
  const HexMesh m = extracted(test::cube5(2));
  EXPECT_FALSE(write_hex_mesh(dir + "/missing_dir/x.mesh", m).ok());
  for (const auto& e : std::filesystem::directory_iterator(dir))
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
}

}  // namespace
}  // namespace hexquant
