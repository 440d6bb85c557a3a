// SPDX-License-Identifier: MIT
// Stage: hex-mesh input (paper Sec. 1.1 and 7.2.1). A valid hex mesh induces a seamless map by
// sending every hex to the unit cube; its base complex (the coarsest conforming partition into
// m x n x o blocks) measures how block-structured it is.
//
// Requires: a HexMesh (mesh/hex_mesh.h), e.g. as read by io/hex_mesh_io.h.
// Produces: HexTopology (quads, edges, valences) after exact validity checks (manifold,
//   conforming, every hex positive), the induced seamless map as an exact ParamMesh (24 tets per
//   hex, checked against the hex mesh's own irregular edges), the BaseComplex (separatrix quads,
//   blocks, each block's extents checked independently) and the singular graph of a hex mesh.
#pragma once

#include <array>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "core/error.h"
#include "mesh/hex_mesh.h"
#include "param/param.h"

namespace hexquant {

/// Local faces of a hex in HexMesh order, face 2a+s on the side s of local axis a (-u, +u, -v,
/// +v, -w, +w), as corner cycles whose right-hand normal points out of the hex.
inline constexpr int kHexFace[6][4] = {{0, 4, 7, 3}, {1, 2, 6, 5}, {0, 1, 5, 4},
                                       {3, 7, 6, 2}, {0, 3, 2, 1}, {4, 5, 6, 7}};
/// Local edges: 4 along each axis (edge 4a+j runs along axis a, from the corner with local
/// coordinate 0 to the one with 1 on that axis).
inline constexpr int kHexEdge[12][2] = {{0, 1}, {3, 2}, {4, 5}, {7, 6}, {0, 3}, {1, 2},
                                        {4, 7}, {5, 6}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};

/// Where a hex came from, for messages ("file:line: hex 12 ...").
struct HexLocator {
  std::string source;          // file name; empty: messages say "hex mesh"
  std::vector<int> hex_lines;  // 1-based line of each hex, may be empty
  std::string at(int hex) const;
};

/// Combinatorics of a valid hex mesh.
struct HexTopology {
  std::vector<std::array<int, 6>> hex_quad;       // quad of each local face
  std::vector<std::array<int, 12>> hex_edge;      // edge of each local edge
  std::vector<std::array<int, 4>> quad_vertices;  // outward cycle of quad_hex[q][0]'s face
  std::vector<std::array<int, 2>> quad_hex;       // 6 * hex + local face; [1] = -1 on the boundary
  std::vector<std::array<int, 2>> edge_vertices;  // ascending
  std::vector<int> edge_hex_offset, edge_hexes;   // CSR: the hexes around each edge
  std::vector<int> edge_quad_offset, edge_quads;  // CSR: the quads around each edge
  std::vector<char> edge_boundary;
  std::vector<char> vertex_used;
  int unused_vertices = 0;

  int n_quads() const { return static_cast<int>(quad_vertices.size()); }
  int n_edges() const { return static_cast<int>(edge_vertices.size()); }
  bool boundary_quad(int q) const { return quad_hex[q][1] < 0; }
  /// Number of hexes around edge e.
  int valence(int e) const { return edge_hex_offset[e + 1] - edge_hex_offset[e]; }
  /// Irregular: interior edges with valence != 4, boundary edges with valence != 2.
  bool singular(int e) const { return valence(e) != (edge_boundary[e] ? 2 : 4); }
};

/// Builds the topology and refuses (ErrorCode::InvalidInput, naming the elements and the file
/// line) meshes that are not combinatorially valid hex meshes: corner indices out of range or
/// repeated, a quad in more than two hexes, two hexes sharing a quad with equal orientation (one
/// inverted) or with a different cycle (twisted), a non-manifold edge or vertex (hexes around it
/// not face-connected, boundary not a closed 2-manifold around it; this is how hanging nodes on
/// shared vertices show).
Result<HexTopology> build_hex_topology(const HexMesh& m, const HexLocator& where = {});

/// The geometric validity of an input hex mesh (ErrorCode::InvalidInput): no two used vertices
/// at the same position (duplicated vertices, the other sign of a non-conforming mesh) and a
/// positive Jacobian determinant at each of the 8 corners of every hex (exact orient3d).
Result<bool> check_hex_geometry(const HexMesh& m, const HexTopology& topo,
                                const HexLocator& where = {});

/// The seamless map induced by a hex mesh (Sec. 1.1): every hex is its own chart, the unit cube,
/// split into 24 tets (corner, corner, cell centre, face centre for each of the 4 edges of each
/// face); face and cell centres sit at the bilinear/trilinear centres (averages of the corners),
/// except in a hex where that split has a tet that is not positive: there the centres move into
/// the kernel of the triangles around them (their parameters stay 1/2; only 3D changes).
/// The split needs no agreement between neighbours, and parameters are exact (0, 1/2, 1), so the
/// transitions across every quad are exactly the cube-group rotation plus integer translation
/// given by the shared corners.
struct InducedMap {
  ParamMesh map;
  std::vector<int> hex_vertex_of;  // tet-mesh vertex -> hex-mesh vertex (-1 for centres)
  int face_centre_offset = 0;      // tet vertex of quad q's centre: face_centre_offset + q
  int cell_centre_offset = 0;      // tet vertex of hex h's centre: cell_centre_offset + h
  int moved_centres = 0;           // centres moved off the corner average (see below)
};
/// Builds the map and checks it: every tet positive in 3D (exact; else InvalidInput naming the
/// hex), and the exact analysis must find the map seamless with every tet positive and singular
/// edges exactly the hex mesh's irregular edges with their valences (else StageFailed).
Result<InducedMap> induce_seamless_map(const HexMesh& m, const HexTopology& topo,
                                       const HexLocator& where = {});

/// The base complex: separatrix quads traced from every irregular edge through regular interior
/// edges (to the opposite quad) until the boundary, plus the boundary; blocks are the connected
/// components of hexes across the remaining quads.
struct BaseComplex {
  std::vector<char> separatrix_quad;  // per quad (boundary quads included)
  int interior_separatrix_quads = 0;
  int blocks = 0;
  std::vector<int> hex_block;  // block id of every hex, 0..blocks-1
  /// Extents (m, n, o) of each block, found by an independent walk that lays the block out on
  /// the integer lattice; {0, 0, 0} if the block is not a box (e.g. it closes up on itself).
  std::vector<std::array<int, 3>> block_extents;
  int non_box_blocks = 0;
};
BaseComplex base_complex(const HexMesh& m, const HexTopology& topo);

/// The irregular edges of a hex mesh as a graph (Def. 5 at the hex level): nodes are vertices
/// with 1 or >= 3 irregular edges; links are maximal chains through the other vertices.
struct SingularGraph {
  std::map<std::pair<bool, int>, int> edges;  // (boundary, valence) -> irregular edges
  int nodes = 0;
  /// (boundary, valence, cyclic) -> links; a link's valence is that of its first edge and
  /// `mixed_links` counts links whose valence changes along the chain.
  std::map<std::tuple<bool, int, bool>, int> links;
  int mixed_links = 0;
  int n_links() const;
  int n_edges() const;
  /// Same nodes and links (by boundary, valence, cyclic): the structure a re-quantization must
  /// keep. Edge counts are link lengths in hexes, which a new quantization changes.
  bool same_structure(const SingularGraph& o) const {
    return nodes == o.nodes && links == o.links && mixed_links == o.mixed_links;
  }
};
SingularGraph singular_graph(const HexTopology& topo);
std::string to_string(const SingularGraph& g);

}  // namespace hexquant
