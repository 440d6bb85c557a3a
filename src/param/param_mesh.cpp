// SPDX-License-Identifier: MIT
#include <algorithm>

#include "param/param.h"

namespace hexquant {
namespace {

// A wall or feature entry that is syntactically fine but names no mesh entity: the file is
// well-formed, its content is wrong (invalid input, exit code 3), still with file:line.
Error entry_error(const std::string& source, int line, const std::string& what) {
  return make_error(ErrorCode::InvalidInput, source + ":" + std::to_string(line) + ": " + what);
}

// Closure rule A of the MC brief (§2.4): an edge with a number of feature faces other than 0 or
// 2 is a feature edge; a vertex with a number of feature edges other than 0 or 2 is a feature
// vertex.
void close_features(ParamMesh& pm) {
  const TetMesh& m = pm.mesh;
  std::vector<int> faces_at_edge(m.n_edges(), 0);
  for (int f = 0; f < m.n_faces(); ++f) {
    if (!pm.feature_face[f]) continue;
    const auto& v = m.face_vertices(f);
    for (int k = 0; k < 3; ++k) ++faces_at_edge[m.find_edge(v[k], v[(k + 1) % 3])];
  }
  for (int e = 0; e < m.n_edges(); ++e) {
    if (faces_at_edge[e] != 0 && faces_at_edge[e] != 2) pm.feature_edge[e] = 1;
  }
  std::vector<int> edges_at_vertex(m.n_vertices(), 0);
  for (int e = 0; e < m.n_edges(); ++e) {
    if (!pm.feature_edge[e]) continue;
    ++edges_at_vertex[m.edge_vertices(e)[0]];
    ++edges_at_vertex[m.edge_vertices(e)[1]];
  }
  for (int v = 0; v < m.n_vertices(); ++v) {
    if (edges_at_vertex[v] != 0 && edges_at_vertex[v] != 2) pm.feature_vertex[v] = 1;
  }
}

}  // namespace

int ParamMesh::n_walls() const {
  return static_cast<int>(std::count(wall_face.begin(), wall_face.end(), 1));
}

Result<ParamMesh> make_param_mesh(std::vector<Vec3d> positions, std::vector<Tet> tets,
                                  std::vector<Vec3Q> chart) {
  HexexFile f;
  f.positions = std::move(positions);
  f.tets = std::move(tets);
  f.params = std::move(chart);
  f.source = "<generated>";
  return make_param_mesh(std::move(f));
}

Result<ParamMesh> make_param_mesh(HexexFile file) {
  ParamMesh pm;
  pm.source = file.source;
  pm.rational_tokens = file.rational_tokens;
  if (file.params.size() != 4 * file.tets.size()) {
    return make_error(ErrorCode::InvalidInput, file.source + ": expected 4 parameters per tet");
  }
  auto mesh = TetMesh::build(std::move(file.positions), std::move(file.tets));
  if (!mesh) {
    Error e = mesh.error();
    e.message = file.source + ": " + e.message;
    return e;
  }
  pm.mesh = std::move(mesh).value();
  pm.chart = std::move(file.params);
  pm.chart_d.resize(pm.chart.size());
  for (std::size_t i = 0; i < pm.chart.size(); ++i) pm.chart_d[i] = to_double(pm.chart[i]);

  const TetMesh& m = pm.mesh;
  pm.wall_face.assign(m.n_faces(), 0);
  pm.wall_distance.assign(m.n_faces(), 0.0);
  pm.has_walls = file.has_walls;
  for (std::size_t w = 0; w < file.walls.size(); ++w) {
    const auto& v = file.walls[w].vertices;
    const int f = m.find_face(v[0], v[1], v[2]);
    const int line = w < file.wall_lines.size() ? file.wall_lines[w] : 0;
    if (f < 0) {
      return entry_error(file.source, line,
                         "wall facet " + std::to_string(v[0]) + " " + std::to_string(v[1]) + " " +
                             std::to_string(v[2]) + " is not a face of the mesh");
    }
    pm.wall_face[f] = 1;
    pm.wall_distance[f] = file.walls[w].distance;
  }

  pm.has_features = file.has_features;
  pm.feature_vertex.assign(m.n_vertices(), 0);
  pm.feature_edge.assign(m.n_edges(), 0);
  pm.feature_face.assign(m.n_faces(), 0);
  const auto& fm = file.features;
  pm.n_feature_vertices_in_file = static_cast<int>(fm.vertices.size());
  pm.n_feature_edges_in_file = static_cast<int>(fm.edges.size());
  pm.n_feature_faces_in_file = static_cast<int>(fm.faces.size());
  for (std::size_t i = 0; i < fm.vertices.size(); ++i) {
    const int v = fm.vertices[i];
    if (m.vertex_tets(v).empty()) {
      return entry_error(file.source, file.feature_vertex_lines[i],
                         "feature vertex " + std::to_string(v) + " is not used by any tet");
    }
    pm.feature_vertex[v] = 1;
  }
  for (std::size_t i = 0; i < fm.edges.size(); ++i) {
    const int e = m.find_edge(fm.edges[i][0], fm.edges[i][1]);
    if (e < 0) {
      return entry_error(file.source, file.feature_edge_lines[i],
                         "feature edge " + std::to_string(fm.edges[i][0]) + " " +
                             std::to_string(fm.edges[i][1]) + " is not an edge of the mesh");
    }
    pm.feature_edge[e] = 1;
  }
  for (std::size_t i = 0; i < fm.faces.size(); ++i) {
    const auto& v = fm.faces[i];
    const int f = m.find_face(v[0], v[1], v[2]);
    if (f < 0) {
      return entry_error(file.source, file.feature_face_lines[i],
                         "feature face " + std::to_string(v[0]) + " " + std::to_string(v[1]) + " " +
                             std::to_string(v[2]) + " is not a face of the mesh");
    }
    pm.feature_face[f] = 1;
  }
  if (pm.has_features) close_features(pm);
  return pm;
}

Result<ParamMesh> load_param_mesh(const std::string& path) {
  auto file = read_hexex(path);
  if (!file) return file.error();
  return make_param_mesh(std::move(file).value());
}

HexexFile to_hexex(const ParamMesh& pm) {
  HexexFile f;
  const TetMesh& m = pm.mesh;
  f.source = pm.source;
  f.positions = m.positions();
  f.tets = m.tets();
  f.params = pm.chart;
  f.rational_tokens = pm.rational_tokens;
  f.has_walls = pm.has_walls;
  for (int fc = 0; fc < m.n_faces(); ++fc) {
    if (!pm.wall_face[fc]) continue;
    f.walls.push_back({m.face_vertices(fc), pm.wall_distance[fc]});
  }
  f.has_features = pm.has_features;
  if (pm.has_features) {
    for (int v = 0; v < m.n_vertices(); ++v)
      if (pm.feature_vertex[v]) f.features.vertices.push_back(v);
    for (int e = 0; e < m.n_edges(); ++e)
      if (pm.feature_edge[e]) f.features.edges.push_back(m.edge_vertices(e));
    for (int fc = 0; fc < m.n_faces(); ++fc)
      if (pm.feature_face[fc]) f.features.faces.push_back(m.face_vertices(fc));
  }
  return f;
}

HexexFile to_hexex(ParamMesh&& pm) {
  std::vector<Vec3Q> chart = std::move(pm.chart);
  pm.chart.clear();
  HexexFile f = to_hexex(static_cast<const ParamMesh&>(pm));
  f.params = std::move(chart);
  return f;
}

}  // namespace hexquant
