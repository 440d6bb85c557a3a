// SPDX-License-Identifier: MIT
// hexquant mc: JSON keys, exit codes, VTK output.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "io/hexex.h"
#include "mc/synthetic.h"
#include "support/test_support.h"

namespace hexquant {
namespace {

std::string write_case(const ParamMesh& pm, const std::string& name) {
  const std::string path = test::temp_dir() + "/" + name;
  EXPECT_TRUE(write_hexex(path, to_hexex(pm)).ok());
  return path;
}

TEST(McCli, JsonReportOnTwoCubes) {
  const auto pm = test::make_mesh(test::polycube({{0, 0, 0}, {1, 0, 0}}), test::on_integer_plane);
  const std::string input = write_case(pm, "two_cubes.hexex");
  const std::string vtk = test::temp_dir() + "/two_cubes.vtk";
  const auto r = test::run_cli({"mc", input, "--json", "--check", "--vtk", vtk, "--walls-from-input"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  for (const char* k : {"nodes", "arcs", "patches", "blocks", "singular_arcs", "singular_links",
                        "boundary_regions", "valid", "seconds", "node_kinds", "arc_kinds",
                        "patch_kinds", "arc_length", "stage_seconds"}) {
    EXPECT_TRUE(j.contains(k)) << k;
  }
  EXPECT_EQ(j["blocks"], 2);
  EXPECT_EQ(j["patches"], 11);
  EXPECT_EQ(j["arcs"], 20);
  EXPECT_EQ(j["nodes"], 12);
  EXPECT_EQ(j["valid"], true);
  EXPECT_EQ(j["patch_kinds"]["interior"], 1);
  // 12 convex creases are singular; the 4 arcs where the wall meets the boundary are regular.
  EXPECT_EQ(j["singular_arcs"], 16);
  EXPECT_EQ(j["arc_kinds"]["boundary"], 4);
  EXPECT_EQ(j["arc_length"]["max"], 1.0);

  std::ifstream f(vtk);
  ASSERT_TRUE(f.good());
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string text = ss.str();
  EXPECT_EQ(text.rfind("# vtk DataFile Version 3.0", 0), 0u);
  // Structural parse of the legacy format: sections, sizes and cell data lengths agree.
  std::istringstream in(text.substr(text.find("DATASET")));
  std::string word, type;
  in >> word >> type;
  EXPECT_EQ(type, "POLYDATA");
  std::size_t n_points = 0, n_lines = 0, line_size = 0, n_polys = 0, poly_size = 0, n_cells = 0;
  in >> word >> n_points >> type;
  EXPECT_EQ(word, "POINTS");
  double x;
  for (std::size_t i = 0; i < 3 * n_points; ++i) in >> x;
  in >> word >> n_lines >> line_size;
  EXPECT_EQ(word, "LINES");
  EXPECT_EQ(n_lines, 20u);
  std::size_t read = 0;
  for (std::size_t i = 0; i < n_lines; ++i) {
    std::size_t k, v;
    in >> k;
    read += k + 1;
    for (std::size_t j = 0; j < k; ++j) {
      in >> v;
      EXPECT_LT(v, n_points);
    }
  }
  EXPECT_EQ(read, line_size);
  in >> word >> n_polys >> poly_size;
  EXPECT_EQ(word, "POLYGONS");
  EXPECT_EQ(poly_size, 4 * n_polys);
  for (std::size_t i = 0; i < poly_size; ++i) in >> x;
  in >> word >> n_cells;
  EXPECT_EQ(word, "CELL_DATA");
  EXPECT_EQ(n_cells, n_lines + n_polys);
  int singular = 0;
  for (const char* name : {"kind", "id", "block"}) {
    std::string lt, def, nm, ty;
    int comps;
    in >> word >> nm >> ty >> comps >> lt >> def;
    EXPECT_EQ(word, "SCALARS");
    EXPECT_EQ(nm, name);
    for (std::size_t i = 0; i < n_cells; ++i) {
      int v;
      in >> v;
      if (nm == "kind" && v == 2) ++singular;
    }
  }
  EXPECT_TRUE(static_cast<bool>(in));
  EXPECT_EQ(singular, 16);
}

TEST(McCli, InvalidWallsFailTheCheck) {
  const auto s = test::polycube({{0, 0, 0}}, 2);
  ParamMesh pm = test::make_mesh(s, test::on_integer_plane);
  for (int f = 0; f < pm.mesh.n_faces(); ++f) {
    const int t = pm.mesh.halfface_tet(2 * f);
    bool half = true;
    for (int v : pm.mesh.face_vertices(f)) half = half && pm.param_of(t, v)[0] == Rational(1, 2);
    if (half) {
      pm.wall_face[f] = 1;
      break;
    }
  }
  const std::string in = write_case(pm, "stray_wall.hexex");
  const auto r = test::run_cli({"mc", in, "--json", "--check", "--walls-from-input"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(r.json()["valid"], false);
  EXPECT_NE(r.err.find("invalid: "), std::string::npos);
  EXPECT_EQ(test::run_cli({"mc", in, "--json", "--walls-from-input"}).exit_code, 0);
}

TEST(McCli, FilesWithoutWallsAreRefused) {
  HEXQUANT_REQUIRE_DATA();
  const auto r =
      test::run_cli({"mc", test::data_path("mc3d-tests/minimal.hexex"), "--walls-from-input"});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("no wall section"), std::string::npos) << r.err;
  EXPECT_EQ(test::run_cli({"mc", "--help"}).exit_code, 0);
  EXPECT_EQ(test::run_cli({"mc"}).exit_code, 64);
}

TEST(McCli, DatasetCubeMatchesItsKnownComplex) {
  HEXQUANT_REQUIRE_DATA();
  const auto r = test::run_cli(
      {"mc", test::data_path("mc3d-samples/hex-me/s01c_cube_MC.hexex"), "--json", "--check",
       "--walls-from-input"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_EQ(j["blocks"], 1);
  EXPECT_EQ(j["patches"], 6);
  EXPECT_EQ(j["arcs"], 12);
  EXPECT_EQ(j["nodes"], 8);
  EXPECT_EQ(j["boundary_regions"], 6);
  EXPECT_EQ(j["valid"], true);
}

}  // namespace
}  // namespace hexquant
