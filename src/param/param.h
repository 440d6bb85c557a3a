// SPDX-License-Identifier: MIT
// Stage 1, input: a tet mesh with a per-tet-corner parametrization, and its exact derived
// structure: transitions (paper Def. 1/2), tet orientation (eq. 1), singular edges, nodes and
// links (Def. 5), boundary alignment, features and walls.
//
// Requires: a HexexFile (io/hexex.h). Produces: ParamMesh (immutable) and ParamAnalysis.
#pragma once

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/error.h"
#include "core/octahedral.h"
#include "core/rational.h"
#include "io/hexex.h"
#include "mesh/tet_mesh.h"

namespace hexquant {

/// Tet mesh + parametrization + the optional wall and feature marks of the file.
struct ParamMesh {
  TetMesh mesh;
  std::vector<Vec3Q> chart;    // 4 per tet: chart[4t + i] = parameter of local vertex i of tet t
  std::vector<Vec3d> chart_d;  // double copy, for geometry only (never for topology)
  bool rational_tokens = false;

  bool has_walls = false;
  std::vector<char> wall_face;         // per face
  std::vector<double> wall_distance;   // per face (0 where not a wall)
  bool has_features = false;
  std::vector<char> feature_vertex, feature_edge, feature_face;  // per entity, after closure
  int n_feature_vertices_in_file = 0, n_feature_edges_in_file = 0, n_feature_faces_in_file = 0;
  std::string source;  // file name, for messages

  const Vec3Q& param(int t, int i) const { return chart[4 * static_cast<std::size_t>(t) + i]; }
  const Vec3d& param_d(int t, int i) const { return chart_d[4 * static_cast<std::size_t>(t) + i]; }
  /// Parameter of vertex v in the chart of tet t (v must be a vertex of t).
  const Vec3Q& param_of(int t, int v) const { return param(t, mesh.local_vertex(t, v)); }
  int n_walls() const;
};

/// Builds the topology and maps walls and features onto mesh entities. Fails with
/// InvalidInput ("file:line: ...") for wall or feature entries that are not mesh entities, and
/// for non-manifold or inconsistently oriented meshes.
Result<ParamMesh> make_param_mesh(HexexFile file);
/// read_hexex + make_param_mesh.
Result<ParamMesh> load_param_mesh(const std::string& path);
/// Builds a ParamMesh from raw arrays (generators); walls/features left empty.
Result<ParamMesh> make_param_mesh(std::vector<Vec3d> positions, std::vector<Tet> tets,
                                  std::vector<Vec3Q> chart);
/// Converts back to file content (for writing).
HexexFile to_hexex(const ParamMesh& pm);
/// Same, moving the chart out of `pm` instead of copying it (its rationals are most of the memory).
HexexFile to_hexex(ParamMesh&& pm);

/// Singularity classification of one edge.
struct EdgeInfo {
  /// Total parametric dihedral angle around the edge in quarter turns (interior regular: 4,
  /// boundary regular: 2), decided exactly; 0 if it cannot be decided (inverted or degenerate tets
  /// around the edge, or a non-seamless face on it, or an unaligned configuration).
  std::int8_t quarter_turns = 0;
  /// Parametric direction axis (0..2) in the chart of mesh.edge_tets(e)[0] if the edge is
  /// axis-aligned in every incident tet, else -1.
  std::int8_t axis = -1;
  bool boundary = false;
  bool singular = false;
  /// Rotation of the holonomy (composed transitions around an interior edge) is the identity.
  bool identity_holonomy = true;
};

/// A singular link at the tet-mesh level: a maximal chain of singular edges joined at vertices
/// with exactly two singular edges (Def. 5); ends at singular nodes or forms a cycle.
struct SingularLinkPath {
  std::vector<int> edges;     // in order
  std::vector<int> vertices;  // edges.size() + 1 entries; first == last for a cycle
  bool cyclic = false;
  bool boundary = false;  // made of boundary edges
  int quarter_turns = 0;  // of its first edge
};

struct AnalyzeOptions {
  bool compute_singularities = true;
};

/// Exact derived structure of a ParamMesh.
struct ParamAnalysis {
  // Transitions: face f maps the chart of halfface_tet(2f) into the chart of halfface_tet(2f+1).
  std::vector<std::int8_t> face_rotation;  // rotation index, -1 if no rigid Oct transition exists
  std::unordered_map<int, Transition> transitions;  // non-identity ones only
  std::vector<int> non_seamless_faces;
  /// Transition of half-face h (maps chart of h's tet into the chart of the opposite tet).
  Transition transition(int h) const;
  Rotation rotation(int h) const;

  // Tets.
  std::vector<std::int8_t> param_sign;  // exact sign of det J_t (eq. 1)
  std::vector<std::int8_t> geom_sign;   // exact sign of the 3D volume
  int inverted_tets = 0, degenerate_tets = 0;        // parametric
  int inverted_3d_tets = 0, degenerate_3d_tets = 0;  // geometric
  double parametric_volume = 0;  // sum of parametric tet volumes (double; a measurement)

  // Boundary.
  std::vector<std::int8_t> boundary_face_axis;  // per face: constant axis, -1 if unaligned/interior
  std::vector<int> unaligned_boundary_faces;

  // Singularities.
  std::vector<EdgeInfo> edges;
  std::vector<int> singular_edges;
  std::vector<int> unaligned_singular_edges;    // singular but not axis-aligned in every tet
  std::vector<int> undecided_edges;             // quarter_turns could not be decided
  std::vector<int> singular_degree;             // per vertex: number of singular edges
  std::vector<int> singular_nodes;              // vertices with 1 or >= 3 singular edges
  std::vector<SingularLinkPath> singular_links;
  int non_identity_transitions() const { return static_cast<int>(transitions.size()); }
  bool seamless() const { return non_seamless_faces.empty(); }
};

ParamAnalysis analyze(const ParamMesh& pm, const AnalyzeOptions& options = {});

/// Computes the transition of one interior face exactly; returns false if no rotation of Oct
/// with one translation maps all three corners (the face is not seamless).
bool face_transition(const ParamMesh& pm, int f, Transition& out);

}  // namespace hexquant
