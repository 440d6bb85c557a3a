// SPDX-License-Identifier: MIT
#include "generate/builder.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/predicates.h"

namespace hexquant::gen {

void MeshBuilder::add_cell(const std::array<int, 8>& vertex, const std::array<Vec3Q, 8>& param) {
  // The Kuhn tet of the axis order (p0, p1, p2) walks 0 -> e_p0 -> e_p0 + e_p1 -> 7; its
  // determinant det(e_p0, e_p1, e_p2) is the parity of the permutation, so odd permutations swap
  // their last two corners to stay positive.
  static constexpr int kPerm[6][3] = {{0, 1, 2}, {1, 2, 0}, {2, 0, 1},   // even
                                      {0, 2, 1}, {2, 1, 0}, {1, 0, 2}};  // odd
  for (int k = 0; k < 6; ++k) {
    const int c1 = 1 << kPerm[k][0];
    const int c2 = c1 | (1 << kPerm[k][1]);
    std::array<int, 4> corner = {0, c1, c2, 7};
    if (k >= 3) std::swap(corner[2], corner[3]);
    Tet t;
    for (int i = 0; i < 4; ++i) {
      t[i] = vertex[corner[i]];
      chart.push_back(param[corner[i]]);
    }
    tets.push_back(t);
  }
}

std::array<Vec3Q, 8> cell_params(const Vec3Q& lo, const Vec3Q& size) {
  std::array<Vec3Q, 8> p;
  for (int c = 0; c < 8; ++c) {
    for (int a = 0; a < 3; ++a) p[c][a] = ((c >> a) & 1) ? Rational(lo[a] + size[a]) : lo[a];
  }
  return p;
}

namespace {

bool all_positive_3d(const TetMesh& m, const std::vector<Vec3d>& pos, int v) {
  for (int t : m.vertex_tets(v)) {
    const Tet& tv = m.tet(t);
    if (orient3d(pos[tv[0]], pos[tv[1]], pos[tv[2]], pos[tv[3]]) != Sign::Positive) return false;
  }
  return true;
}

// Moves interior vertices in a fixed order; returns the number of vertices moved.
int jitter(const TetMesh& m, double amount, std::uint64_t seed, std::vector<Vec3d>& pos) {
  Rng rng(seed ^ 0x6a09e667f3bcc908ULL);
  int moved = 0;
  for (int v = 0; v < m.n_vertices(); ++v) {
    if (m.is_boundary_vertex(v) || m.vertex_tets(v).empty()) continue;
    const Vec3d dir(rng.symmetric(), rng.symmetric(), rng.symmetric());
    double shortest = std::numeric_limits<double>::infinity();
    for (int t : m.vertex_tets(v)) {
      for (int w : m.tet(t)) {
        if (w != v) shortest = std::min(shortest, norm(pos[w] - pos[v]));
      }
    }
    const Vec3d old = pos[v];
    double scale = amount * shortest;
    bool accepted = false;
    for (int attempt = 0; attempt < 5 && !accepted; ++attempt, scale *= 0.5) {
      pos[v] = old + scale * dir;
      accepted = all_positive_3d(m, pos, v);
    }
    if (accepted) {
      ++moved;
    } else {
      pos[v] = old;
    }
  }
  return moved;
}

// x -> R x + t per tet with a random R in Oct and t with small numerators and denominators.
void scramble(ParamMesh& pm, std::uint64_t seed) {
  Rng rng(seed ^ 0xbb67ae8584caa73bULL);
  for (int t = 0; t < pm.mesh.n_tets(); ++t) {
    const Rotation r = Rotation::from_index(rng.uniform(0, Rotation::kCount - 1));
    Vec3Q shift;
    for (int a = 0; a < 3; ++a) {
      shift[a] = frac(rng.uniform(-12, 12), rng.uniform(1, 8));
    }
    for (int i = 0; i < 4; ++i) {
      const std::size_t k = 4 * static_cast<std::size_t>(t) + i;
      pm.chart[k] = r.apply(pm.chart[k]) + shift;
      pm.chart_d[k] = to_double(pm.chart[k]);
    }
  }
}

Error check_failed(const std::string& name, const std::string& what, int element) {
  return make_error(ErrorCode::StageFailed, "generate " + name + ": " + what, {element});
}

}  // namespace

Result<GeneratedShape> finish(MeshBuilder&& b, ExpectedStructure expected, std::string name,
                              const Finish& fin) {
  const GenerateOptions& o = fin.options;
  std::vector<Tet> tets;
  auto built = make_param_mesh(std::move(b.positions), std::move(b.tets), std::move(b.chart));
  if (!built) return check_failed(name, built.error().message, -1);
  GeneratedShape out;
  out.name = std::move(name);
  out.expected = std::move(expected);
  if (o.jitter > 0) {
    std::vector<Vec3d> pos = built->mesh.positions();
    tets = built->mesh.tets();
    out.jittered_vertices = jitter(built->mesh, o.jitter, o.seed, pos);
    o.logger.verbose("jitter moved " + std::to_string(out.jittered_vertices) + " vertices");
    // Same tets, so the rebuilt topology numbers faces and edges identically.
    built = make_param_mesh(std::move(pos), std::move(tets), std::move(built->chart));
    if (!built) return check_failed(out.name, built.error().message, -1);
  }
  ParamMesh& pm = built.value();
  pm.source = "<generated " + out.name + ">";
  pm.rational_tokens = true;
  const TetMesh& m = pm.mesh;

  if (o.walls) {
    pm.has_walls = true;
    int n_walls = 0;
    for (int f = 0; f < m.n_faces(); ++f) {
      const int t = m.halfface_tet(2 * f);
      const auto& fv = m.face_vertices(f);
      const bool wall =
          m.is_boundary_face(f) ||
          fin.is_wall(pm.param_of(t, fv[0]), pm.param_of(t, fv[1]), pm.param_of(t, fv[2]));
      pm.wall_face[f] = wall ? 1 : 0;
      n_walls += wall;
    }
    if (n_walls != out.expected.wall_faces) {
      return check_failed(out.name,
                          "marked " + std::to_string(n_walls) +
                              " wall faces, the construction has " +
                              std::to_string(out.expected.wall_faces),
                          -1);
    }
  } else {
    out.expected.wall_faces = 0;
    out.expected.mc_blocks = out.expected.mc_patches = out.expected.mc_arcs =
        out.expected.mc_nodes = -1;
  }
  if (o.scramble) scramble(pm, o.scramble_seed);

  // Every result is checked: all tets positive in parameter space and in 3D, exactly.
  for (int t = 0; t < m.n_tets(); ++t) {
    if (orient3d(pm.param(t, 0), pm.param(t, 1), pm.param(t, 2), pm.param(t, 3)) !=
        Sign::Positive) {
      return check_failed(out.name, "tet " + std::to_string(t) + " is not positive in the chart",
                          t);
    }
    const Tet& tv = m.tet(t);
    if (orient3d(m.position(tv[0]), m.position(tv[1]), m.position(tv[2]), m.position(tv[3])) !=
        Sign::Positive) {
      return check_failed(out.name, "tet " + std::to_string(t) + " is not positive in 3D", t);
    }
  }
  out.mesh = std::move(pm);
  return out;
}

}  // namespace hexquant::gen

namespace hexquant {

Result<ParamMesh> jitter_positions(const ParamMesh& pm, double amount, std::uint64_t seed,
                                   int* moved) {
  if (!(amount >= 0 && amount <= 0.5))
    return make_error(ErrorCode::Usage, "jitter: the amount must be in [0, 0.5]");
  std::vector<Vec3d> pos = pm.mesh.positions();
  const int n = gen::jitter(pm.mesh, amount, seed, pos);
  if (moved) *moved = n;
  // Same tets, so the rebuilt topology numbers faces and edges identically.
  auto out = make_param_mesh(std::move(pos), pm.mesh.tets(), pm.chart);
  if (!out) return out.error();
  ParamMesh& r = out.value();
  r.source = pm.source + " (jittered)";
  r.rational_tokens = pm.rational_tokens;
  r.has_walls = pm.has_walls;
  r.wall_face = pm.wall_face;
  r.wall_distance = pm.wall_distance;
  r.has_features = pm.has_features;
  r.feature_vertex = pm.feature_vertex;
  r.feature_edge = pm.feature_edge;
  r.feature_face = pm.feature_face;
  r.n_feature_vertices_in_file = pm.n_feature_vertices_in_file;
  r.n_feature_edges_in_file = pm.n_feature_edges_in_file;
  r.n_feature_faces_in_file = pm.n_feature_faces_in_file;
  return out;
}

ParamMesh scramble_charts(const ParamMesh& pm, std::uint64_t seed) {
  ParamMesh out = pm;
  gen::scramble(out, seed);
  out.source = pm.source + " (scrambled)";
  out.rational_tokens = true;
  return out;
}

}  // namespace hexquant
