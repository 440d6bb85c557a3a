// SPDX-License-Identifier: MIT
// The collapse plan and the layout (blockwise.h step 1). A sheet element is (node occurrence,
// axis of its block chart); its value is the displacement D of that coordinate. Arcs tie the
// perpendicular coordinates of their two ends (an arc stays axis-aligned), transitions tie the
// coordinates of the two occurrences of a node across a patch (D transforms as a vector, so the
// translations stay integer), critical entities pin their constrained coordinates to 0 (they stay
// on their integer planes and lines). A zero arc along axis k needs D_k(to) - D_k(from) > 0 in
// its direction; positive arcs (l >= 1) are never violated by |D| < 1/2.
#include "blockwise/layout.h"
#include "blockwise/layout_detail.h"

#include <algorithm>
#include <array>
#include <numeric>
#include <string>

namespace hexquant::blockwise {
namespace {

using detail::AffineGroup;
using detail::ParityUnionFind;
using detail::WedgeEnds;

Vec3Q step(const Vec3Q& p, Dir d, const Rational& len) {
  Vec3Q q = p;
  q[dir_axis(d)] += dir_sign(d) > 0 ? len : Rational(-len);
  return q;
}

Result<std::vector<std::vector<WedgeEnds>>> wedge_ends(const MotorcycleComplex& mc,
                                                       const Occurrences& occ) {
  std::vector<std::vector<WedgeEnds>> out(mc.n_arcs());
  for (int a = 0; a < mc.n_arcs(); ++a) {
    const Arc& arc = mc.arcs[a];
    for (const ArcWedge& w : arc.wedges) {
      if (w.dir == kNoDir) {
        return make_error(ErrorCode::StageFailed,
                          "blockwise: arc " + std::to_string(a) + " has no direction in block " +
                              std::to_string(w.block.idx),
                          {a});
      }
      const int sf = find_sector(mc, arc.from, w.block, w.from);
      const int st = find_sector(mc, arc.to, w.block, step(w.from, w.dir, arc.length));
      if (sf < 0 || st < 0) {
        return make_error(ErrorCode::StageFailed,
                          "blockwise: the ends of arc " + std::to_string(a) +
                              " are not node occurrences of block " + std::to_string(w.block.idx),
                          {a});
      }
      out[a].push_back({occ.of(arc.from, sf), occ.of(arc.to, st)});
    }
  }
  return out;
}

/// Which sides of a box a location lies on.
std::vector<Dir> sides_of(const BoxLocation& loc) {
  std::vector<Dir> out;
  if (loc.dim == 0) {
    for (int k = 0; k < 3; ++k) out.push_back(make_dir(k, ((loc.index >> k) & 1) ? 1 : -1));
  } else if (loc.dim == 1) {
    for (Dir d : block_edge_sides(loc.index)) out.push_back(d);
  } else if (loc.dim == 2) {
    out.push_back(loc.index);
  }
  return out;
}

/// Pins (critical coordinates are 0: Def. 3 needs them on integer planes, lines and points) and
/// the ties every node occurrence has with its occurrences across patches (D transforms as a
/// vector, so the translations stay integer).
void pin_and_link(const MotorcycleComplex& mc, const Occurrences& occ,
                  const std::vector<std::vector<WedgeEnds>>& ends, ParityUnionFind& uf) {
  for (int a = 0; a < mc.n_arcs(); ++a) {
    const Arc& arc = mc.arcs[a];
    if (!arc.singular && !arc.feature) continue;
    for (std::size_t i = 0; i < arc.wedges.size(); ++i) {
      const int k = dir_axis(arc.wedges[i].dir);
      for (int j = 0; j < 3; ++j) {
        if (j == k) continue;
        uf.pin(3 * ends[a][i].from + j,
               (arc.singular ? "singular arc " : "feature arc ") + std::to_string(a));
        uf.pin(3 * ends[a][i].to + j,
               (arc.singular ? "singular arc " : "feature arc ") + std::to_string(a));
      }
    }
  }
  for (int n = 0; n < mc.n_nodes(); ++n) {
    const Node& node = mc.nodes[n];
    for (const NodeSectorLink& l : node.links) {
      const int oa = occ.of(NodeId(n), l.a);
      const Patch& patch = mc.patches[l.halfpatch.patch().idx];
      const int normal = dir_axis(halfpatch_normal(mc, l.halfpatch));
      if (l.b < 0 || patch.feature)
        uf.pin(3 * oa + normal, (l.b < 0 ? "boundary patch " : "feature patch ") +
                                    std::to_string(l.halfpatch.patch().idx));
      if (l.b < 0) continue;
      const int ob = occ.of(NodeId(n), l.b);
      const Rotation r = halfpatch_transition(mc, l.halfpatch).rotation;
      for (int i = 0; i < 3; ++i) {
        int sign = 1;
        const int j = r.image_of_axis(i, sign);
        uf.unite(3 * oa + i, 3 * ob + j, sign);
      }
    }
    if (node.feature) {
      for (std::size_t s = 0; s < node.sectors.size(); ++s)
        for (int j = 0; j < 3; ++j)
          uf.pin(3 * occ.of(NodeId(n), static_cast<int>(s)) + j,
                 "feature node " + std::to_string(n));
    }
  }
}

/// What the zero elements need to stay valid to first order in epsilon (non-zero elements absorb
/// any small displacement): a zero arc stays axis-aligned (exact ties); a zero patch stays planar
/// and its two long sides straight, a block of zero extent along x keeps both of its x-faces
/// planar (affine groups). Regular walls away from zero elements may tilt by O(epsilon), which is
/// what lets a zero element borrow space where the critical entities leave none in a plane
/// (paper Fig. 7 centre).
Result<std::vector<AffineGroup>> zero_elements(const MotorcycleComplex& mc,
                                               const std::vector<std::int64_t>& length,
                                               const Layout& lay,
                                               const std::vector<std::vector<WedgeEnds>>& ends,
                                               ParityUnionFind& uf) {
  for (int a = 0; a < mc.n_arcs(); ++a) {
    if (length[a] != 0) continue;
    for (std::size_t i = 0; i < mc.arcs[a].wedges.size(); ++i) {
      const int k = dir_axis(mc.arcs[a].wedges[i].dir);
      for (int j = 0; j < 3; ++j)
        if (j != k) uf.unite(3 * ends[a][i].from + j, 3 * ends[a][i].to + j, 1);
    }
  }
  std::vector<AffineGroup> groups;
  auto add = [&](AffineGroup& g, int occ, int axis, std::int64_t u, std::int64_t v) {
    g.elements.push_back(3 * occ + axis);
    g.uv.push_back({u, v});
  };
  for (int p = 0; p < mc.n_patches(); ++p) {
    const HalfPatchId hp(PatchId(p), 0);
    auto loop = halfpatch_loop(mc, lay.occ, hp);
    if (!loop) return loop.error();
    std::array<std::int64_t, 4> run_len{0, 0, 0, 0};
    const std::vector<PatchSide> runs = halfpatch_sides(mc, hp);
    for (int r = 0; r < 4; ++r)
      for (HalfArcId ha : runs[r].halfarcs) run_len[r] += length[ha.arc().idx];
    if (run_len[0] != 0 && run_len[1] != 0) continue;
    const int normal = dir_axis(halfpatch_normal(mc, hp));
    const std::vector<LoopNode>& ln = *loop;
    const int n = static_cast<int>(ln.size());
    // The plane of the patch: affine along its long direction (constant if it has none).
    const int long_axis =
        run_len[0] != 0 ? dir_axis(runs[0].dir) : (run_len[1] != 0 ? dir_axis(runs[1].dir) : -1);
    AffineGroup plane;
    for (const LoopNode& x : ln)
      add(plane, x.occurrence, normal, long_axis < 0 ? 0 : lay.quantized[x.occurrence][long_axis],
          0);
    groups.push_back(std::move(plane));
    // A zero extent along the axis of runs 1 and 3: runs 0 and 2 stay straight.
    for (int zero_run = 0; zero_run < 2; ++zero_run) {
      if (run_len[zero_run] != 0) continue;
      const int axis = dir_axis(runs[zero_run].dir);
      for (int long_run : {1 - zero_run, 3 - zero_run}) {
        const int along = dir_axis(runs[long_run].dir);
        AffineGroup side;
        for (int i = 0; i < n; ++i) {
          // Nodes of a run: its own nodes and the first node of the next run.
          if (ln[i].run == long_run || ln[(i + n - 1) % n].run == long_run)
            add(side, ln[i].occurrence, axis, lay.quantized[ln[i].occurrence][along], 0);
        }
        groups.push_back(std::move(side));
      }
    }
  }
  std::vector<int> face(6 * static_cast<std::size_t>(mc.n_blocks()), -1);  // group per block face
  for (int nd = 0; nd < mc.n_nodes(); ++nd) {
    const auto& sectors = mc.nodes[nd].sectors;
    for (std::size_t s = 0; s < sectors.size(); ++s) {
      const int b = sectors[s].block.idx, o = lay.occ.of(NodeId(nd), static_cast<int>(s));
      for (Dir d : sides_of(sectors[s].location)) {
        const int k = dir_axis(d);
        if (lay.qbox_lo[b][k] != lay.qbox_hi[b][k]) continue;
        int& g = face[6 * b + d];
        if (g < 0) {
          g = static_cast<int>(groups.size());
          groups.emplace_back();
        }
        add(groups[g], o, k, lay.quantized[o][(k + 1) % 3], lay.quantized[o][(k + 2) % 3]);
      }
    }
  }
  return groups;
}

/// The per-patch variant of the zero elements' first-order shape: every patch that bounds a block
/// of zero extent across it (or has a zero extent itself) stays planar on its own, affine in the
/// quantized in-plane coordinates; patch sides and block faces are not held straight or planar
/// across patches. A zero slab may then fold along the arcs between its patches (a bent plate,
/// still star-shaped from a point on the fold), which the per-face plan forbids. Weaker
/// conditions, so more plans exist; whether the cones are positive is left to their exact checks.
std::vector<AffineGroup> patch_planes(const MotorcycleComplex& mc,
                                      const std::vector<std::int64_t>& length, const Layout& lay) {
  std::vector<AffineGroup> groups;
  for (int p = 0; p < mc.n_patches(); ++p) {
    const Patch& patch = mc.patches[p];
    bool zero = false;
    for (int side = 0; side < 2; ++side) {
      const BlockId b = patch.blocks[side];
      if (!b.is_valid() || patch.side[side] == kNoDir) continue;
      const int k = dir_axis(patch.side[side]);
      zero = zero || lay.qbox_lo[b.idx][k] == lay.qbox_hi[b.idx][k];
    }
    for (std::size_t r = 0; r < patch.sides.size() && r < 2; ++r) {
      std::int64_t sum = 0;
      for (HalfArcId ha : patch.sides[r].halfarcs) sum += length[ha.arc().idx];
      zero = zero || sum == 0;
    }
    if (!zero) continue;
    const HalfPatchId hp(PatchId(p), 0);
    auto loop = halfpatch_loop(mc, lay.occ, hp);
    if (!loop) continue;  // zero_elements() already reported a malformed patch
    const int normal = dir_axis(halfpatch_normal(mc, hp));
    AffineGroup g;
    for (const LoopNode& x : *loop) {
      g.elements.push_back(3 * x.occurrence + normal);
      g.uv.push_back({lay.quantized[x.occurrence][(normal + 1) % 3],
                      lay.quantized[x.occurrence][(normal + 2) % 3]});
    }
    groups.push_back(std::move(g));
  }
  return groups;
}

/// The implication graph of the strict inequalities of the zero arcs over literals (class, sign)
/// and the zero literal, and its topological order.
class ImplicationGraph {
 public:
  explicit ImplicationGraph(int classes) : zero_(2 * classes), out_(2 * classes + 1) {}
  int zero() const { return zero_; }
  static int literal(int cls, int parity) { return 2 * cls + (parity < 0 ? 1 : 0); }
  int negate(int lit) const { return lit == zero_ ? zero_ : (lit ^ 1); }
  /// w < u, from arc `arc`.
  void less(int w, int u, int arc) {
    out_[w].push_back({u, arc});
    out_[negate(u)].push_back({negate(w), arc});
  }
  /// Longest-path ranks in a topological order; false (and `cycle` = its arcs) on a cycle.
  bool rank(std::vector<int>& f, std::vector<int>& cycle) const;

 private:
  struct Edge {
    int to, arc;
  };
  int zero_;
  std::vector<std::vector<Edge>> out_;
};

bool ImplicationGraph::rank(std::vector<int>& f, std::vector<int>& cycle) const {
  const int n = static_cast<int>(out_.size());
  std::vector<int> indeg(n, 0);
  for (const auto& es : out_)
    for (const Edge& e : es) ++indeg[e.to];
  std::vector<int> queue;
  for (int v = 0; v < n; ++v)
    if (indeg[v] == 0) queue.push_back(v);
  f.assign(n, 0);
  for (std::size_t qi = 0; qi < queue.size(); ++qi) {
    const int v = queue[qi];
    for (const Edge& e : out_[v]) {
      f[e.to] = std::max(f[e.to], f[v] + 1);
      if (--indeg[e.to] == 0) queue.push_back(e.to);
    }
  }
  if (static_cast<int>(queue.size()) == n) return true;
  // Every vertex left has a predecessor that is left too: walk backwards until one repeats.
  std::vector<std::vector<Edge>> in(n);
  for (int v = 0; v < n; ++v)
    for (const Edge& e : out_[v])
      if (indeg[v] > 0 && indeg[e.to] > 0) in[e.to].push_back({v, e.arc});
  int v = 0;
  while (indeg[v] == 0) ++v;
  std::vector<int> seen(n, -1), path_arcs, path_v;
  while (seen[v] < 0) {
    seen[v] = static_cast<int>(path_v.size());
    path_v.push_back(v);
    path_arcs.push_back(in[v].front().arc);
    v = in[v].front().to;
  }
  cycle.assign(path_arcs.begin() + seen[v], path_arcs.end());
  std::sort(cycle.begin(), cycle.end());
  cycle.erase(std::unique(cycle.begin(), cycle.end()), cycle.end());
  return false;
}

std::string describe_arc(const MotorcycleComplex& mc, int a) {
  const Arc& arc = mc.arcs[a];
  std::string s = "arc " + std::to_string(a);
  if (arc.singular)
    s += " (singular)";
  else if (arc.feature)
    s += " (feature)";
  else if (arc.boundary)
    s += " (boundary)";
  return s + " from node " + std::to_string(arc.from.idx) + " to node " +
         std::to_string(arc.to.idx);
}

/// Dhat per element from the zero arcs with every group tied to one value; fails naming the arcs
/// of a cycle.
Result<std::vector<Rational>> displacements(const MotorcycleComplex& mc,
                                            const std::vector<std::int64_t>& length,
                                            const std::vector<std::vector<WedgeEnds>>& ends,
                                            ParityUnionFind& uf, int n_elements,
                                            CollapsePlan& plan) {
  std::vector<int> cls(n_elements, -1);
  int n_classes = 0;
  std::vector<int> roots;
  for (int x = 0; x < n_elements; ++x) {
    int p = 1;
    const int r = uf.find(x, p);
    if (cls[r] < 0) {
      cls[r] = n_classes++;
      roots.push_back(r);
    }
  }
  plan.sheets = n_classes;
  for (int r : roots) plan.pinned_sheets += uf.zero(r) ? 1 : 0;
  ImplicationGraph g(n_classes);
  auto lit = [&](int x, int s) {
    int p = 1;
    const int r = uf.find(x, p);
    return uf.zero(r) ? g.zero() : ImplicationGraph::literal(cls[r], p * s);
  };
  for (int a = 0; a < mc.n_arcs(); ++a) {
    if (length[a] != 0) continue;
    const Arc& arc = mc.arcs[a];
    for (std::size_t i = 0; i < arc.wedges.size(); ++i) {
      const Dir d = arc.wedges[i].dir;
      const int k = dir_axis(d), s = dir_sign(d);
      const int w = lit(3 * ends[a][i].from + k, s), u = lit(3 * ends[a][i].to + k, s);
      if (w == u) {
        const int ef = 3 * ends[a][i].from + k, et = 3 * ends[a][i].to + k;
        const std::string held =
            w == g.zero() ? "both of its ends are held across its direction, node " +
                                std::to_string(arc.from.idx) + " by " + uf.why(ef) + ", node " +
                                std::to_string(arc.to.idx) + " by " + uf.why(et) +
                                " (directly or through zero patches and blocks)"
                          : std::string("its ends are tied to one plane");
        return make_error(ErrorCode::StageFailed,
                          "blockwise: zero " + describe_arc(mc, a) +
                              " cannot be collapsed: " + held + "; raise its lower bound to 1",
                          {a});
      }
      g.less(w, u, a);
    }
  }
  std::vector<int> f, cycle;
  if (!g.rank(f, cycle)) {
    std::string what = describe_arc(mc, cycle.front());
    for (std::size_t i = 1; i < cycle.size() && i < 8; ++i)
      what += ", " + describe_arc(mc, cycle[i]);
    if (cycle.size() > 8) what += ", ... (" + std::to_string(cycle.size()) + " arcs)";
    return make_error(ErrorCode::StageFailed,
                      "blockwise: zero arcs cannot be collapsed, they close a cycle of strict "
                      "order between tied planes or critical entities: " +
                          what + "; raise one of their lower bounds to 1",
                      cycle);
  }
  std::vector<std::int64_t> val(n_classes, 0);
  for (int c = 0; c < n_classes; ++c) {
    val[c] = f[2 * c] - f[2 * c + 1];
    plan.moved_sheets += val[c] != 0 ? 1 : 0;
  }
  std::vector<Rational> d(n_elements, Rational(0));
  for (int x = 0; x < n_elements; ++x) {
    int p = 1;
    const int r = uf.find(x, p);
    if (!uf.zero(r)) d[x] = Rational(p * val[cls[r]]);
  }
  return d;
}

/// Q per occurrence by a breadth-first search over the arcs of each block.
Result<std::vector<Vec3i>> quantized_positions(const MotorcycleComplex& mc,
                                               const std::vector<std::int64_t>& length,
                                               const Occurrences& occ,
                                               const std::vector<std::vector<WedgeEnds>>& ends) {
  struct Step {
    int to;
    Dir dir;
    std::int64_t len;
  };
  std::vector<std::vector<Step>> adj(occ.count());
  for (int a = 0; a < mc.n_arcs(); ++a) {
    const Arc& arc = mc.arcs[a];
    for (std::size_t i = 0; i < arc.wedges.size(); ++i) {
      const WedgeEnds& e = ends[a][i];
      adj[e.from].push_back({e.to, arc.wedges[i].dir, length[a]});
      adj[e.to].push_back({e.from, negate_dir(arc.wedges[i].dir), length[a]});
    }
  }
  std::vector<Vec3i> q(occ.count());
  std::vector<char> seen(occ.count(), 0);
  std::vector<int> queue;
  for (int start = 0; start < occ.count(); ++start) {
    if (seen[start]) continue;  // one search per connected block boundary
    seen[start] = 1;
    q[start] = {0, 0, 0};
    queue.assign(1, start);
    for (std::size_t qi = 0; qi < queue.size(); ++qi) {
      const int o = queue[qi];
      for (const Step& s : adj[o]) {
        Vec3i p = q[o];
        p[dir_axis(s.dir)] += dir_sign(s.dir) * s.len;
        if (!seen[s.to]) {
          seen[s.to] = 1;
          q[s.to] = p;
          queue.push_back(s.to);
        } else if (!(q[s.to] == p)) {
          return make_error(ErrorCode::StageFailed,
                            "blockwise: the arc lengths are inconsistent on a block boundary "
                            "(node occurrence " +
                                std::to_string(o) + ")");
        }
      }
    }
  }
  return q;
}

void count_zero_elements(const MotorcycleComplex& mc, const std::vector<std::int64_t>& length,
                         Layout& lay) {
  for (std::int64_t l : length) lay.plan.zero_arcs += l == 0 ? 1 : 0;
  for (const Patch& p : mc.patches) {
    bool zero = false;
    for (std::size_t r = 0; r < p.sides.size() && r < 2; ++r) {
      std::int64_t sum = 0;
      for (HalfArcId ha : p.sides[r].halfarcs) sum += length[ha.arc().idx];
      zero = zero || sum == 0;
    }
    lay.plan.zero_patches += zero ? 1 : 0;
  }
  for (int b = 0; b < mc.n_blocks(); ++b) {
    bool zero = false;
    for (int k = 0; k < 3; ++k) zero = zero || lay.qbox_lo[b][k] == lay.qbox_hi[b][k];
    lay.plan.zero_blocks += zero ? 1 : 0;
  }
}

void quantized_boxes(const MotorcycleComplex& mc, Layout& lay) {
  lay.qbox_lo.assign(mc.n_blocks(), Vec3i());
  lay.qbox_hi.assign(mc.n_blocks(), Vec3i());
  std::vector<char> first(mc.n_blocks(), 1);
  for (int n = 0; n < mc.n_nodes(); ++n) {
    const auto& sectors = mc.nodes[n].sectors;
    for (std::size_t s = 0; s < sectors.size(); ++s) {
      const int b = sectors[s].block.idx;
      const Vec3i& q = lay.quantized[lay.occ.of(NodeId(n), static_cast<int>(s))];
      for (int k = 0; k < 3; ++k) {
        if (first[b] || q[k] < lay.qbox_lo[b][k]) lay.qbox_lo[b][k] = q[k];
        if (first[b] || q[k] > lay.qbox_hi[b][k]) lay.qbox_hi[b][k] = q[k];
      }
      first[b] = 0;
    }
  }
}

}  // namespace

void Layout::set_epsilon(const Rational& e) {
  epsilon = e;
  position.resize(quantized.size());
  for (std::size_t o = 0; o < quantized.size(); ++o)
    for (int k = 0; k < 3; ++k) position[o][k] = Rational(quantized[o][k]) + e * dhat[o][k];
}

Result<Layout> plan_layout(const MotorcycleComplex& mc, const std::vector<std::int64_t>& length,
                           bool folded_plan) {
  Layout lay;
  lay.occ.begin.assign(mc.n_nodes() + 1, 0);
  for (int n = 0; n < mc.n_nodes(); ++n)
    lay.occ.begin[n + 1] = lay.occ.begin[n] + static_cast<int>(mc.nodes[n].sectors.size());
  auto ends = wedge_ends(mc, lay.occ);
  if (!ends) return ends.error();
  auto q = quantized_positions(mc, length, lay.occ, *ends);
  if (!q) return q.error();
  lay.quantized = std::move(q).value();
  quantized_boxes(mc, lay);
  count_zero_elements(mc, length, lay);

  const int n_el = 3 * lay.occ.count();
  ParityUnionFind uf(n_el);
  pin_and_link(mc, lay.occ, *ends, uf);
  auto groups = zero_elements(mc, length, lay, *ends, uf);
  if (!groups) return groups.error();
  // First the plan with every group tied to one value (plain difference constraints); if that
  // has no solution, the affine plan (tilted strips and slabs).
  ParityUnionFind tied = uf;
  for (const AffineGroup& g : *groups)
    for (int e : g.elements) tied.unite(g.elements.front(), e, 1);
  auto d = displacements(mc, length, *ends, tied, n_el, lay.plan);
  if (!d) {
    auto affine = detail::affine_displacements(mc, length, *ends, *groups, uf, n_el);
    if (!affine && folded_plan) {
      // Last, planar patches only (slabs may fold along arcs).
      auto folded =
          detail::affine_displacements(mc, length, *ends, patch_planes(mc, length, lay), uf, n_el);
      if (folded) lay.plan.folded = true;
      affine = std::move(folded);  // its conflict, if any, is the one that must be resolved
    }
    if (!affine) {
      // The per-patch plan is the weakest: its conflict (when it names one) is what a
      // re-quantization has to resolve.
      Error e = d.error();
      e.message += " (no affine plan, per face or per patch: " + affine.error().message + ")";
      if (!affine.error().offending.empty()) e.offending = affine.error().offending;
      return e;
    }
    lay.plan.affine = true;
    d = std::move(affine);
  }
  Rational max_abs(0);
  lay.dhat.resize(lay.occ.count());
  for (int o = 0; o < lay.occ.count(); ++o) {
    for (int k = 0; k < 3; ++k) {
      lay.dhat[o][k] = (*d)[3 * o + k];
      const Rational a = abs(lay.dhat[o][k]);
      if (a > max_abs) max_abs = a;
      if (sgn(lay.dhat[o][k]) != 0) ++lay.plan.moved_elements;
    }
  }
  // |D| <= max / (2 max + 2) < 1/2 with an integer denominator.
  const mpz_class ceil_max = (max_abs.get_num() + max_abs.get_den() - 1) / max_abs.get_den();
  lay.plan.denominator = static_cast<std::int64_t>(2 * ceil_max.get_si() + 2);
  lay.set_epsilon(Rational(1, lay.plan.denominator));
  return lay;
}

}  // namespace hexquant::blockwise
