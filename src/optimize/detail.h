// SPDX-License-Identifier: MIT
// Internal to the optimize stage: hex-mesh adjacency, the projection onto the input surface,
// vertex classification (hexopt.md §4) and the exact invariants.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "extract/distance.h"
#include "optimize/optimize.h"

namespace hexquant::optimize_detail {

using extract_detail::ClosestPoint;
using extract_detail::TriangleTree;
using Hex = std::array<Vec3d, 8>;

// Quad faces of a hex in HexMesh (VTK) order, outward normals.
inline constexpr int kHexQuad[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                       {3, 7, 6, 2}, {0, 4, 7, 3}, {1, 2, 6, 5}};
inline constexpr int kHexEdge[12][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6},
                                        {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};

/// Adjacency of a hex mesh.
struct HexTopology {
  std::vector<std::array<int, 4>> boundary_quads;  // outward cycles
  std::vector<int> boundary_quad_hex;
  std::vector<char> boundary_vertex;
  std::vector<std::array<int, 2>> edges;               // unique, a < b
  std::vector<int> edge_hexes;                         // hexes around each edge
  std::vector<char> edge_boundary;                     // on a boundary quad
  std::vector<int> hex_offset, vertex_hexes;           // CSR: hexes of vertex v
  std::vector<int> neighbor_offset, vertex_neighbors;  // CSR: edge neighbours of v
  /// Boundary edges with != 2 hexes at v ("crease" edges of the hex boundary).
  std::vector<int> crease_degree;
  int n_vertices() const { return static_cast<int>(boundary_vertex.size()); }
  std::pair<const int*, const int*> hexes_of(int v) const {
    return {vertex_hexes.data() + hex_offset[v], vertex_hexes.data() + hex_offset[v + 1]};
  }
  std::pair<const int*, const int*> neighbors_of(int v) const {
    return {vertex_neighbors.data() + neighbor_offset[v],
            vertex_neighbors.data() + neighbor_offset[v + 1]};
  }
};
HexTopology hex_topology(const HexMesh& m);

enum class VertexKind : std::int8_t {
  Interior,  // free in 3D
  Surface,   // on a patch: slides in its tangent plane, reprojected onto the patch
  Feature,   // on a feature curve: slides along it, reprojected onto the curve
  Corner,    // a feature corner of the input: fixed
  Fixed,     // fixed for another reason (hex-structure corner with no input corner)
};
const char* to_string(VertexKind k);

struct VertexClass {
  VertexKind kind = VertexKind::Interior;
  int patch = -1, curve = -1;
};

/// Closest points on the input surface, per patch and per curve (hexopt.md §4: never the global
/// nearest point during optimization, which jumps across thin walls and features).
class SurfaceProjector {
 public:
  explicit SurfaceProjector(const SurfaceReference& ref);
  const SurfaceReference& reference() const { return ref_; }
  ClosestPoint on_patch(int patch, const Vec3d& p) const;
  ClosestPoint on_curve(int curve, const Vec3d& p) const;  // triangle = curve edge index
  ClosestPoint on_boundary(const Vec3d& p) const;          // any boundary triangle
  ClosestPoint on_interior_feature(const Vec3d& p) const;  // any interior feature triangle
  ClosestPoint on_any_curve(const Vec3d& p) const;         // triangle = curve edge index
  ClosestPoint on_corner(const Vec3d& p) const;            // triangle = index into corners
  Vec3d triangle_normal(int t) const;                      // unit
  Vec3d curve_direction(int edge) const;                   // unit
  const std::vector<std::array<Vec3d, 3>>& boundary_triangles() const { return boundary_tris_; }
  const TriangleTree& boundary_tree() const { return boundary_; }
  /// The boundary soup's star data for hausdorff_quads, built on first use (once per stage run:
  /// building it sorts every boundary corner, too much for each of many per-quad measurements).
  const extract_detail::TriangleStars& boundary_stars() const {
    if (!stars_) stars_ = extract_detail::triangle_stars(boundary_tris_);
    return *stars_;
  }

 private:
  const SurfaceReference& ref_;
  std::vector<TriangleTree> patch_trees_, curve_trees_;
  TriangleTree boundary_, interior_, curves_, corners_;
  std::vector<std::array<Vec3d, 3>> boundary_tris_;
  mutable std::shared_ptr<const extract_detail::TriangleStars> stars_;
};

/// Classifies every hex vertex (hexopt.md §4). Hex boundary vertices: Corner within `tol` of an
/// input corner, else Feature within `tol` of a curve, else Fixed at a corner of the hex
/// boundary's crease structure (crease degree not 0 or 2), else Feature on the nearest curve for
/// crease degree 2 (if one is within half the shortest incident edge; Fixed otherwise), else
/// Surface on the patch of the nearest boundary triangle. Interior vertices within `tol` of an
/// interior feature face or curve are constrained to it.
std::vector<VertexClass> classify_vertices(const HexMesh& m, const HexTopology& topo,
                                           const SurfaceProjector& proj, double tol);

/// The closest point on the entity a vertex is constrained to (the vertex itself if free/fixed).
ClosestPoint project(const SurfaceProjector& proj, const VertexClass& c, const Vec3d& p);

/// Exact squared distance from p to the closed triangle (a, b, c), compared with tol2:
/// true iff dist^2 <= tol2 (all in rationals; degenerate triangles handled).
bool within_distance_exact(const Vec3d& p, const Vec3d& a, const Vec3d& b, const Vec3d& c,
                           double tol2);

/// Per-hex status used by the invariants: 2 = certified valid, 1 = corners positive only,
/// 0 = not positive.
std::vector<std::int8_t> hex_status(const HexMesh& m, int certificate_depth);
std::int8_t hex_status_of(const Hex& x, int certificate_depth);

}  // namespace hexquant::optimize_detail
