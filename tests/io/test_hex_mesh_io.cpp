// SPDX-License-Identifier: MIT
// Hex mesh readers: write -> read round trips in all three formats, hand-written files in each
// format's other layouts (sections the writer never emits), a real file written by another tool,
// and malformed files rejected with "file:line: reason" and the right error class.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "io/hex_mesh_io.h"
#include "support/hex_grid.h"
#include "support/test_support.h"

namespace hexquant {
namespace {

HexMesh bent_grid(int nx, int ny, int nz) { return test::hex_grid(nx, ny, nz, /*bent=*/true); }

// The six faces as oriented cycles, each rotated to start at its smallest vertex: two corner
// orders describe the same oriented hexahedron iff these sets agree.
std::set<std::array<int, 4>> oriented_faces(const std::array<int, 8>& h) {
  constexpr int kFaces[6][4] = {{0, 1, 2, 3}, {4, 7, 6, 5}, {0, 3, 7, 4},
                                {1, 5, 6, 2}, {0, 4, 5, 1}, {3, 2, 6, 7}};
  std::set<std::array<int, 4>> out;
  for (const auto& f : kFaces) {
    std::array<int, 4> c;
    for (int i = 0; i < 4; ++i) c[i] = h[f[i]];
    std::rotate(c.begin(), std::min_element(c.begin(), c.end()), c.end());
    out.insert(c);
  }
  return out;
}

int nonpositive_corners(const HexMesh& m) {
  constexpr int kTriples[8][4] = {{0, 1, 3, 4}, {1, 2, 0, 5}, {2, 3, 1, 6}, {3, 0, 2, 7},
                                  {4, 7, 5, 0}, {5, 4, 6, 1}, {6, 5, 7, 2}, {7, 6, 4, 3}};
  int bad = 0;
  for (const auto& h : m.hexes)
    for (const auto& t : kTriples) {
      const Vec3d& o = m.vertices[h[t[0]]];
      bad += !(det3(m.vertices[h[t[1]]] - o, m.vertices[h[t[2]]] - o, m.vertices[h[t[3]]] - o) > 0);
    }
  return bad;
}

HexMeshFile parsed(const std::string& text, const std::string& name) {
  auto fmt = hex_format_for(name);
  EXPECT_TRUE(fmt.ok());
  auto r = parse_hex_mesh(text, name, *fmt);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
  return r.ok() ? std::move(r).value() : HexMeshFile{};
}

TEST(HexMeshIo, RoundTripEveryFormat) {
  const HexMesh m = bent_grid(3, 2, 4);
  ASSERT_EQ(nonpositive_corners(m), 0);
  std::vector<int> field(m.hexes.size());
  for (std::size_t h = 0; h < field.size(); ++h) field[h] = static_cast<int>(h % 5) - 2;
  const std::string dir = test::temp_dir();
  for (const char* ext : {".mesh", ".vtk", ".ovm"}) {
    const std::string path = dir + "/grid" + ext;
    ASSERT_TRUE(write_hex_mesh(path, m, {{"block", field}}).ok());
    auto r = read_hex_mesh(path);
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_TRUE(r->mesh.vertices == m.vertices) << ext;  // bitwise
    ASSERT_EQ(r->mesh.n_hexes(), m.n_hexes()) << ext;
    EXPECT_EQ(r->hex_lines.size(), m.hexes.size());
    for (int h = 0; h < m.n_hexes(); ++h) {
      if (std::string(ext) == ".ovm") {  // OVM stores no corner order: same oriented hex
        EXPECT_EQ(oriented_faces(r->mesh.hexes[h]), oriented_faces(m.hexes[h])) << h;
      } else {
        EXPECT_EQ(r->mesh.hexes[h], m.hexes[h]) << ext << " hex " << h;
      }
    }
    EXPECT_EQ(nonpositive_corners(r->mesh), 0) << ext;
    if (std::string(ext) == ".mesh") {
      EXPECT_EQ(r->hex_refs, field);  // the first field is the MEDIT reference
    }
    // Writing what was read gives the same file (.ovm: the corner rotation may differ).
    const std::string again = format_hex_mesh(r->mesh, r->format);
    if (std::string(ext) != ".ovm") {
      EXPECT_EQ(again, format_hex_mesh(m, r->format)) << ext;
    }
  }
}

TEST(HexMeshIo, OvmFirstHalfFaceKeepsCornerOrderOfASingleHex) {
  // A lone hex: every face is created by it, so its corner order survives exactly.
  const HexMesh m = bent_grid(1, 1, 1);
  const HexMeshFile r = parsed(format_hex_mesh(m, HexFormat::Ovm), "one.ovm");
  ASSERT_EQ(r.mesh.n_hexes(), 1);
  EXPECT_EQ(r.mesh.hexes[0], m.hexes[0]);
}

TEST(HexMeshIo, VtkCellFieldIsWritten) {
  const HexMesh m = bent_grid(2, 1, 1);
  const std::string s = format_hex_mesh(m, HexFormat::Vtk, {{"block", {7, 9}}});
  EXPECT_NE(s.find("CELL_DATA 2\nSCALARS block int 1\nLOOKUP_TABLE default\n7\n9\n"),
            std::string::npos);
  const HexMeshFile r = parsed(s, "f.vtk");  // the reader skips attributes
  EXPECT_EQ(r.mesh.n_hexes(), 2);
  EXPECT_THROW(format_hex_mesh(m, HexFormat::Vtk, {{"bad", {1}}}), std::invalid_argument);
}

TEST(HexMeshIo, MeditOtherSectionsCommentsAndFreeLayout) {
  const std::string text =
      "# written by hand\nMeshVersionFormatted 1\nDimension\n3\n"
      "Vertices 8\n0 0 0 1  1 0 0 1\n1 1 0 1\n0 1 0 1 0 0 1 1 1 0 1 1 1 1 1 1\n0 1 1 1\n"
      "Edges\n1\n1 2 0\nCorners 2 1 2\n"
      "Quadrilaterals\n1\n1 2 3 4 5\n"
      "Tetrahedra 0\n"
      "Hexahedra\n1\n1 2 3 4\n 5 6 7 8 42  # a record over two lines\n"
      "Triangles 1 1 2 3 0\nEnd\n";
  const HexMeshFile r = parsed(text, "hand.mesh");
  ASSERT_EQ(r.mesh.n_vertices(), 8);
  ASSERT_EQ(r.mesh.n_hexes(), 1);
  EXPECT_EQ(r.mesh.hexes[0], (std::array<int, 8>{0, 1, 2, 3, 4, 5, 6, 7}));
  EXPECT_EQ(r.hex_refs[0], 42);
  EXPECT_EQ(r.hex_lines[0], 20);
  EXPECT_EQ(r.ignored_elements, 5);  // 1 edge, 2 corners, 1 quad, 1 triangle
  EXPECT_EQ(nonpositive_corners(r.mesh), 0);
}

TEST(HexMeshIo, VtkVoxelsLowerCellsMetadataAndTheNewLayout) {
  // Classic layout: a hexahedron, a voxel (lexicographic corners), a quad (skipped).
  const std::string points =
      "POINTS 12 float\n0 0 0 1 0 0 1 1 0 0 1 0 0 0 1 1 0 1 1 1 1 0 1 1\n"
      "0 0 2 1 0 2 0 1 2 1 1 2\nMETADATA\nINFORMATION 0\n\n";
  const std::string classic = "# vtk DataFile Version 2.0\n\nASCII\nDATASET UNSTRUCTURED_GRID\n" +
                              points +
                              "CELLS 3 23\n8 0 1 2 3 4 5 6 7\n8 4 5 7 6 8 9 10 11\n4 0 1 2 3\n"
                              "CELL_TYPES 3\n12 11 9\nCELL_DATA 3\nSCALARS x int 1\n";
  const HexMeshFile a = parsed(classic, "c.vtk");
  ASSERT_EQ(a.mesh.n_hexes(), 2);
  EXPECT_EQ(a.mesh.hexes[1], (std::array<int, 8>{4, 5, 6, 7, 8, 9, 11, 10}));
  EXPECT_EQ(a.ignored_elements, 1);
  EXPECT_EQ(a.hex_lines[1], 13);
  EXPECT_EQ(nonpositive_corners(a.mesh), 0);
  // VTK 5.1: OFFSETS + CONNECTIVITY.
  const std::string v51 = "# vtk DataFile Version 5.1\nt\nASCII\nDATASET UNSTRUCTURED_GRID\n" +
                          points +
                          "CELLS 3 16\nOFFSETS vtktypeint64\n0 8 16\nCONNECTIVITY vtktypeint64\n"
                          "0 1 2 3 4 5 6 7\n4 5 6 7 8 9 11 10\nCELL_TYPES 2\n12\n12\n";
  const HexMeshFile b = parsed(v51, "n.vtk");
  ASSERT_EQ(b.mesh.n_hexes(), 2);
  EXPECT_EQ(b.mesh.hexes, a.mesh.hexes);
  EXPECT_EQ(b.hex_lines[1], 16);
}

TEST(HexMeshIo, OvmWrittenByHandWithProperties) {
  // Unit cube, faces stored in arbitrary orientation, cell using the inward half-faces.
  const std::string text =
      "OVM ASCII\n# comment\nVertices\n8\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n"
      "Edges\n12\n0 1\n1 2\n2 3\n3 0\n4 5\n5 6\n6 7\n7 4\n0 4\n1 5\n2 6\n3 7\n"
      // f0 = bottom 0123 (inward = up): he 0 2 4 6; f1 = top 4567 (outward): 8 10 12 14;
      // f2 = front 0154 (outward, -y normal): 0 18 9 17 ... written via edges 0-1,1-5,5-4,4-0.
      "Faces\n6\n4 0 2 4 6\n4 8 10 12 14\n4 0 18 9 17\n4 2 20 11 19\n4 4 22 13 21\n4 6 16 15 23\n"
      "Polyhedra\n1\n6 0 3 5 7 9 11\nVertex_Property \"x\"\ndouble\n0\n0\n0\n0\n0\n0\n0\n0\n";
  const HexMeshFile r = parsed(text, "hand.ovm");
  ASSERT_EQ(r.mesh.n_hexes(), 1);
  EXPECT_EQ(r.mesh.hexes[0], (std::array<int, 8>{0, 1, 2, 3, 4, 5, 6, 7}));
  EXPECT_EQ(nonpositive_corners(r.mesh), 0);
}

struct Bad {
  const char* name;
  std::string text;
  ErrorCode code;
  int line;
  const char* message;
};

TEST(HexMeshIo, MalformedFilesNameFileLineAndReason) {
  const std::string vtk_head = "# vtk DataFile Version 3.0\nx\nASCII\nDATASET UNSTRUCTURED_GRID\n";
  const std::string one_hex_points =
      "POINTS 8 double\n0 0 0 1 0 0 1 1 0 0 1 0 0 0 1 1 0 1 1 1 1 0 1 1\n";
  const std::string medit_head = "MeshVersionFormatted 2\nDimension 3\n";
  const std::string medit_v =
      medit_head +
      "Vertices\n8\n0 0 0 0\n1 0 0 0\n1 1 0 0\n0 1 0 0\n0 0 1 0\n1 0 1 0\n1 1 1 0\n"
      "0 1 1 0\n";
  const std::vector<Bad> cases = {
      {"a.mesh", "", ErrorCode::MalformedInput, 1, "no Vertices section"},
      {"a.mesh", medit_head + "Dimension 2\n", ErrorCode::MalformedInput, 3, "needs 3"},
      {"a.mesh", medit_head + "Vertices\n2000000000\n0 0 0 0\n", ErrorCode::MalformedInput, 4,
       "bytes left hold at most"},
      {"a.mesh", medit_head + "Vertices\n-1\n", ErrorCode::MalformedInput, 4, "negative"},
      {"a.mesh", medit_head + "Vertices\n2\n0 0 0 0\n0 nan 0 0\n", ErrorCode::MalformedInput, 6,
       "not a finite number"},
      {"a.mesh", medit_head + "Vertices\n1\n0 0 0 0\n0 x 0 0\n", ErrorCode::MalformedInput, 6,
       "unknown MEDIT keyword"},
      {"a.mesh", medit_v + "Hexahedra\n1\n1 2 3 4 5 6 7 9 0\n", ErrorCode::MalformedInput, 15,
       "out of range [1, 9)"},
      {"a.mesh", medit_v + "Hexahedra\n1\n1 2 3 4 5 6 7 1 0\n", ErrorCode::MalformedInput, 15,
       "repeats a vertex"},
      {"a.mesh", medit_v + "Hexahedra\n2\n1 2 3 4 5 6 7 8 0\n", ErrorCode::MalformedInput, 14,
       "19 bytes left hold at most 1"},
      {"a.mesh", medit_v + "Hexahedra\n2\n1 2 3 4 5 6 7 8 0\n1 2 3                  \n",
       ErrorCode::MalformedInput, 17, "found end of file"},
      {"a.mesh", medit_v + "Tetrahedra\n1\n1 2 3 4 0\n", ErrorCode::InvalidInput, 13,
       "not a pure hexahedral mesh"},
      {"a.vtk", "# vtk DataFile Version 3.0\nx\nBINARY\n", ErrorCode::MalformedInput, 3,
       "binary VTK"},
      {"a.vtk", "hello\n", ErrorCode::MalformedInput, 1, "not a VTK legacy file"},
      {"a.vtk", "# vtk DataFile Version 3.0\nx\nASCII\nDATASET POLYDATA\n",
       ErrorCode::MalformedInput, 4, "only UNSTRUCTURED_GRID"},
      {"a.vtk", vtk_head + one_hex_points + "CELLS 1 5\n4 0 1 2 3\nCELL_TYPES 1\n10\n",
       ErrorCode::InvalidInput, 10, "VTK type 10 (tetra)"},
      {"a.vtk", vtk_head + one_hex_points + "CELLS 1 9\n8 0 1 2 3 4 5 6 8\nCELL_TYPES 1\n12\n",
       ErrorCode::MalformedInput, 8, "out of range [0, 8)"},
      {"a.vtk", vtk_head + one_hex_points + "CELLS 1 9\n8 0 1 2 3 4 5 6 7\nCELL_TYPES 2\n12\n12\n",
       ErrorCode::MalformedInput, 9, "2 types for 1 cells"},
      {"a.vtk", vtk_head + one_hex_points + "CELLS 1 9\n9 0 1 2 3 4 5 6 7 0\n",
       ErrorCode::MalformedInput, 8, "overruns"},
      {"a.vtk", vtk_head + "POINTS 99999999 float\n0 0 0\n", ErrorCode::MalformedInput, 5,
       "bytes left"},
      {"a.vtk", vtk_head + one_hex_points + "CELLS 1 9\n8 0 1 2 3 4 5 6 7\n",
       ErrorCode::MalformedInput, 9, "no CELL_TYPES"},
      {"a.ovm", "OVM BINARY\n", ErrorCode::MalformedInput, 1, "only the ASCII format"},
      {"a.ovm", "OVM ASCII\nVertices\n2\n0 0 0\n1 1 1\nEdges\n1\n0 0\n", ErrorCode::MalformedInput,
       8, "edge repeats vertex"},
      {"a.ovm",
       "OVM ASCII\nVertices\n3\n0 0 0\n1 0 0\n0 1 0\nEdges\n3\n0 1\n1 2\n2 0\n"
       "Faces\n1\n3 0 2 5\n",
       ErrorCode::MalformedInput, 14, "closed loop"},
      {"a.ovm",
       "OVM ASCII\nVertices\n3\n0 0 0\n1 0 0\n0 1 0\nEdges\n3\n0 1\n1 2\n2 0\n"
       "Faces\n1\n3 0 2 4\nPolyhedra\n1\n4 0 1 0 1 0 0 0\n",
       ErrorCode::MalformedInput, 17, "not a hexahedron"},
      {"a.ovm",
       "OVM ASCII\nVertices\n3\n0 0 0\n1 0 0\n0 1 0\nEdges\n3\n0 1\n1 2\n2 0\n"
       "Faces\n1\n3 0 2 4\nPolyhedra\n1\n6 0 1 0 1 0 1\n",
       ErrorCode::MalformedInput, 17, "not a quadrilateral"},
  };
  for (const Bad& c : cases) {
    const auto fmt = hex_format_for(c.name);
    ASSERT_TRUE(fmt.ok());
    const auto r = parse_hex_mesh(c.text, c.name, *fmt);
    ASSERT_FALSE(r.ok()) << c.text;
    EXPECT_EQ(r.error().code, c.code) << r.error().message;
    const std::string prefix = std::string(c.name) + ":" + std::to_string(c.line) + ": ";
    EXPECT_EQ(r.error().message.rfind(prefix, 0), 0u) << r.error().message;
    EXPECT_NE(r.error().message.find(c.message), std::string::npos) << r.error().message;
  }
}

TEST(HexMeshIo, OvmCellThatIsNotAHexahedron) {
  // Six quads of a cube, but one listed twice instead of its opposite: edges used wrongly.
  const HexMesh m = bent_grid(1, 1, 1);
  std::string s = format_hex_mesh(m, HexFormat::Ovm);
  const auto pos = s.rfind("\n6 ");
  ASSERT_NE(pos, std::string::npos);
  s = s.substr(0, pos + 1) + "6 0 0 4 6 8 10\n";
  const auto r = parse_hex_mesh(s, "x.ovm", HexFormat::Ovm);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::MalformedInput);
  EXPECT_NE(r.error().message.find("polyhedron 0"), std::string::npos) << r.error().message;
}

TEST(HexMeshIo, MissingFileAndUnknownExtension) {
  EXPECT_EQ(read_hex_mesh(test::temp_dir() + "/nope.mesh").error().code, ErrorCode::Io);
  EXPECT_EQ(read_hex_mesh("x.stl").error().code, ErrorCode::Usage);
}

TEST(HexMeshIo, EllipsoidWrittenByAnotherTool) {
  HEXQUANT_REQUIRE_DATA();
  const auto r = read_hex_mesh(test::data_path("hexmeshes/ellipsoid.mesh"));
  ASSERT_TRUE(r.ok()) << r.error().message;
  // Counts from the file's own headers (README of ../shared/data/hexmeshes).
  EXPECT_EQ(r->mesh.n_vertices(), 7293);
  EXPECT_EQ(r->mesh.n_hexes(), 6816);
  EXPECT_EQ(nonpositive_corners(r->mesh), 0);  // MEDIT order = VTK order: all corners positive
  // Every vertex is used.
  std::vector<char> used(r->mesh.vertices.size(), 0);
  for (const auto& h : r->mesh.hexes)
    for (int v : h) used[v] = 1;
  EXPECT_EQ(std::count(used.begin(), used.end(), 0), 0);
}

}  // namespace
}  // namespace hexquant
