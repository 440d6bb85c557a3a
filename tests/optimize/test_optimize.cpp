// SPDX-License-Identifier: MIT
// The geometry stage on hex meshes with known answers (hexopt.md §8 steps 3-6, 8).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "optimize/fixtures.h"

namespace hexquant {
namespace {

using test::expect_invariants;
using test::grid_mesh;
using test::grid_vertex;

int count_positive(const HexMesh& m) {
  int n = 0;
  for (char p : test::positive_hexes(m)) n += p;
  return n;
}

TEST(Optimize, InteriorVertexMovedThroughItsNeighbours) {
  const HexMesh grid = grid_mesh(3, 3, 3);
  const SurfaceReference ref = surface_reference_of(grid);
  EXPECT_EQ(ref.n_patches, 6);
  EXPECT_EQ(ref.n_curves, 12);
  EXPECT_EQ(ref.corners.size(), 8u);
  HexMesh m = grid;
  const int v = grid_vertex(3, 3, 1, 1, 1);
  m.vertices[v] += Vec3d{0.9, 0.9, 0.9};
  ASSERT_LT(count_positive(m), m.n_hexes());
  auto r = optimize_hex_mesh(m, ref);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(count_positive(r->mesh), r->mesh.n_hexes());
  EXPECT_EQ(r->report.after.certified, r->mesh.n_hexes());
  EXPECT_TRUE(r->report.unfixed.empty());
  EXPECT_GT(r->report.before.corner_negative, 0);
  EXPECT_EQ(r->report.after.corner_negative, 0);
  // The vertex returns towards its grid position (targets are the hexes' own mean edge lengths,
  // so the grid is a fixed point, not the unique minimizer of one round).
  EXPECT_LT(norm(r->mesh.vertices[v] - grid.vertices[v]), 0.3);  // from 1.56
  EXPECT_GT(r->report.after.quality.min_sj, 0.9);
  expect_invariants(m, *r, ref);
}

TEST(Optimize, RandomInteriorPerturbationsAreUntangled) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.75, 0.75);
  int untangled = 0, tangled = 0;
  for (int trial = 0; trial < 6; ++trial) {
    const HexMesh grid = grid_mesh(4, 4, 3);
    const SurfaceReference ref = surface_reference_of(grid);
    HexMesh m = grid;
    const auto bnd = test::boundary_vertices(grid);
    std::vector<char> is_b(m.n_vertices(), 0);
    for (int b : bnd) is_b[b] = 1;
    for (int v = 0; v < m.n_vertices(); ++v)
      if (!is_b[v]) m.vertices[v] += Vec3d{u(rng), u(rng), u(rng)};
    if (count_positive(m) == m.n_hexes()) continue;
    ++tangled;
    auto r = optimize_hex_mesh(m, ref);
    ASSERT_TRUE(r.ok());
    untangled += count_positive(r->mesh) == r->mesh.n_hexes();
    expect_invariants(m, *r, ref);
  }
  EXPECT_GT(tangled, 0);
  EXPECT_EQ(untangled, tangled);
}

// Free sets larger than max_part_vertices are untangled part by part (block Gauss-Seidel, what
// keeps the stage linear in hexes): with parts of at most 8 vertices every hex still ends
// positive and every invariant holds.
TEST(Optimize, SplitFreeSetsAreUntangledPartByPart) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.75, 0.75);
  int untangled = 0, tangled = 0;
  for (int trial = 0; trial < 6; ++trial) {
    const HexMesh grid = grid_mesh(5, 4, 4);
    const SurfaceReference ref = surface_reference_of(grid);
    HexMesh m = grid;
    const auto bnd = test::boundary_vertices(grid);
    std::vector<char> is_b(m.n_vertices(), 0);
    for (int b : bnd) is_b[b] = 1;
    for (int v = 0; v < m.n_vertices(); ++v)
      if (!is_b[v]) m.vertices[v] += Vec3d{u(rng), u(rng), u(rng)};
    if (count_positive(m) == m.n_hexes()) continue;
    ++tangled;
    OptimizeOptions o;
    o.max_part_vertices = 8;
    auto r = optimize_hex_mesh(m, ref, o);
    ASSERT_TRUE(r.ok());
    untangled += count_positive(r->mesh) == r->mesh.n_hexes();
    expect_invariants(m, *r, ref);
  }
  EXPECT_GT(tangled, 0);
  EXPECT_EQ(untangled, tangled);
}

TEST(Optimize, BoundaryVerticesSlideOnTheSurface) {
  // Move boundary vertices within their box face (and feature vertices along their box edge):
  // the surface is unchanged, hexes near the boundary fold.
  const HexMesh grid = grid_mesh(4, 3, 3);
  const SurfaceReference ref = surface_reference_of(grid);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-0.9, 0.9);
  HexMesh m = grid;
  for (int k = 0; k <= 3; ++k)
    for (int j = 0; j <= 3; ++j)
      for (int i = 0; i <= 4; ++i) {
        const bool bi = i == 0 || i == 4, bj = j == 0 || j == 3, bk = k == 0 || k == 3;
        const int n_on = bi + bj + bk;
        if (n_on == 0 || n_on == 3) continue;  // interior or corner
        Vec3d& p = m.vertices[grid_vertex(4, 3, i, j, k)];
        if (!bi) p[0] += u(rng);
        if (!bj) p[1] += u(rng);
        if (!bk) p[2] += u(rng);
      }
  ASSERT_LT(count_positive(m), m.n_hexes());
  auto r = optimize_hex_mesh(m, ref);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(count_positive(r->mesh), r->mesh.n_hexes());
  EXPECT_GT(r->report.feature_vertices, 0);
  EXPECT_EQ(r->report.corner_vertices, 8);
  EXPECT_EQ(r->report.off_surface_vertices, 0);
  EXPECT_LE(r->report.after.max_surface_distance, 1e-9);
  expect_invariants(m, *r, ref);
}

TEST(Optimize, BriefHexEmbeddedInAMeshEndsCertified) {
  // hexopt.md §2.3's hex (corners positive, negative inside) as the centre of a 3x3x3 grid of
  // edge 2, scaled into the centre cell; the boundary is far away.
  const double pts[8][3] = {{-.6, .4, -.3}, {1.2, -.5, 0}, {1.2, .2, -.5}, {.7, .9, .6},
                            {.1, -.2, .9},  {.9, 0, 1.2},  {1, 1.4, 1},    {-.3, 1.1, .9}};
  const HexMesh grid = grid_mesh(3, 3, 3, 2.0);
  const SurfaceReference ref = surface_reference_of(grid);
  HexMesh m = grid;
  const int centre = 13;  // hex (1, 1, 1)
  for (int c = 0; c < 8; ++c)
    m.vertices[m.hexes[centre][c]] =
        Vec3d{2 + 1.1 * pts[c][0], 2 + 1.1 * pts[c][1], 2 + 1.1 * pts[c][2]};
  EXPECT_NE(certify_hex(hex_corners(m, centre)).status, HexValidity::Valid);
  auto r = optimize_hex_mesh(m, ref);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(certify_hex(hex_corners(r->mesh, centre)).status, HexValidity::Valid);
  EXPECT_EQ(r->report.after.certified, r->mesh.n_hexes());
  expect_invariants(m, *r, ref);
}

TEST(Optimize, FlatAngleHexesAreReportedNotHidden) {
  // Three hexes covering [0,2]^2 x [0,1]: an L of unit cubes whose concave vertex is moved to the
  // outer corner (2,2), so two hexes have two faces on one side of the box (a 180-degree angle at
  // (2,1) and (1,2)). No motion on the surface fixes them.
  HexMesh m;
  const double xy[8][2] = {{0, 0}, {1, 0}, {2, 0}, {0, 1}, {2, 2}, {2, 1}, {0, 2}, {1, 2}};
  for (int z = 0; z < 2; ++z)
    for (const auto& p : xy) m.vertices.push_back({p[0], p[1], 1.0 * z});
  auto hex = [&](int a, int b, int c, int d) {
    m.hexes.push_back({a, b, c, d, a + 8, b + 8, c + 8, d + 8});
  };
  hex(0, 1, 4, 3);  // C0: (0,0) (1,0) (2,2) (0,1)
  hex(1, 2, 5, 4);  // C1: (1,0) (2,0) (2,1) (2,2)
  hex(3, 4, 7, 6);  // C2: (0,1) (2,2) (1,2) (0,2)
  const SurfaceReference ref = surface_reference_of(grid_mesh(2, 2, 1));
  auto r = optimize_hex_mesh(m, ref);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->report.unfixed.size(), 2u);
  for (const auto& u : r->report.unfixed) {
    EXPECT_TRUE(u.hex == 1 || u.hex == 2);
    EXPECT_EQ(u.reason, "flat_angle");
  }
  expect_invariants(m, *r, ref);
}

TEST(Optimize, PositiveMeshStaysPositiveAndDoesNotGetWorse) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  const HexMesh grid = grid_mesh(4, 4, 4);
  const SurfaceReference ref = surface_reference_of(grid);
  HexMesh m = grid;
  const auto bnd = test::boundary_vertices(grid);
  std::vector<char> is_b(m.n_vertices(), 0);
  for (int b : bnd) is_b[b] = 1;
  for (int v = 0; v < m.n_vertices(); ++v)
    if (!is_b[v]) m.vertices[v] += Vec3d{u(rng), u(rng), u(rng)};
  ASSERT_EQ(count_positive(m), m.n_hexes());
  auto r = optimize_hex_mesh(m, ref);
  ASSERT_TRUE(r.ok());
  EXPECT_GE(r->report.after.quality.min_sj, r->report.before.quality.min_sj);
  EXPECT_GE(r->report.after.quality.mean_sj, r->report.before.quality.mean_sj);
  expect_invariants(m, *r, ref);
}

TEST(Optimize, RejectsUnusableInput) {
  const HexMesh grid = grid_mesh(1, 1, 1);
  const SurfaceReference ref = surface_reference_of(grid);
  HexMesh empty;
  EXPECT_FALSE(optimize_hex_mesh(empty, ref).ok());
  HexMesh bad = grid;
  bad.hexes[0][3] = 99;
  EXPECT_FALSE(optimize_hex_mesh(bad, ref).ok());
  HexMesh nan = grid;
  nan.vertices[0][0] = std::nan("");
  EXPECT_FALSE(optimize_hex_mesh(nan, ref).ok());
}

}  // namespace
}  // namespace hexquant

namespace hexquant {
namespace {

/// A box [0,4]^2 x [0, H(x,y)] under a dome H = 2 + 0.8 sin(pi x / 4) sin(pi y / 4), meshed by
/// an n x n x n/2 grid of edge 4/n, with every vertex at its grid position lifted by z H / 2.
/// The same map on a 4x finer grid gives the reference surface: the coarse mesh's boundary
/// vertices lie exactly on it, its bilinear quads cut the dome's curvature (chord error).
HexMesh dome_mesh(int n) {
  HexMesh m = test::grid_mesh(n, n, n / 2, 4.0 / n);
  for (Vec3d& p : m.vertices)
    p[2] *= (2 + 0.8 * std::sin(M_PI * p[0] / 4) * std::sin(M_PI * p[1] / 4)) / 2;
  return m;
}

TEST(OptimizeBoundary, UntanglingDoesNotMakeHausdorffOrVolumeWorse) {
  // Top vertices slid along the dome (to another reference vertex) fold hexes under
  // them; untangling must move boundary vertices, and the recovery must then leave the Hausdorff
  // distance and the volume error no worse than the input's, measured independently
  // (measure_geometry), or name the vertices positivity holds off the budget.
  const HexMesh fine = dome_mesh(16);
  const SurfaceReference ref = surface_reference_of(fine);
  std::mt19937 rng(21);
  // Shifts by whole cells of the reference grid, so the moved vertex is a reference vertex.
  std::uniform_int_distribution<int> u(-3, 3);
  std::uniform_int_distribution<int> pick(1, 3);
  int boundary_moved = 0, within = 0, trials = 0;
  for (int trial = 0; trial < 5; ++trial) {
    const HexMesh grid = dome_mesh(4);
    HexMesh m = grid;
    for (int k = 0; k < 2; ++k) {
      const int i = pick(rng), j = pick(rng);
      Vec3d& p = m.vertices[test::grid_vertex(4, 4, i, j, 2)];
      p[0] += 0.25 * u(rng);
      p[1] += 0.25 * u(rng);
      p[2] = 2 + 0.8 * std::sin(M_PI * p[0] / 4) * std::sin(M_PI * p[1] / 4);
    }
    if (count_positive(m) == m.n_hexes()) continue;
    ++trials;
    auto r = optimize_hex_mesh(m, ref);
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(count_positive(r->mesh), r->mesh.n_hexes());
    expect_invariants(m, *r, ref);
    const GeometryStats in = measure_geometry(m, ref), out = measure_geometry(r->mesh, ref);
    const auto bnd = test::boundary_vertices(m);
    for (int v : bnd) boundary_moved += !(r->mesh.vertices[v] == m.vertices[v]);
    const double slack = 0.02 * in.hausdorff + 1e-4 * ref.diagonal();
    if (r->report.quads_over_budget == 0) {
      ++within;
      EXPECT_LE(out.hausdorff, in.hausdorff + slack) << "trial " << trial;
      EXPECT_TRUE(r->report.positivity_limited_vertices.empty());
    } else {
      EXPECT_FALSE(r->report.positivity_limited_vertices.empty());
    }
    EXPECT_LE(std::fabs(out.volume - ref.volume), std::fabs(in.volume - ref.volume) + 1e-12)
        << "trial " << trial;
    EXPECT_FALSE(r->report.volume_error_grew);
  }
  EXPECT_GE(trials, 3);
  EXPECT_GT(boundary_moved, 0);
  EXPECT_GE(within, trials - 1);
}

}  // namespace
}  // namespace hexquant
