// SPDX-License-Identifier: MIT
// Splitting toroidal and self-adjacent blocks (mc.md §3 torus splitting, §5.4).
#include "trace/split.h"

#include <algorithm>
#include <cmath>

namespace hexquant::trace {
namespace {

class BlockSplitter {
 public:
  BlockSplitter(RefineMesh& rm, Tracer& tracer, const Snapshot& snap, const Blocks& bl, int b,
                bool self_adjacent, double clearance)
      : rm_(rm),
        tracer_(tracer),
        snap_(snap),
        pm_(snap.pm),
        m_(snap.pm.mesh),
        bl_(bl),
        b_(b),
        info_(bl.blocks[b]),
        self_adjacent_(self_adjacent),
        clearance_(clearance) {
    collect_edges();
  }

  Result<bool> run(const std::vector<int>& axes) {
    for (int axis : axes) {
      const Layers layers = block_layers(axis);
      std::vector<std::array<int, 4>> deferred;  // (refine tet, a, c, tet axis)
      if (auto r = seed_on_edges(axis, layers, deferred); !r || r.value()) return r;
      if (deferred.empty()) continue;  // every candidate kept its clearance and failed
      if (auto r = seed_between_layers(axis, layers); !r || r.value()) return r;
      for (const auto& [rt, a, c, k] : deferred) {
        if (!rm_.alive(rt)) continue;
        if (auto r = attempt(rt, a, c, k); !r || r.value()) return r;
      }
    }
    return seed_on_split_edge(axes);
  }

 private:
  // Sorted vertex coordinates of the block along one block-frame axis, and its length scale.
  struct Layers {
    std::vector<double> values;
    double scale = 0;
    // Distance from c to the nearest vertex coordinate that differs from it.
    double clearance(double c) const {
      const auto it = std::lower_bound(values.begin(), values.end(), c);
      double d = INFINITY;
      auto above = std::upper_bound(it, values.end(), c);
      if (above != values.end()) d = std::min(d, *above - c);
      if (it != values.begin()) d = std::min(d, c - *(it - 1));
      return d;
    }
  };

  int tet_axis(int t, int axis) const {
    int sg = 1;
    return bl_.to_block(t).rotation.inverse().image_of_axis(axis, sg);
  }

  double block_coordinate(int t, int i, int axis) const {
    const Transition& T = bl_.to_block(t);
    const Vec3d x = rm_.param_d(snap_.refine_tet[t], i);
    const int k = T.rotation.axis(axis);
    return T.rotation.sign(axis) * x[k] + T.translation[axis].get_d();
  }

  Layers block_layers(int axis) const {
    Layers l;
    std::vector<double> edge;
    for (int t : info_.tets) {
      const int rt = snap_.refine_tet[t];
      if (!rm_.alive(rt)) continue;  // split by an earlier seed of this round
      for (int i = 0; i < 4; ++i) l.values.push_back(block_coordinate(t, i, axis));
      double e = 0;
      for (const auto& [i, j] : kTetEdge)
        e = std::max(e, norm(rm_.param_d(rt, j) - rm_.param_d(rt, i)));
      edge.push_back(e);
    }
    std::sort(l.values.begin(), l.values.end());
    l.values.erase(std::unique(l.values.begin(), l.values.end()), l.values.end());
    if (!edge.empty()) {
      std::nth_element(edge.begin(), edge.begin() + edge.size() / 2, edge.end());
      l.scale = edge[edge.size() / 2];
    }
    return l;
  }

  // Candidate source edges: edges of the block's wall faces, in a deterministic order.
  void collect_edges() {
    std::vector<char> seen(m_.n_edges(), 0);
    for (int t : info_.tets) {
      for (int i = 0; i < 4; ++i) {
        if (!pm_.wall_face[m_.tet_face(t, i)]) continue;
        for (int j = 0; j < 6; ++j) {
          if (kTetEdge[j][0] == i || kTetEdge[j][1] == i) continue;
          const int e = m_.tet_edge(t, j);
          if (!seen[e]) edges_.push_back(e);
          seen[e] = 1;
        }
      }
    }
  }

  bool on_parallel_wall(int e, int axis) const {
    for (int f : m_.edge_faces(e)) {
      if (!pm_.wall_face[f]) continue;
      for (int s = 0; s < 2; ++s) {
        const int t = m_.halfface_tet(2 * f + s);
        if (t < 0 || bl_.block_of[t] != b_) continue;
        const int d = normal_dir(pm_, t, m_.halfface_local(2 * f + s));
        if (d >= 0 && (rotate_dir(bl_.to_block(t).rotation, d) >> 1) == axis) return true;
      }
    }
    return false;
  }

  Result<bool> attempt(int rt, int a, int c, int k) {
    tracer_.clear_new_walls();
    if (!tracer_.try_spawn(rt, a, c, k)) return false;
    auto r = tracer_.trace_all();
    if (!r) return r;
    return !tracer_.new_walls().empty();
  }

  // Seeds on existing wall-face edges whose plane keeps its clearance; the others are deferred.
  Result<bool> seed_on_edges(int axis, const Layers& layers,
                             std::vector<std::array<int, 4>>& deferred) {
    for (int e : edges_) {
      if (self_adjacent_ && on_parallel_wall(e, axis)) continue;
      const int a = snap_.refine_vertex[m_.edge_vertices(e)[0]];
      const int c = snap_.refine_vertex[m_.edge_vertices(e)[1]];
      for (int t : m_.edge_tets(e)) {
        if (bl_.block_of[t] != b_) continue;
        const int rt = snap_.refine_tet[t];
        if (!rm_.alive(rt)) continue;
        const double x = block_coordinate(t, m_.local_vertex(t, m_.edge_vertices(e)[0]), axis);
        if (layers.clearance(x) < clearance_ * layers.scale) {
          deferred.push_back({rt, a, c, tet_axis(t, axis)});
          continue;
        }
        if (auto r = attempt(rt, a, c, tet_axis(t, axis)); !r || r.value()) return r;
      }
    }
    return false;
  }

  // Seeds on a plane midway between two vertex layers (the widest gaps first): a wall face of the
  // block that the plane crosses is split along it, and the new axis-aligned edge is the source.
  Result<bool> seed_between_layers(int axis, const Layers& layers) {
    std::vector<std::pair<double, double>> gaps;  // (width, middle)
    for (std::size_t i = 0; i + 1 < layers.values.size(); ++i) {
      const double w = layers.values[i + 1] - layers.values[i];
      if (w >= 2 * clearance_ * layers.scale)
        gaps.emplace_back(w, 0.5 * (layers.values[i] + layers.values[i + 1]));
    }
    std::sort(gaps.begin(), gaps.end(), std::greater<>());
    if (gaps.size() > 4) gaps.resize(4);
    for (const auto& [w, mid] : gaps) {
      // A short dyadic value within a quarter of the gap from its middle (an exact double).
      const int e = std::ilogb(w / 4);
      const Rational c_block(std::ldexp(std::nearbyint(std::ldexp(mid, -e)), e));
      for (int t : info_.tets) {
        const int rt = snap_.refine_tet[t];
        for (int i = 0; i < 4; ++i) {
          if (!rm_.alive(rt) || !pm_.wall_face[m_.tet_face(t, i)]) continue;
          const Transition inv = bl_.to_block(t).inverse();
          int sign = 1;
          const int k = inv.rotation.image_of_axis(axis, sign);
          const Rational c = sign > 0 ? Rational(c_block + inv.translation[k])
                                      : Rational(inv.translation[k] - c_block);
          if (auto r = seed_in_face(rt, i, k, c); !r || r.value()) return r;
        }
      }
    }
    return false;
  }

  // Splits face (rt, i) along x_k = c if the plane crosses it strictly, and seeds there.
  Result<bool> seed_in_face(int rt, int i, int k, const Rational& c) {
    int f[3], n = 0;
    for (int j = 0; j < 4; ++j)
      if (j != i) f[n++] = j;
    int zero = -1, pos = -1, neg = -1, npos = 0, nneg = 0;
    for (int j : f) {
      const int s = cmp(rm_.param(rt, j)[k], c);
      if (s == 0) zero = j;
      if (s > 0) pos = j, ++npos;
      if (s < 0) neg = j, ++nneg;
    }
    if (npos == 0 || nneg == 0) return false;
    auto split = [&](int t, int a, int b) {
      const Rational& xa = rm_.param(t, rm_.local(t, a))[k];
      const Rational& xb = rm_.param(t, rm_.local(t, b))[k];
      return rm_.split_edge(t, a, b, Rational((c - xa) / (xb - xa)));
    };
    auto leaf_with = [&](int a, int b) {
      std::vector<int> kids;
      rm_.leaves(rt, kids);
      for (int kid : kids)
        if (rm_.contains(kid, a) && rm_.contains(kid, b)) return kid;
      return -1;
    };
    int u, w;
    if (zero >= 0) {
      u = rm_.tet(rt)[zero];
      w = split(rt, rm_.tet(rt)[pos], rm_.tet(rt)[neg]);
    } else {
      // The lone vertex on one side and the two edges from it that the plane crosses.
      const int lone = npos == 1 ? pos : neg;
      int others[2], o = 0;
      for (int j : f)
        if (j != lone) others[o++] = rm_.tet(rt)[j];
      const int a = rm_.tet(rt)[lone];
      u = split(rt, a, others[0]);
      const int kid = leaf_with(a, others[1]);
      if (kid < 0) return false;
      w = split(kid, a, others[1]);
    }
    std::vector<int> kids;
    rm_.leaves(rt, kids);
    for (int kid : kids) {
      if (!rm_.alive(kid) || !rm_.contains(kid, u) || !rm_.contains(kid, w)) continue;
      if (auto r = attempt(kid, u, w, k); !r || r.value()) return r;
    }
    return false;
  }

  // No usable edge: split a wall-face edge (x, y) where it meets the iso-value of the face's third
  // corner z; the new edge (z, N) is axis-aligned by construction.
  Result<bool> seed_on_split_edge(const std::vector<int>& axes) {
    for (int axis : axes) {
      for (int t : info_.tets) {
        const int rt = snap_.refine_tet[t];
        const int k = tet_axis(t, axis);
        for (int i = 0; i < 4; ++i) {
          if (!pm_.wall_face[m_.tet_face(t, i)] || !rm_.alive(rt)) continue;
          for (int x = 0; x < 4; ++x) {
            for (int y = x + 1; y < 4; ++y) {
              if (x == i || y == i || !rm_.alive(rt)) continue;
              const int z = 6 - i - x - y;
              const Rational dx = rm_.param(rt, z)[k] - rm_.param(rt, x)[k];
              const Rational dy = rm_.param(rt, y)[k] - rm_.param(rt, x)[k];
              if (sgn(dy) == 0) continue;
              const Rational s = dx / dy;
              if (sgn(s) <= 0 || s >= 1) continue;
              const int vz = rm_.tet(rt)[z];
              const int n = rm_.split_edge(rt, rm_.tet(rt)[x], rm_.tet(rt)[y], s);
              std::vector<int> kids;
              rm_.leaves(rt, kids);
              for (int kid : kids) {
                if (!rm_.contains(kid, n) || !rm_.contains(kid, vz)) continue;
                auto r = attempt(kid, vz, n, k);
                if (!r || r.value()) return r;
              }
            }
          }
        }
      }
    }
    return false;
  }

  RefineMesh& rm_;
  Tracer& tracer_;
  const Snapshot& snap_;
  const ParamMesh& pm_;
  const TetMesh& m_;
  const Blocks& bl_;
  const int b_;
  const BlockInfo& info_;
  const bool self_adjacent_;
  const double clearance_;
  std::vector<int> edges_;
};

}  // namespace

Result<bool> split_block(RefineMesh& rm, Tracer& tracer, const Snapshot& snap, const Blocks& bl,
                         int b, const std::vector<int>& axes, bool self_adjacent,
                         double clearance) {
  return BlockSplitter(rm, tracer, snap, bl, b, self_adjacent, clearance).run(axes);
}

}  // namespace hexquant::trace
