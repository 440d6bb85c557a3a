// SPDX-License-Identifier: MIT
// The collapse plan and the layout (blockwise.h step 1). A sheet element is (node occurrence,
// axis of its block chart); its value is the displacement D of that coordinate. Arcs tie the
// perpendicular coordinates of their two ends (an arc stays axis-aligned), transitions tie the
// coordinates of the two occurrences of a node across a patch (D transforms as a vector, so the
// translations stay integer), critical entities pin their constrained coordinates to 0 (they stay
// on their integer planes and lines). A zero arc along axis k needs D_k(to) - D_k(from) > 0 in
// its direction; positive arcs (l >= 1) are never violated by |D| < 1/2.
#include "blockwise/layout.h"

#include <algorithm>
#include <numeric>
#include <map>
#include <tuple>
#include <array>
#include <string>

namespace hexquant::blockwise {
namespace {

/// Union-find over values v(x) in {+-v(root)} (parity), with a "forced zero" flag per root: a
/// class whose elements are tied with both parities, or that holds a pinned element, is 0.
class ParityUnionFind {
 public:
  explicit ParityUnionFind(int n) : parent_(n), parity_(n, 1), zero_(n, 0) {
    std::iota(parent_.begin(), parent_.end(), 0);
  }
  /// Root of x; `p` gets the parity with v(x) = p * v(root).
  int find(int x, int& p) {
    int r = x, acc = 1;
    while (parent_[r] != r) {
      acc *= parity_[r];
      r = parent_[r];
    }
    int cur = x, cur_par = acc;
    while (parent_[cur] != cur) {  // path compression, keeping parities relative to the root
      const int next = parent_[cur];
      const int next_par = cur_par * parity_[cur];
      parent_[cur] = r;
      parity_[cur] = static_cast<std::int8_t>(cur_par);
      cur = next;
      cur_par = next_par;
    }
    p = acc;
    return r;
  }
  /// Ties v(x) = s * v(y).
  void unite(int x, int y, int s, const char* tag = "?") {
    dbg_edges.push_back({x, y, tag});
    int px = 1, py = 1;
    const int rx = find(x, px), ry = find(y, py);
    if (rx == ry) {
      if (px != s * py) zero_[rx] = 1;
      return;
    }
    parent_[rx] = ry;
    parity_[rx] = static_cast<std::int8_t>(px * s * py);
    zero_[ry] = zero_[ry] | zero_[rx];
  }
  void pin(int x, const char* tag = "pin") {
    int p = 1;
    zero_[find(x, p)] = 1;
    dbg_pins.push_back({x, tag});
  }
  std::vector<std::pair<int, std::string>> dbg_pins;
  std::vector<std::tuple<int, int, std::string>> dbg_edges;
  std::string path_to_pin(int x0) {
    std::map<int, std::vector<std::pair<int, std::string>>> adj;
    for (auto& [a, b, t] : dbg_edges) { adj[a].push_back({b, t}); adj[b].push_back({a, t}); }
    std::map<int, std::string> pinned;
    for (auto& [a, t] : dbg_pins) pinned[a] = t;
    std::map<int, std::pair<int, std::string>> prev;
    std::vector<int> q{x0}; prev[x0] = {-1, ""};
    for (size_t i = 0; i < q.size(); ++i) {
      int v = q[i];
      if (pinned.count(v)) {
        std::string s = "pinned(" + pinned[v] + ") el " + std::to_string(v);
        while (prev[v].first >= 0) { s += " <-" + prev[v].second + "- " + std::to_string(prev[v].first); v = prev[v].first; }
        return s;
      }
      for (auto& [w, t] : adj[v]) if (!prev.count(w)) { prev[w] = {v, t}; q.push_back(w); }
    }
    return "no pin path (parity?)";
  }
  bool zero(int root) const { return zero_[root] != 0; }

 private:
  std::vector<int> parent_;
  std::vector<std::int8_t> parity_;
  std::vector<char> zero_;
};

/// The two node occurrences of every arc wedge (same order as Arc::wedges).
struct WedgeEnds {
  int from = -1, to = -1;
};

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
        uf.pin(3 * ends[a][i].from + j, "line");
        uf.pin(3 * ends[a][i].to + j, "line");
      }
    }
  }
  for (int n = 0; n < mc.n_nodes(); ++n) {
    const Node& node = mc.nodes[n];
    for (const NodeSectorLink& l : node.links) {
      const int oa = occ.of(NodeId(n), l.a);
      const Patch& patch = mc.patches[l.halfpatch.patch().idx];
      const int normal = dir_axis(halfpatch_normal(mc, l.halfpatch));
      if (l.b < 0 || patch.feature) uf.pin(3 * oa + normal, "bpatch");  // boundary / feature planes
      if (l.b < 0) continue;
      const int ob = occ.of(NodeId(n), l.b);
      const Rotation r = halfpatch_transition(mc, l.halfpatch).rotation;
      for (int i = 0; i < 3; ++i) {
        int sign = 1;
        const int j = r.image_of_axis(i, sign);
        uf.unite(3 * oa + i, 3 * ob + j, sign, "link");
      }
    }
    if (node.feature) {
      for (std::size_t s = 0; s < node.sectors.size(); ++s)
        for (int j = 0; j < 3; ++j) uf.pin(3 * occ.of(NodeId(n), static_cast<int>(s)) + j, "fnode");
    }
  }
}

/// The ties the zero elements need to stay valid to first order in epsilon (non-zero elements
/// absorb any small displacement): a zero arc stays axis-aligned; a zero patch stays in one plane
/// and its two long sides stay straight lines parallel to them; a block of zero extent along x
/// keeps both of its x-faces planar and perpendicular to x. These are the only ties: regular walls
/// away from zero elements may tilt by O(epsilon), which is what lets a zero element borrow space
/// where the critical entities leave none in a plane (paper Fig. 7 centre).
Result<bool> tie_zero_elements(const MotorcycleComplex& mc, const std::vector<std::int64_t>& length,
                               const Layout& lay, const std::vector<std::vector<WedgeEnds>>& ends,
                               ParityUnionFind& uf) {
  for (int a = 0; a < mc.n_arcs(); ++a) {
    if (length[a] != 0) continue;
    for (std::size_t i = 0; i < mc.arcs[a].wedges.size(); ++i) {
      const int k = dir_axis(mc.arcs[a].wedges[i].dir);
      for (int j = 0; j < 3; ++j)
        if (j != k) uf.unite(3 * ends[a][i].from + j, 3 * ends[a][i].to + j, 1, "zarc");
    }
  }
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
    for (const LoopNode& x : ln) uf.unite(3 * ln.front().occurrence + normal, 3 * x.occurrence + normal, 1, "zpatchN");
    // A zero extent along the axis of runs 1 and 3: runs 0 and 2 stay at constant height.
    for (int zero_run = 0; zero_run < 2; ++zero_run) {
      if (run_len[zero_run] != 0) continue;
      const int axis = dir_axis(runs[zero_run].dir);
      for (int long_run : {1 - zero_run, 3 - zero_run}) {
        int first = -1;
        const int n = static_cast<int>(ln.size());
        for (int i = 0; i < n; ++i) {
          // Nodes of a run: its own nodes and the first node of the next run.
          const bool in_run = ln[i].run == long_run || ln[(i + n - 1) % n].run == long_run;
          if (!in_run) continue;
          if (first < 0) first = ln[i].occurrence;
          uf.unite(3 * first + axis, 3 * ln[i].occurrence + axis, 1, "zpatchSide");
        }
      }
    }
  }
  std::vector<int> anchor(6 * static_cast<std::size_t>(mc.n_blocks()), -1);  // per block face
  for (int n = 0; n < mc.n_nodes(); ++n) {
    const auto& sectors = mc.nodes[n].sectors;
    for (std::size_t s = 0; s < sectors.size(); ++s) {
      const int b = sectors[s].block.idx, o = lay.occ.of(NodeId(n), static_cast<int>(s));
      for (Dir d : sides_of(sectors[s].location)) {
        const int k = dir_axis(d);
        if (lay.qbox_lo[b][k] != lay.qbox_hi[b][k]) continue;
        int& first = anchor[6 * b + d];
        if (first < 0) first = o;
        uf.unite(3 * o + k, 3 * first + k, 1, "zblockFace");
      }
    }
  }
  return true;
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
  if (arc.singular) s += " (singular)";
  else if (arc.feature) s += " (feature)";
  else if (arc.boundary) s += " (boundary)";
  return s + " from node " + std::to_string(arc.from.idx) + " to node " + std::to_string(arc.to.idx);
}

/// Dhat per element (integer) from the zero arcs; fails naming the arcs of a cycle.
Result<std::vector<std::int64_t>> displacements(const MotorcycleComplex& mc,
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
        return make_error(ErrorCode::StageFailed,
                          "blockwise: zero " + describe_arc(mc, a) + " cannot be collapsed: " +
                              (w == g.zero()
                                   ? "both of its ends are held on critical planes or lines "
                                     "across its direction"
                                   : "its ends are tied to one plane") +
                              "; raise its lower bound to 1 [from: " + uf.path_to_pin(3 * ends[a][i].from + k) + "] [to: " + uf.path_to_pin(3 * ends[a][i].to + k) + "]",
                          {a});
      }
      g.less(w, u, a);
    }
  }
  std::vector<int> f, cycle;
  if (!g.rank(f, cycle)) {
    std::string what = describe_arc(mc, cycle.front());
    for (std::size_t i = 1; i < cycle.size() && i < 8; ++i) what += ", " + describe_arc(mc, cycle[i]);
    if (cycle.size() > 8) what += ", ... (" + std::to_string(cycle.size()) + " arcs)";
    return make_error(ErrorCode::StageFailed,
                      "blockwise: zero arcs cannot be collapsed, they close a cycle of strict "
                      "order between tied planes or critical entities: " + what +
                          "; raise one of their lower bounds to 1",
                      cycle);
  }
  std::vector<std::int64_t> val(n_classes, 0);
  for (int c = 0; c < n_classes; ++c) {
    val[c] = f[2 * c] - f[2 * c + 1];
    plan.moved_sheets += val[c] != 0 ? 1 : 0;
  }
  std::vector<std::int64_t> d(n_elements, 0);
  for (int x = 0; x < n_elements; ++x) {
    int p = 1;
    const int r = uf.find(x, p);
    if (!uf.zero(r)) d[x] = p * val[cls[r]];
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
    for (int k = 0; k < 3; ++k) position[o][k] = Rational(quantized[o][k]) + e * Rational(dhat[o][k]);
}

Result<Layout> plan_layout(const MotorcycleComplex& mc, const std::vector<std::int64_t>& length) {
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
  auto tied = tie_zero_elements(mc, length, lay, *ends, uf);
  if (!tied) return tied.error();
  auto d = displacements(mc, length, *ends, uf, n_el, lay.plan);
  if (!d) return d.error();
  std::int64_t max_abs = 0;
  lay.dhat.resize(lay.occ.count());
  for (int o = 0; o < lay.occ.count(); ++o) {
    for (int k = 0; k < 3; ++k) {
      lay.dhat[o][k] = (*d)[3 * o + k];
      max_abs = std::max<std::int64_t>(max_abs, std::abs(lay.dhat[o][k]));
    }
  }
  lay.plan.denominator = 2 * max_abs + 2;  // |D| <= max / (2 max + 2) < 1/2
  lay.set_epsilon(Rational(1, lay.plan.denominator));
  return lay;
}

}  // namespace hexquant::blockwise
