// SPDX-License-Identifier: MIT
// Hex-mesh input: validity checks, the induced seamless map, the base complex. Hex meshes come
// from our generators through extraction (generate -> [scale_map K] -> extract), so their answers
// are known from the construction; invalid ones are built by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "core/predicates.h"
#include "extract/extract.h"
#include "generate/generate.h"
#include "hexmesh/hexmesh.h"
#include "support/hex_grid.h"
#include "support/test_support.h"

namespace hexquant {
namespace {

HexMesh grid(int nx, int ny, int nz) {
  return test::hex_grid(nx, ny, nz, /*bent=*/true);
}

GeneratedShape generated(GenerateOptions g) {
  auto s = generate(g);
  EXPECT_TRUE(s.ok()) << s.error().message;
  return std::move(s).value();
}

// generate -> scale by K -> extract: a hex mesh with K^3 hexes per unit cell of the generator.
HexMesh extracted(const ParamMesh& igm, int density) {
  const ParamMesh scaled = scale_map(igm, density);
  auto ex = extract_hex_mesh(scaled, analyze(scaled));
  EXPECT_TRUE(ex.ok()) << ex.error().message;
  return ex.ok() ? std::move(ex->mesh) : HexMesh{};
}

GenerateOptions polycube(std::vector<IntBox> boxes) {
  GenerateOptions g;
  g.shape = ShapeKind::Polycube;
  g.boxes = std::move(boxes);
  g.walls = true;  // expected.mc_blocks = cells of the grid through all box coordinates
  return g;
}

HexTopology topology(const HexMesh& m) {
  auto t = build_hex_topology(m);
  EXPECT_TRUE(t.ok()) << t.error().message;
  if (!t.ok()) return {};
  const auto g = check_hex_geometry(m, *t);
  EXPECT_TRUE(g.ok()) << g.error().message;
  return std::move(t).value();
}

int block_volume_sum(const BaseComplex& bc) {
  int n = 0;
  for (const auto& e : bc.block_extents) n += e[0] * e[1] * e[2];
  return n;
}

TEST(HexMeshTopology, GridCountsAndSingularGraph) {
  const HexMesh m = grid(3, 2, 4);
  const HexTopology t = topology(m);
  // Quads: interior (nx-1) ny nz + ... ; counted from the construction.
  const int nx = 3, ny = 2, nz = 4;
  const int quads = (nx + 1) * ny * nz + nx * (ny + 1) * nz + nx * ny * (nz + 1);
  EXPECT_EQ(t.n_quads(), quads);
  const int edges = nx * (ny + 1) * (nz + 1) + (nx + 1) * ny * (nz + 1) + (nx + 1) * (ny + 1) * nz;
  EXPECT_EQ(t.n_edges(), edges);
  const SingularGraph g = singular_graph(t);
  // The box's 12 edges (valence 1, boundary) meet at its 8 corners.
  EXPECT_EQ(g.n_edges(), 4 * (nx + ny + nz));
  EXPECT_EQ((g.edges.at({true, 1})), 4 * (nx + ny + nz));
  EXPECT_EQ(g.nodes, 8);
  EXPECT_EQ(g.n_links(), 12);
  EXPECT_EQ(g.mixed_links, 0);
}

TEST(HexMeshBaseComplex, GridIsOneBlock) {
  const HexMesh m = grid(3, 2, 4);
  const BaseComplex bc = base_complex(m, topology(m));
  EXPECT_EQ(bc.blocks, 1);
  EXPECT_EQ(bc.interior_separatrix_quads, 0);
  EXPECT_EQ(bc.block_extents[0], (std::array<int, 3>{3, 2, 4}));
}

TEST(HexMeshBaseComplex, GeneratedBoxAtDensityIsOneBlock) {
  GenerateOptions g;
  g.extents = {Rational(3), Rational(2), Rational(1)};
  const HexMesh m = extracted(generated(g).mesh, 2);
  ASSERT_EQ(m.n_hexes(), 6 * 8);
  const BaseComplex bc = base_complex(m, topology(m));
  EXPECT_EQ(bc.blocks, 1);
  auto e = bc.block_extents[0];
  std::sort(e.begin(), e.end());
  EXPECT_EQ(e, (std::array<int, 3>{2, 4, 6}));
}

TEST(HexMeshBaseComplex, PrismKHasKBlocks) {
  for (int k : {3, 5, 6}) {
    GenerateOptions g;
    g.shape = ShapeKind::Prism;
    g.prism_valence = k;
    for (int density : {1, 3}) {
      const HexMesh m = extracted(generated(g).mesh, density);
      const HexTopology t = topology(m);
      const BaseComplex bc = base_complex(m, t);
      EXPECT_EQ(bc.blocks, k) << "prism-" << k << " density " << density;
      EXPECT_EQ(bc.non_box_blocks, 0);
      EXPECT_EQ(block_volume_sum(bc), m.n_hexes());
      const SingularGraph sg = singular_graph(t);
      EXPECT_EQ((sg.links.at({false, k, false})), 1) << "one interior link of valence k";
    }
  }
}

TEST(HexMeshBaseComplex, PolycubesHaveTheirGridCellCount) {
  struct Case {
    const char* name;
    std::vector<IntBox> boxes;
    int blocks;  // by hand: the separatrix planes of the concave edges cut the solid
  };
  const std::vector<Case> cases = {
      {"L", {{{0, 0, 0}, {2, 1, 1}}, {{0, 1, 0}, {1, 2, 1}}}, 3},
      {"T", {{{0, 1, 0}, {3, 2, 1}}, {{1, 0, 0}, {2, 1, 1}}}, 4},
      {"cross", {{{0, 1, 0}, {3, 2, 1}}, {{1, 0, 0}, {2, 3, 1}}}, 5},
      // Staircase: 9 + 4 + 1 cells; the x=1 and y=1 planes of the top step cut the bottom layer.
      {"stair", {{{0, 0, 0}, {3, 3, 1}}, {{0, 0, 1}, {2, 2, 2}}, {{0, 0, 2}, {1, 1, 3}}}, 14},
  };
  for (const Case& c : cases) {
    const GeneratedShape s = generated(polycube(c.boxes));
    // Here every plane through a box coordinate is a separatrix: the count equals the
    // generator's grid-cell count.
    EXPECT_EQ(s.expected.mc_blocks, c.blocks) << c.name;
    for (int density : {1, 2}) {
      const HexMesh m = extracted(s.mesh, density);
      const BaseComplex bc = base_complex(m, topology(m));
      EXPECT_EQ(bc.blocks, c.blocks) << c.name << " density " << density;
      EXPECT_EQ(bc.non_box_blocks, 0) << c.name;
      EXPECT_EQ(block_volume_sum(bc), m.n_hexes()) << c.name;
    }
  }
  // Two boxes whose union is a box: one block, although the generator's grid has two cells.
  const GeneratedShape two = generated(polycube({{{0, 0, 0}, {2, 1, 1}}, {{0, 1, 0}, {2, 2, 1}}}));
  EXPECT_EQ(two.expected.mc_blocks, 2);
  const HexMesh m = extracted(two.mesh, 2);
  EXPECT_EQ(base_complex(m, topology(m)).blocks, 1);
}

TEST(HexMeshBaseComplex, RandomPolycubesAreCutIntoBoxes) {
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    GenerateOptions g;
    g.shape = ShapeKind::Polycube;
    g.random_boxes = 5;
    g.seed = seed;
    g.walls = true;
    const GeneratedShape s = generated(g);
    const HexMesh m = extracted(s.mesh, 2);
    const BaseComplex bc = base_complex(m, topology(m));
    EXPECT_EQ(bc.non_box_blocks, 0) << "seed " << seed;
    EXPECT_EQ(block_volume_sum(bc), m.n_hexes()) << "seed " << seed;
    // The base complex is never finer than the grid through all box coordinates.
    EXPECT_GE(bc.blocks, 1);
    EXPECT_LE(bc.blocks, s.expected.mc_blocks) << "seed " << seed;
  }
}

TEST(HexMeshBaseComplex, RingClosesUpOnItself) {
  GenerateOptions g;
  g.shape = ShapeKind::Ring;
  const HexMesh m = extracted(generated(g).mesh, 1);
  const BaseComplex bc = base_complex(m, topology(m));
  EXPECT_EQ(bc.blocks, 1);
  EXPECT_EQ(bc.non_box_blocks, 1);  // a periodic block is not an m x n x o box
}

// ---------------------------------------------------------------------------------------------
// Induced map

TEST(HexMeshInducedMap, GridMapIsExactAndAgreesWithTheHexMesh) {
  const HexMesh m = grid(3, 2, 2);
  const HexTopology t = topology(m);
  auto im = induce_seamless_map(m, t);
  ASSERT_TRUE(im.ok()) << im.error().message;
  const ParamMesh& pm = im->map;
  EXPECT_EQ(pm.mesh.n_tets(), 24 * m.n_hexes());
  EXPECT_EQ(pm.mesh.n_vertices(), m.n_vertices() + t.n_quads() + m.n_hexes());
  EXPECT_EQ(parametric_volume(pm), Rational(m.n_hexes()));
  const ParamAnalysis pa = analyze(pm);
  EXPECT_TRUE(pa.seamless());
  EXPECT_EQ(pa.singular_edges.size(), 4u * (3 + 2 + 2));
  EXPECT_EQ(pa.singular_nodes.size(), 8u);
  EXPECT_EQ(pa.singular_links.size(), 12u);
  // Every chart is the unit cube: an integer-grid map at scale 1.
  EXPECT_TRUE(check_integer_grid_map(pm, pa).grid_ok());
}

// Round trip: a hex mesh extracted from an integer-grid map induces a map with the same
// singular structure (lengths per valence in grid units, nodes, links).
void expect_same_singular_structure(const ParamMesh& igm, const std::string& name) {
  const ParamAnalysis pa = analyze(igm);
  auto ex = extract_hex_mesh(igm, pa);
  ASSERT_TRUE(ex.ok()) << name << ": " << ex.error().message;
  const HexMesh& m = ex->mesh;
  const HexTopology t = topology(m);
  auto im = induce_seamless_map(m, t);
  ASSERT_TRUE(im.ok()) << name << ": " << im.error().message;
  const ParamAnalysis ia = analyze(im->map);
  const MapReference a = map_reference(igm, pa), b = map_reference(im->map, ia);
  EXPECT_EQ(a.singular_length, b.singular_length) << name;
  EXPECT_EQ(pa.singular_nodes.size(), ia.singular_nodes.size()) << name;
  EXPECT_EQ(pa.singular_links.size(), ia.singular_links.size()) << name;
  EXPECT_EQ(parametric_volume(im->map), a.parametric_volume) << name;
  // The hex-level graph agrees with the analysis of the induced map.
  const SingularGraph g = singular_graph(t);
  EXPECT_EQ(static_cast<std::size_t>(g.nodes), ia.singular_nodes.size()) << name;
  EXPECT_EQ(static_cast<std::size_t>(g.n_links()), ia.singular_links.size()) << name;
  EXPECT_EQ(static_cast<std::size_t>(g.n_edges()), ia.singular_edges.size()) << name;
}

TEST(HexMeshInducedMap, RoundTripOnGeneratedMaps) {
  for (int k : {3, 5}) {
    GenerateOptions g;
    g.shape = ShapeKind::Prism;
    g.prism_valence = k;
    g.resolution = 2;
    expect_same_singular_structure(scale_map(generated(g).mesh, 2), "prism-" + std::to_string(k));
  }
  expect_same_singular_structure(
      generated(polycube({{{0, 0, 0}, {3, 3, 1}}, {{0, 0, 1}, {2, 2, 2}}})).mesh, "steps");
  GenerateOptions ring;
  ring.shape = ShapeKind::Ring;
  expect_same_singular_structure(scale_map(generated(ring).mesh, 2), "ring");
}

TEST(HexMeshInducedMap, RoundTripOnDatasetIntegerGridMaps) {
  HEXQUANT_REQUIRE_DATA();
  for (const char* f : {"hand_q"}) {
    auto pm = load_param_mesh(test::data_path(std::string("mc3d-tests/") + f + ".hexex"));
    ASSERT_TRUE(pm.ok()) << pm.error().message;
    expect_same_singular_structure(*pm, f);
  }
}

// ---------------------------------------------------------------------------------------------
// Invalid input (exit code 3 in the CLI)

void expect_invalid(const HexMesh& m, const std::string& fragment) {
  const HexLocator where{"x.mesh", {}};
  auto t = build_hex_topology(m, where);
  const Error e = t.ok() ? (check_hex_geometry(m, *t, where).ok()
                                ? make_error(ErrorCode::StageFailed, "accepted")
                                : check_hex_geometry(m, *t, where).error())
                         : t.error();
  EXPECT_EQ(e.code, ErrorCode::InvalidInput) << e.message << "; expected: " << fragment;
  EXPECT_NE(e.message.find(fragment), std::string::npos) << e.message;
}

TEST(HexMeshInvalid, InvertedHexes) {
  HexMesh m = grid(2, 2, 1);
  std::swap(m.hexes[1][1], m.hexes[1][3]);  // mirror one hex (and its corner order)
  std::swap(m.hexes[1][5], m.hexes[1][7]);
  expect_invalid(m, "same orientation");
  HexMesh all = grid(1, 1, 1);
  std::swap(all.hexes[0][1], all.hexes[0][3]);
  std::swap(all.hexes[0][5], all.hexes[0][7]);
  expect_invalid(all, "corner order mirrored");
  HexMesh flat = grid(1, 1, 1);
  for (int c : {4, 5, 6, 7}) flat.vertices[flat.hexes[0][c]][2] = 0;  // all in one plane
  for (int c : {4, 5, 6, 7}) flat.vertices[flat.hexes[0][c]][0] += 0.5;
  expect_invalid(flat, "non-positive Jacobian");
  HexMesh bent = grid(1, 1, 1);
  bent.vertices[bent.hexes[0][6]] = {0.2, 0.2, 0.2};  // corner 6 pushed inside past the centre
  expect_invalid(bent, "non-positive Jacobian");
}

TEST(HexMeshInvalid, NonManifoldAndNonConforming) {
  // Two cubes sharing only an edge.
  HexMesh e = grid(2, 2, 1);
  e.hexes = {e.hexes[0], e.hexes[3]};
  expect_invalid(e, "non-manifold edge");
  // Two cubes sharing only a vertex.
  HexMesh v = grid(2, 2, 2);
  v.hexes = {v.hexes[0], v.hexes[7]};
  expect_invalid(v, "non-manifold vertex");
  // Duplicated vertices: two cubes side by side on copies of their shared quad's vertices.
  HexMesh d = grid(2, 1, 1);
  for (int c : {0, 3, 4, 7}) {  // hex 1's x = 0 side
    d.vertices.push_back(d.vertices[d.hexes[1][c]]);
    d.hexes[1][c] = d.n_vertices() - 1;
  }
  expect_invalid(d, "same position");
  // A hanging node: a coarse hex whose +y face (2 x 1) meets two quads of a 2x2 refined layer;
  // it shares the layer's corner vertices, not its quads.
  HexMesh h = grid(2, 2, 1);
  auto gid = [](int i, int j, int k) { return (k * 3 + j) * 3 + i; };
  const int base = h.n_vertices();
  h.vertices.push_back({0, -1, 0});
  h.vertices.push_back({2.2, -1, 0});
  h.vertices.push_back({0, -1, 1.5});
  h.vertices.push_back({2.2, -1, 1.5});
  h.hexes.push_back({base + 0, base + 1, gid(2, 0, 0), gid(0, 0, 0), base + 2, base + 3,
                     gid(2, 0, 1), gid(0, 0, 1)});
  expect_invalid(h, "non-manifold edge");
  // Three hexes on one quad (combinatorially).
  HexMesh three = grid(1, 1, 2);  // hexes 0 and 1 share a quad; hex 2 is glued onto it too
  std::array<int, 8> on_top = three.hexes[1];
  for (int c = 4; c < 8; ++c) {
    three.vertices.push_back(three.vertices[on_top[c]] + Vec3d{0.3, 0.2, 1.5});
    on_top[c] = three.n_vertices() - 1;
  }
  three.hexes.push_back(on_top);
  expect_invalid(three, "shared by 3 hexes");
}

// Non-positive tets of the 24-tet split with the centres at the corner averages (the split as
// the brief describes it), counted here independently of src/hexmesh/centres.cpp.
int nonpositive_average_split_tets(const HexMesh& m) {
  int n = 0;
  for (const auto& h : m.hexes) {
    Vec3d cc{0, 0, 0};
    for (int v : h) cc += m.vertices[v];
    cc = 0.125 * cc;
    for (const auto& f : kHexFace) {
      Vec3d fc{0, 0, 0};
      for (int c : f) fc += m.vertices[h[c]];
      fc = 0.25 * fc;
      for (int i = 0; i < 4; ++i)
        n += orient3d(m.vertices[h[f[i]]], m.vertices[h[f[(i + 1) % 4]]], cc, fc) == Sign::Positive
                 ? 0
                 : 1;
    }
  }
  return n;
}

TEST(HexMeshInducedMap, DistortedHexGetsItsCentresInTheKernel) {
  // Positive Jacobian determinant at all 8 corners, yet a tet of the split through the corner
  // averages is not positive (found by a random search over eighths, so every coordinate is an
  // exact double). The centres' parameters are fixed, their 3D positions are not: moved into
  // the kernel of the triangles around them, every tet is positive and the map is induced.
  HexMesh m;
  m.vertices = {{0, -0.375, 0.5}, {1.25, 0, 0},   {0.625, 1, 0},     {-0.25, 1, 0.5},
                {0, 0.625, 1.25}, {0.5, -0.5, 1}, {1, 0.625, 1.125}, {0.25, 1, 0.5}};
  m.hexes = {{0, 1, 2, 3, 4, 5, 6, 7}};
  auto t = build_hex_topology(m);
  ASSERT_TRUE(t.ok()) << t.error().message;
  ASSERT_TRUE(check_hex_geometry(m, *t).ok());
  ASSERT_GT(nonpositive_average_split_tets(m), 0);
  auto im = induce_seamless_map(m, *t, HexLocator{"x.mesh", {7}});
  ASSERT_TRUE(im.ok()) << im.error().message;
  EXPECT_GT(im->moved_centres, 0);
  const TetMesh& tm = im->map.mesh;
  ASSERT_EQ(tm.n_tets(), 24);
  for (int k = 0; k < tm.n_tets(); ++k) {
    const Tet& v = tm.tet(k);
    EXPECT_EQ(orient3d(tm.position(v[0]), tm.position(v[1]), tm.position(v[2]), tm.position(v[3])),
              Sign::Positive)
        << "tet " << k;
  }
  // The corners keep their positions; only the extra vertices may move.
  for (int v = 0; v < 8; ++v) EXPECT_EQ(tm.position(v), m.vertices[v]);
}

TEST(HexMeshInducedMap, RegularHexesKeepTheirAverageCentres) {
  const HexMesh m = grid(2, 2, 1);
  auto t = build_hex_topology(m);
  ASSERT_TRUE(t.ok());
  ASSERT_EQ(nonpositive_average_split_tets(m), 0);
  auto im = induce_seamless_map(m, *t);
  ASSERT_TRUE(im.ok()) << im.error().message;
  EXPECT_EQ(im->moved_centres, 0);
}

TEST(HexMeshInvalid, InducedMapRefusesSplitsThatAreNotPositive) {
  // A mirrored cube: every split tet is negative and no centre inside the cube's faces can
  // help (the kernel of the reversed triangles is empty).
  HexMesh m;
  for (const auto& c : kHexCorner) m.vertices.push_back({1.0 * c[0], 1.0 * c[1], -1.0 * c[2]});
  m.hexes = {{0, 1, 2, 3, 4, 5, 6, 7}};
  auto t = build_hex_topology(m);
  ASSERT_TRUE(t.ok()) << t.error().message;
  auto im = induce_seamless_map(m, *t, HexLocator{"x.mesh", {7}});
  ASSERT_FALSE(im.ok());
  EXPECT_EQ(im.error().code, ErrorCode::InvalidInput);
  EXPECT_EQ(im.error().message.rfind("x.mesh:7: hex 0: tet ", 0), 0u) << im.error().message;
  EXPECT_NE(im.error().message.find("24-tet split"), std::string::npos) << im.error().message;
}

}  // namespace
}  // namespace hexquant
