// SPDX-License-Identifier: MIT
// polycube: a union of integer boxes, identity map. The expected structure is counted on the unit
// grid (singular edges, nodes, links) and on the defining grid, the planes through every box
// coordinate (motorcycle complex of the walls, boundary regions).
#include <algorithm>
#include <map>
#include <numeric>
#include <set>

#include "generate/builder.h"

namespace hexquant::gen {
namespace {

using I3 = std::array<int, 3>;

/// Occupancy of the unit cells [x, x+1] x [y, y+1] x [z, z+1] in the bounding box of the union.
class Occupancy {
 public:
  explicit Occupancy(const std::vector<IntBox>& boxes) {
    lo_ = boxes.front().lo;
    hi_ = boxes.front().hi;
    for (const IntBox& b : boxes) {
      for (int a = 0; a < 3; ++a) {
        lo_[a] = std::min(lo_[a], b.lo[a]);
        hi_[a] = std::max(hi_[a], b.hi[a]);
      }
    }
    cells_.assign(static_cast<std::size_t>(size(0)) * size(1) * size(2), 0);
    for (const IntBox& b : boxes) {
      for (int z = b.lo[2]; z < b.hi[2]; ++z)
        for (int y = b.lo[1]; y < b.hi[1]; ++y)
          for (int x = b.lo[0]; x < b.hi[0]; ++x) cells_[index({x, y, z})] = 1;
    }
  }
  int size(int a) const { return hi_[a] - lo_[a]; }
  const I3& lo() const { return lo_; }
  const I3& hi() const { return hi_; }
  bool inside(const I3& c) const {
    for (int a = 0; a < 3; ++a)
      if (c[a] < lo_[a] || c[a] >= hi_[a]) return false;
    return true;
  }
  bool at(const I3& c) const { return inside(c) && cells_[index(c)] != 0; }
  std::size_t index(const I3& c) const {
    return static_cast<std::size_t>(c[0] - lo_[0]) +
           static_cast<std::size_t>(size(0)) *
               (static_cast<std::size_t>(c[1] - lo_[1]) +
                static_cast<std::size_t>(size(1)) * static_cast<std::size_t>(c[2] - lo_[2]));
  }
  int n_cells() const { return static_cast<int>(std::count(cells_.begin(), cells_.end(), 1)); }

 private:
  I3 lo_{}, hi_{};
  std::vector<char> cells_;
};

std::string point(const I3& p) {
  return "(" + std::to_string(p[0]) + "," + std::to_string(p[1]) + "," + std::to_string(p[2]) + ")";
}

I3 plus(I3 p, int axis, int d) {
  p[axis] += d;
  return p;
}

// Occupancy of the four unit cells around the unit edge from p along `axis`, in cyclic order.
std::array<bool, 4> around_edge(const Occupancy& occ, const I3& p, int axis) {
  const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
  return {occ.at(plus(plus(p, a1, -1), a2, -1)), occ.at(plus(p, a2, -1)), occ.at(p),
          occ.at(plus(p, a1, -1))};
}

// Calls f(p, axis) for every unit edge of the closed bounding box.
template <class F>
void for_each_unit_edge(const Occupancy& occ, F&& f) {
  for (int axis = 0; axis < 3; ++axis) {
    I3 p;
    for (p[2] = occ.lo()[2]; p[2] <= occ.hi()[2]; ++p[2])
      for (p[1] = occ.lo()[1]; p[1] <= occ.hi()[1]; ++p[1])
        for (p[0] = occ.lo()[0]; p[0] <= occ.hi()[0]; ++p[0])
          if (p[axis] < occ.hi()[axis]) f(p, axis);
  }
}

// Face-connectivity of the set {bits : in[bits]} of the 8 octants around a vertex.
bool octants_connected(const std::array<bool, 8>& in) {
  int first = -1, count = 0;
  for (int c = 0; c < 8; ++c)
    if (in[c]) {
      ++count;
      if (first < 0) first = c;
    }
  if (count == 0) return true;
  std::array<bool, 8> seen{};
  std::vector<int> stack = {first};
  seen[first] = true;
  int reached = 1;
  while (!stack.empty()) {
    const int c = stack.back();
    stack.pop_back();
    for (int a = 0; a < 3; ++a) {
      const int d = c ^ (1 << a);
      if (in[d] && !seen[d]) {
        seen[d] = true;
        ++reached;
        stack.push_back(d);
      }
    }
  }
  return reached == count;
}

// The union is a manifold solid iff no unit edge has two diagonally opposite cells alone and at
// every vertex both the occupied and the empty octants are face-connected (the vertex link is
// then a disk or a sphere).
Result<bool> check_manifold(const Occupancy& occ) {
  std::string bad;
  for_each_unit_edge(occ, [&](const I3& p, int axis) {
    if (!bad.empty()) return;
    const auto c = around_edge(occ, p, axis);
    if ((c[0] && c[2] && !c[1] && !c[3]) || (c[1] && c[3] && !c[0] && !c[2])) {
      bad = "cells touch only along the grid edge " + point(p) + "-" + point(plus(p, axis, 1));
    }
  });
  if (!bad.empty()) return make_error(ErrorCode::Usage, "polycube: " + bad + ": not a manifold");
  I3 p;
  for (p[2] = occ.lo()[2]; p[2] <= occ.hi()[2]; ++p[2])
    for (p[1] = occ.lo()[1]; p[1] <= occ.hi()[1]; ++p[1])
      for (p[0] = occ.lo()[0]; p[0] <= occ.hi()[0]; ++p[0]) {
        std::array<bool, 8> in{}, out{};
        for (int c = 0; c < 8; ++c) {
          in[c] = occ.at({p[0] - 1 + (c & 1), p[1] - 1 + ((c >> 1) & 1), p[2] - 1 + ((c >> 2) & 1)});
          out[c] = !in[c];
        }
        if (!octants_connected(in) || !octants_connected(out)) {
          return make_error(ErrorCode::Usage, "polycube: the union is not a manifold at the grid "
                                              "vertex " + point(p));
        }
      }
  return true;
}

// Number of face-connected components of the occupied cells (occupied = true) or of the empty
// cells of the bounding box grown by one layer (occupied = false).
int components(const Occupancy& occ, bool occupied) {
  const int pad = occupied ? 0 : 1;
  I3 lo, n;
  for (int a = 0; a < 3; ++a) {
    lo[a] = occ.lo()[a] - pad;
    n[a] = occ.size(a) + 2 * pad;
  }
  auto id = [&](const I3& c) {
    return static_cast<std::size_t>(c[0] - lo[0]) +
           static_cast<std::size_t>(n[0]) * (static_cast<std::size_t>(c[1] - lo[1]) +
                                             static_cast<std::size_t>(n[1]) * (c[2] - lo[2]));
  };
  std::vector<char> seen(static_cast<std::size_t>(n[0]) * n[1] * n[2], 0);
  int count = 0;
  I3 s;
  for (s[2] = lo[2]; s[2] < lo[2] + n[2]; ++s[2])
    for (s[1] = lo[1]; s[1] < lo[1] + n[1]; ++s[1])
      for (s[0] = lo[0]; s[0] < lo[0] + n[0]; ++s[0]) {
        if (occ.at(s) != occupied || seen[id(s)]) continue;
        ++count;
        std::vector<I3> stack = {s};
        seen[id(s)] = 1;
        while (!stack.empty()) {
          const I3 c = stack.back();
          stack.pop_back();
          for (int a = 0; a < 3; ++a)
            for (int d : {-1, 1}) {
              const I3 q = plus(c, a, d);
              if (q[a] < lo[a] || q[a] >= lo[a] + n[a]) continue;
              if (occ.at(q) != occupied || seen[id(q)]) continue;
              seen[id(q)] = 1;
              stack.push_back(q);
            }
        }
      }
  return count;
}

/// The grid through every box coordinate, restricted to the union.
struct DefiningGrid {
  std::array<std::vector<int>, 3> coord;
  int cells = 0, faces = 0, edges = 0, vertices = 0;
  long long unit_face_area = 0;  // sum of the areas of its faces, in unit squares
  int boundary_regions = 0;
  int euler() const { return vertices - edges + faces - cells; }
};

DefiningGrid defining_grid(const std::vector<IntBox>& boxes, const Occupancy& occ) {
  DefiningGrid g;
  for (int a = 0; a < 3; ++a) {
    for (const IntBox& b : boxes) {
      g.coord[a].push_back(b.lo[a]);
      g.coord[a].push_back(b.hi[a]);
    }
    std::sort(g.coord[a].begin(), g.coord[a].end());
    g.coord[a].erase(std::unique(g.coord[a].begin(), g.coord[a].end()), g.coord[a].end());
  }
  const I3 n = {static_cast<int>(g.coord[0].size()) - 1, static_cast<int>(g.coord[1].size()) - 1,
                static_cast<int>(g.coord[2].size()) - 1};
  // Every unit cell of a defining cell has the same occupancy; test its min corner cell.
  auto occupied = [&](const I3& c) {
    for (int a = 0; a < 3; ++a)
      if (c[a] < 0 || c[a] >= n[a]) return false;
    return occ.at({g.coord[0][c[0]], g.coord[1][c[1]], g.coord[2][c[2]]});
  };
  std::set<std::pair<int, I3>> faces, edges;  // (axis, min corner index)
  std::set<I3> vertices;
  I3 c;
  for (c[2] = 0; c[2] < n[2]; ++c[2])
    for (c[1] = 0; c[1] < n[1]; ++c[1])
      for (c[0] = 0; c[0] < n[0]; ++c[0]) {
        if (!occupied(c)) continue;
        ++g.cells;
        for (int k = 0; k < 8; ++k)
          vertices.insert({c[0] + (k & 1), c[1] + ((k >> 1) & 1), c[2] + ((k >> 2) & 1)});
        for (int a = 0; a < 3; ++a) {
          const int a1 = (a + 1) % 3, a2 = (a + 2) % 3;
          for (int s = 0; s < 2; ++s) faces.insert({a, plus(c, a, s)});
          for (int k = 0; k < 4; ++k) edges.insert({a, plus(plus(c, a1, k & 1), a2, k >> 1)});
        }
      }
  g.faces = static_cast<int>(faces.size());
  g.edges = static_cast<int>(edges.size());
  g.vertices = static_cast<int>(vertices.size());

  // Boundary faces, merged across flat boundary edges (coplanar neighbours whose occupied cell is
  // on the same side): paper Def. 6 on the complex whose patches are the grid faces.
  std::map<std::pair<int, I3>, int> boundary;  // face -> side of its cell (+1: cell above)
  for (const auto& [a, v] : faces) {
    const long long w = static_cast<long long>(g.coord[(a + 1) % 3][v[(a + 1) % 3] + 1] -
                                               g.coord[(a + 1) % 3][v[(a + 1) % 3]]) *
                        (g.coord[(a + 2) % 3][v[(a + 2) % 3] + 1] - g.coord[(a + 2) % 3][v[(a + 2) % 3]]);
    g.unit_face_area += w;
    const bool above = occupied(v), below = occupied(plus(v, a, -1));
    if (above != below) boundary[{a, v}] = above ? 1 : -1;
  }
  std::map<std::pair<int, I3>, int> id;
  for (const auto& [f, side] : boundary) id.emplace(f, static_cast<int>(id.size()));
  std::vector<int> parent(id.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const auto& [f, side] : boundary) {
    const int a = f.first;
    for (int b : {(a + 1) % 3, (a + 2) % 3}) {
      const auto it = boundary.find({a, plus(f.second, b, 1)});
      if (it != boundary.end() && it->second == side) parent[find(id[f])] = find(id[it->first]);
    }
  }
  for (std::size_t i = 0; i < parent.size(); ++i) g.boundary_regions += find(static_cast<int>(i)) == static_cast<int>(i);
  return g;
}

// Singular unit edges (convex: 1 of 4 cells, concave: 3 of 4), their nodes and links.
void unit_singularities(const Occupancy& occ, int resolution, ExpectedStructure& e) {
  std::map<I3, std::vector<I3>> adjacency;
  for_each_unit_edge(occ, [&](const I3& p, int axis) {
    const auto c = around_edge(occ, p, axis);
    const int o = c[0] + c[1] + c[2] + c[3];
    if (o != 1 && o != 3) return;
    e.boundary_singular_edges_by_quarter_turns[o] += resolution;
    const I3 q = plus(p, axis, 1);
    adjacency[p].push_back(q);
    adjacency[q].push_back(p);
  });
  // A link ends at two node incidences, or is a cycle through degree-2 vertices only.
  int node_incidences = 0;
  std::set<I3> seen;
  int cycles = 0;
  for (const auto& [v, nb] : adjacency) {
    const int d = static_cast<int>(nb.size());
    if (d != 2) {
      ++e.singular_nodes;
      node_incidences += d;
    }
  }
  for (const auto& [v, nb] : adjacency) {
    if (nb.size() != 2 || seen.count(v)) continue;
    // Walk the degree-2 component; it is a cycle iff no node is reached.
    bool cycle = true;
    std::vector<I3> stack = {v};
    seen.insert(v);
    while (!stack.empty()) {
      const I3 x = stack.back();
      stack.pop_back();
      for (const I3& y : adjacency[x]) {
        if (adjacency[y].size() != 2) {
          cycle = false;
        } else if (seen.insert(y).second) {
          stack.push_back(y);
        }
      }
    }
    cycles += cycle;
  }
  e.singular_links = node_incidences / 2 + cycles;
}

Result<bool> check_union(const std::vector<IntBox>& boxes, bool require_ball) {
  const Occupancy occ(boxes);
  if (components(occ, true) != 1)
    return make_error(ErrorCode::Usage, "polycube: the union of the boxes is not face-connected");
  auto manifold = check_manifold(occ);
  if (!manifold) return manifold.error();
  if (require_ball) {
    if (components(occ, false) != 1 || defining_grid(boxes, occ).euler() != 1)
      return make_error(ErrorCode::Usage, "polycube: the union is not a ball");
  }
  return true;
}

Result<std::vector<IntBox>> draw_boxes(int count, std::uint64_t seed) {
  Rng rng(seed ^ 0x3c6ef372fe94f82bULL);
  const int grid = 4 + count / 3;
  auto draw = [&] {
    IntBox b;
    for (int a = 0; a < 3; ++a) {
      b.lo[a] = rng.uniform(0, grid - 1);
      b.hi[a] = b.lo[a] + rng.uniform(1, std::min(3, grid - b.lo[a]));
    }
    return b;
  };
  std::vector<IntBox> boxes = {draw()};
  int attempts = 0;
  while (static_cast<int>(boxes.size()) < count) {
    if (++attempts > 2000 * count) {
      return make_error(ErrorCode::StageFailed,
                        "polycube: could not draw " + std::to_string(count) +
                            " boxes forming a ball (seed " + std::to_string(seed) + ")");
    }
    std::vector<IntBox> next = boxes;
    next.push_back(draw());
    if (Occupancy(next).n_cells() == Occupancy(boxes).n_cells()) continue;  // adds nothing
    if (check_union(next, true)) boxes = std::move(next);
  }
  return boxes;
}

}  // namespace

Result<GeneratedShape> make_polycube(const GenerateOptions& o) {
  std::vector<IntBox> boxes = o.boxes;
  if (boxes.empty()) {
    auto drawn = draw_boxes(o.random_boxes, o.seed);
    if (!drawn) return drawn.error();
    boxes = std::move(drawn).value();
  }
  auto ok = check_union(boxes, false);
  if (!ok) return ok.error();
  const Occupancy occ(boxes);
  const int n = o.resolution;

  ExpectedStructure e;
  unit_singularities(occ, n, e);
  const DefiningGrid g = defining_grid(boxes, occ);
  e.mc_blocks = g.cells;
  e.mc_patches = g.faces;
  e.mc_arcs = g.edges;
  e.mc_nodes = g.vertices;
  e.wall_faces = static_cast<int>(2 * g.unit_face_area * n * n);
  e.boundary_regions = g.boundary_regions;
  e.parametric_volume_exact = occ.n_cells();
  e.parametric_volume = occ.n_cells();

  // Fine grid: `n` cells per unit; param = position = lo + index / n exactly.
  MeshBuilder b;
  const I3 dim = {occ.size(0) * n, occ.size(1) * n, occ.size(2) * n};
  std::vector<int> vid(static_cast<std::size_t>(dim[0] + 1) * (dim[1] + 1) * (dim[2] + 1), -1);
  auto param_of = [&](const I3& fine) {
    Vec3Q p;
    for (int a = 0; a < 3; ++a) {
      p[a] = Rational(occ.lo()[a]) + frac(fine[a], n);
    }
    return p;
  };
  auto vertex = [&](const I3& fine) {
    const std::size_t k = static_cast<std::size_t>(fine[0]) +
                          static_cast<std::size_t>(dim[0] + 1) *
                              (static_cast<std::size_t>(fine[1]) +
                               static_cast<std::size_t>(dim[1] + 1) * fine[2]);
    if (vid[k] < 0) vid[k] = b.add_vertex(to_double(param_of(fine)));
    return vid[k];
  };
  const Vec3Q size(Rational(1, n), Rational(1, n), Rational(1, n));
  I3 c;
  for (c[2] = 0; c[2] < dim[2]; ++c[2])
    for (c[1] = 0; c[1] < dim[1]; ++c[1])
      for (c[0] = 0; c[0] < dim[0]; ++c[0]) {
        if (!occ.at({occ.lo()[0] + c[0] / n, occ.lo()[1] + c[1] / n, occ.lo()[2] + c[2] / n}))
          continue;
        std::array<int, 8> v;
        for (int k = 0; k < 8; ++k) v[k] = vertex({c[0] + (k & 1), c[1] + ((k >> 1) & 1), c[2] + (k >> 2)});
        b.add_cell(v, cell_params(param_of(c), size));
      }

  // Walls: tet faces on a plane of the defining grid.
  std::array<std::set<Rational>, 3> planes;
  for (int a = 0; a < 3; ++a)
    for (int x : g.coord[a]) planes[a].insert(Rational(x));
  Finish fin{o, [planes](const Vec3Q& p0, const Vec3Q& p1, const Vec3Q& p2) {
               for (int a = 0; a < 3; ++a) {
                 if (p0[a] == p1[a] && p1[a] == p2[a] && planes[a].count(p0[a])) return true;
               }
               return false;
             }};
  auto out = finish(std::move(b), std::move(e), "polycube", fin);
  if (out) out->boxes = std::move(boxes);
  return out;
}

}  // namespace hexquant::gen
