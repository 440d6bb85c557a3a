// SPDX-License-Identifier: MIT
// Hex extraction as the pre-image of the integer grid.
//
// A hex of an integer-grid map is a connected component of the pre-image of an open unit cube
// (k, k+1)^3 (hexex.md §1: the hex cells are bounded by the pre-images of the integer planes).
// Instead of HexEx's darts we build these components directly:
//  1. pieces: for every positively oriented tet t and every unit cube c of its chart whose open
//     interior meets the open tet (exact separating-axis test), one piece (t, c); its closure is
//     closed(t) ∩ closed(c).
//  2. cells: two pieces are joined when the open triangle of their common face meets the open
//     cube; the cube is carried across the face by the face transition. A breadth-first search
//     carries each piece's transition into the chart of the cell's first piece, so a cell that
//     wraps around (multi-sheeted, a holonomy inside the cube) is detected exactly.
//  3. corners: every cube corner lying in the closed tet of one of the cell's pieces is located
//     in the relative interior of exactly one tet-mesh simplex (zero pattern of its exact
//     barycentric coordinates) and named by that simplex and its integer parameter in the
//     simplex's canonical chart (hexex.md §3: every grid point is found once, chart-free).
//  4. a cell with 8 consistent, distinct corners is emitted as one hex, in the local frame of its
//     first piece's (positively oriented) chart, i.e. right-handed, in VTK order.
// Defects: inverted tets contribute no pieces, and every cell whose closure touches an inverted
// tet is skipped (no HexEx cancellation, see README); degenerate tets contribute no pieces, face
// crossings into them are bridged to the positive tets on the other side, and grid points that
// collapse onto each other inside them are merged (hexex.md §7, "degenerate cells").
#include <algorithm>
#include <deque>
#include <numeric>
#include <unordered_map>

#include "core/predicates.h"
#include "extract/exact_grid.h"
#include "extract/extract.h"
#include "extract/grid_transition.h"

namespace hexquant {

using namespace extract_detail;

namespace extract_detail {

mpz_class to_mpz(Int128 x) {
  const bool neg = x < 0;
  const UInt128 u = neg ? static_cast<UInt128>(-(x + 1)) + 1 : static_cast<UInt128>(x);
  mpz_class hi(static_cast<unsigned long>(static_cast<std::uint64_t>(u >> 64)));
  mpz_class lo(static_cast<unsigned long>(static_cast<std::uint64_t>(u)));
  mpz_class r = (hi << 64) + lo;
  return neg ? mpz_class(-r) : r;
}

}  // namespace extract_detail

namespace {

constexpr int kBitsToVtk[8] = {0, 1, 3, 2, 4, 5, 7, 6};

enum class SimplexKind : std::int8_t { Vertex = 0, Edge = 1, Face = 2, Cell = 3 };

/// A grid point, named by the tet-mesh simplex containing it in its relative interior and its
/// integer parameter in that simplex's canonical chart (tet-mesh vertices need no parameter).
struct VertexKey {
  std::int64_t x = 0, y = 0, z = 0;
  std::int32_t id = 0;
  SimplexKind kind = SimplexKind::Vertex;
  bool operator==(const VertexKey&) const = default;
};
struct VertexKeyHash {
  std::size_t operator()(const VertexKey& k) const {
    std::uint64_t h = static_cast<std::uint64_t>(k.id) * 0x9E3779B97F4A7C15ull +
                      static_cast<std::uint64_t>(k.kind);
    for (std::int64_t v : {k.x, k.y, k.z}) {
      h ^= static_cast<std::uint64_t>(v) + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
    }
    return static_cast<std::size_t>(h);
  }
};

struct Piece {
  int tet = -1;
  Vec3i k;                      // cube [k, k+1]^3 in the tet's chart
  std::uint8_t face_mask = 0;   // local faces whose open triangle meets the open cube
  bool tainted = false;         // closed cube touches a simplex of an inverted tet
  bool bad_corner = false;      // a corner could not be named (non-integer transition)
  int corner_begin = 0, corner_end = 0;
};
struct CornerRec {
  std::uint8_t bits = 0;  // corner k + (bit0, bit1, bit2) of the piece's cube
  int node = -1;
};

/// Grid-point nodes with union-find (merges across degenerate tets).
struct NodeTable {
  std::unordered_map<VertexKey, int, VertexKeyHash> index;
  std::vector<Vec3d> pos;
  std::vector<char> has_pos, boundary;
  std::vector<int> parent;
  int get(const VertexKey& key) {
    auto [it, inserted] = index.try_emplace(key, static_cast<int>(parent.size()));
    if (inserted) {
      pos.push_back({0, 0, 0});
      has_pos.push_back(0);
      boundary.push_back(0);
      parent.push_back(it->second);
    }
    return it->second;
  }
  int find(int a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  }
  bool unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a == b) return false;
    if (b < a) std::swap(a, b);
    parent[b] = a;
    return true;
  }
};

struct Context {
  const ParamMesh& pm;
  const ParamAnalysis& pa;
  const ExtractOptions& opt;
  const TetMesh& m;
  std::vector<GridTransition> face_tr;     // per face, side 0 -> side 1
  std::vector<GridTransition> edge_canon;  // per (tet, local edge): chart -> edge's canonical
  std::vector<char> vertex_near_inverted, edge_near_inverted, face_near_inverted;
  std::vector<char> tet_skipped;           // inverted or oversized: no pieces, taints
  Context(const ParamMesh& p, const ParamAnalysis& a, const ExtractOptions& o)
      : pm(p), pa(a), opt(o), m(p.mesh) {}

  int kind(int t) const { return pa.param_sign[t]; }
  GridTransition halfface_tr(int h) const {
    const GridTransition& f = face_tr[h >> 1];
    return (h & 1) ? f.inverse() : f;
  }
};

ScaledTet<mpz_class> scale_tet(const ParamMesh& pm, int t) {
  ScaledTet<mpz_class> st;
  st.d = 1;
  for (int i = 0; i < 4; ++i) {
    for (int c = 0; c < 3; ++c) {
      mpz_lcm(st.d.get_mpz_t(), st.d.get_mpz_t(), pm.param(t, i)[c].get_den_mpz_t());
    }
  }
  for (int i = 0; i < 4; ++i) {
    for (int c = 0; c < 3; ++c) {
      const Rational& q = pm.param(t, i)[c];
      st.p[i][c] = q.get_num() * (st.d / q.get_den());
    }
  }
  return st;
}

bool fits_small(const ScaledTet<mpz_class>& st) {
  if (mpz_sizeinbase(st.d.get_mpz_t(), 2) > 36) return false;
  for (const auto& p : st.p) {
    for (const auto& c : p) {
      if (mpz_sizeinbase(c.get_mpz_t(), 2) > 37) return false;
    }
  }
  return true;
}

ScaledTet<Int128> narrow(const ScaledTet<mpz_class>& st) {
  ScaledTet<Int128> r;
  r.d = st.d.get_si();
  for (int i = 0; i < 4; ++i)
    for (int c = 0; c < 3; ++c) r.p[i][c] = st.p[i][c].get_si();
  return r;
}

/// Calls f(scaled tet) with the 128-bit instantiation when it is exact, else with GMP integers.
template <class F>
auto with_scaled_tet(const ParamMesh& pm, int t, bool& used_gmp, F&& f) {
  ScaledTet<mpz_class> big = scale_tet(pm, t);
  used_gmp = !fits_small(big);
  if (!used_gmp) return f(narrow(big));
  return f(big);
}

template <class Int>
TetPlanes<Int> planes_of(const ScaledTet<Int>& st) {
  TetPlanes<Int> pl;
  for (int i = 0; i < 4; ++i) {
    const IVec<Int>& a = st.p[kTetFace[i][0]];
    const IVec<Int>& b = st.p[kTetFace[i][1]];
    const IVec<Int>& c = st.p[kTetFace[i][2]];
    pl.n[i] = cross(sub(c, a), sub(b, a));  // inward: kTetFace is outward
    pl.a[i] = a;
  }
  pl.det = pl.eval(0, st.p[0]);
  return pl;
}

template <class Int>
std::array<IVec<Int>, 3> face_points(const ScaledTet<Int>& st, int i) {
  return {st.p[kTetFace[i][0]], st.p[kTetFace[i][1]], st.p[kTetFace[i][2]]};
}

int local_edge(int a, int b) {
  for (int j = 0; j < 6; ++j) {
    if ((kTetEdge[j][0] == a && kTetEdge[j][1] == b) ||
        (kTetEdge[j][0] == b && kTetEdge[j][1] == a))
      return j;
  }
  return -1;
}

/// Names the grid point c (chart of t) lying in the relative interior of the simplex of t given
/// by its local vertices `verts` (1 to 4 of them). Returns false if the canonical chart is not
/// reachable by integer transitions (only for maps that are not integer-grid maps).
bool make_key(const Context& cx, int t, std::span<const int> verts, const Vec3i& c,
              VertexKey& key, bool& on_boundary) {
  const TetMesh& m = cx.m;
  key = VertexKey{};
  switch (verts.size()) {
    case 1:
      key.kind = SimplexKind::Vertex;
      key.id = m.tet(t)[verts[0]];
      on_boundary = m.is_boundary_vertex(key.id);
      return true;
    case 2: {
      const int j = local_edge(verts[0], verts[1]);
      const GridTransition& tr = cx.edge_canon[6 * static_cast<std::size_t>(t) + j];
      if (!tr.valid) return false;
      const Vec3i x = tr.apply(c);
      key = {x[0], x[1], x[2], m.tet_edge(t, j), SimplexKind::Edge};
      on_boundary = m.is_boundary_edge(key.id);
      return true;
    }
    case 3: {
      int i = 0 + 1 + 2 + 3 - verts[0] - verts[1] - verts[2];  // the missing local vertex
      const int h = m.tet_halfface(t, i);
      Vec3i x = c;
      if (h & 1) {
        const GridTransition tr = cx.halfface_tr(h);
        if (!tr.valid) return false;
        x = tr.apply(c);
      }
      key = {x[0], x[1], x[2], h >> 1, SimplexKind::Face};
      on_boundary = m.is_boundary_face(h >> 1);
      return true;
    }
    default:
      key = {c[0], c[1], c[2], t, SimplexKind::Cell};
      on_boundary = false;
      return true;
  }
}

/// Pre-image of a grid point from its exact barycentric coordinates f_i / det in tet t. The
/// coordinates are canonical rationals and summed in global vertex order, so every tet containing
/// the point gives the same double.
template <class Int>
Vec3d pre_image(const TetMesh& m, int t, const std::array<Int, 4>& f, const Int& det) {
  const mpz_class den = to_mpz(det);
  std::array<int, 4> order{0, 1, 2, 3};
  std::sort(order.begin(), order.end(), [&](int a, int b) { return m.tet(t)[a] < m.tet(t)[b]; });
  Vec3d x{0, 0, 0};
  for (int i : order) {
    if (sign_of(f[i]) == 0) continue;
    mpq_class l(to_mpz(f[i]), den);
    l.canonicalize();
    x += l.get_d() * m.position(m.tet(t)[i]);
  }
  return x;
}

struct Pieces {
  std::vector<Piece> list;
  std::vector<CornerRec> corners;
  std::vector<int> tet_begin;  // pieces of tet t: [tet_begin[t], tet_begin[t + 1])
  NodeTable nodes;
};

/// Bounding box of the unit cubes that can meet the open tet: [lo, hi] per axis.
template <class Int>
bool cube_range(const ScaledTet<Int>& st, Vec3i& lo, Vec3i& hi) {
  for (int j = 0; j < 3; ++j) {
    Int mn = st.p[0][j], mx = mn;
    for (int i = 1; i < 4; ++i) {
      if (st.p[i][j] < mn) mn = st.p[i][j];
      if (st.p[i][j] > mx) mx = st.p[i][j];
    }
    const Int l = floor_div(mn, st.d);
    const Int h = Int(-floor_div(Int(-mx), st.d) - 1);  // ceil(mx / d) - 1
    if (!fits_int64(l) || !fits_int64(h)) return false;
    lo[j] = to_int64(l);
    hi[j] = to_int64(h);
  }
  return true;
}

/// Step 1 for one positively oriented tet: its pieces, face masks, taint and named corners.
template <class Int>
void collect_pieces(const Context& cx, int t, const ScaledTet<Int>& st, Pieces& out,
                    ExtractStats& stats) {
  const TetMesh& m = cx.m;
  Vec3i lo, hi;
  if (!cube_range(st, lo, hi)) return;  // excluded before (tet_skipped)
  const TetPlanes<Int> pl = planes_of(st);
  // Simplices of t shared with inverted or skipped tets, as point lists for the taint test.
  std::vector<std::vector<IVec<Int>>> taint;
  for (int i = 0; i < 4; ++i)
    if (cx.vertex_near_inverted[m.tet(t)[i]]) taint.push_back({st.p[i]});
  for (int j = 0; j < 6; ++j)
    if (cx.edge_near_inverted[m.tet_edge(t, j)])
      taint.push_back({st.p[kTetEdge[j][0]], st.p[kTetEdge[j][1]]});
  for (int i = 0; i < 4; ++i)
    if (cx.face_near_inverted[m.tet_face(t, i)]) {
      const auto fp = face_points(st, i);
      taint.push_back({fp.begin(), fp.end()});
    }

  Vec3i k;
  for (k[0] = lo[0]; k[0] <= hi[0]; ++k[0]) {
    for (k[1] = lo[1]; k[1] <= hi[1]; ++k[1]) {
      for (k[2] = lo[2]; k[2] <= hi[2]; ++k[2]) {
        if (!meets_cube<Int>(st.p, st.d, k, Contact::Open)) continue;
        Piece pc;
        pc.tet = t;
        pc.k = k;
        for (int i = 0; i < 4; ++i) {
          const auto fp = face_points(st, i);
          if (meets_cube<Int>(fp, st.d, k, Contact::Open)) pc.face_mask |= 1u << i;
        }
        for (const auto& s : taint) {
          if (meets_cube<Int>(s, st.d, k, Contact::Closed)) {
            pc.tainted = true;
            break;
          }
        }
        pc.corner_begin = static_cast<int>(out.corners.size());
        for (int bits = 0; bits < 8; ++bits) {
          const Vec3i c{k[0] + (bits & 1), k[1] + ((bits >> 1) & 1), k[2] + ((bits >> 2) & 1)};
          const IVec<Int> x = st.grid(c);
          std::array<Int, 4> f;
          bool inside = true;
          for (int i = 0; i < 4 && inside; ++i) {
            f[i] = pl.eval(i, x);
            inside = sign_of(f[i]) >= 0;
          }
          if (!inside) continue;
          int verts[4], nv = 0;
          for (int i = 0; i < 4; ++i)
            if (sign_of(f[i]) > 0) verts[nv++] = i;
          VertexKey key;
          bool boundary = false;
          if (!make_key(cx, t, std::span<const int>(verts, nv), c, key, boundary)) {
            pc.bad_corner = true;
            continue;
          }
          const int node = out.nodes.get(key);
          if (!out.nodes.has_pos[node]) {
            out.nodes.pos[node] = pre_image(m, t, f, pl.det);
            out.nodes.has_pos[node] = 1;
            out.nodes.boundary[node] = boundary;
          }
          out.corners.push_back({static_cast<std::uint8_t>(bits), node});
        }
        pc.corner_end = static_cast<int>(out.corners.size());
        out.list.push_back(pc);
      }
    }
  }
}

/// Grid points that a degenerate tet collapses onto each other: every grid point of its closed
/// (flat) image lying in the relative interior of two or more of its simplices names one point.
template <class Int>
void merge_degenerate(const Context& cx, int t, const ScaledTet<Int>& st, Pieces& out,
                      ExtractStats& stats) {
  Vec3i lo, hi;
  for (int j = 0; j < 3; ++j) {
    Int mn = st.p[0][j], mx = mn;
    for (int i = 1; i < 4; ++i) {
      if (st.p[i][j] < mn) mn = st.p[i][j];
      if (st.p[i][j] > mx) mx = st.p[i][j];
    }
    const Int l = Int(-floor_div(Int(-mn), st.d)), h = floor_div(mx, st.d);
    if (!fits_int64(l) || !fits_int64(h)) return;
    lo[j] = to_int64(l);
    hi[j] = to_int64(h);
  }
  std::int64_t count = 1;
  for (int j = 0; j < 3; ++j) count *= std::max<std::int64_t>(0, hi[j] - lo[j] + 1);
  if (count > cx.opt.max_cubes_per_tet) {
    ++stats.oversized_tets;
    return;
  }
  auto in_edge = [&](const IVec<Int>& x, int a, int b) {
    const IVec<Int> e = sub(st.p[b], st.p[a]);
    if (is_zero(e) || !is_zero(cross(e, sub(x, st.p[a])))) return false;
    return sign_of(dot(e, sub(x, st.p[a]))) > 0 && sign_of(dot(e, sub(st.p[b], x))) > 0;
  };
  auto in_face = [&](const IVec<Int>& x, int a, int b, int c) {
    const IVec<Int>&pa = st.p[a], &pb = st.p[b], &pc = st.p[c];
    const IVec<Int> n = cross(sub(pb, pa), sub(pc, pa));
    if (is_zero(n) || sign_of(dot(n, sub(x, pa))) != 0) return false;
    return sign_of(dot(n, cross(sub(pb, pa), sub(x, pa)))) > 0 &&
           sign_of(dot(n, cross(sub(pc, pb), sub(x, pb)))) > 0 &&
           sign_of(dot(n, cross(sub(pa, pc), sub(x, pc)))) > 0;
  };
  Vec3i c;
  std::vector<int> found;
  for (c[0] = lo[0]; c[0] <= hi[0]; ++c[0]) {
    for (c[1] = lo[1]; c[1] <= hi[1]; ++c[1]) {
      for (c[2] = lo[2]; c[2] <= hi[2]; ++c[2]) {
        const IVec<Int> x = st.grid(c);
        found.clear();
        auto add = [&](std::initializer_list<int> verts) {
          VertexKey key;
          bool boundary = false;
          if (make_key(cx, t, std::span<const int>(verts.begin(), verts.size()), c, key,
                       boundary))
            found.push_back(out.nodes.get(key));
        };
        for (int i = 0; i < 4; ++i)
          if (x == st.p[i]) add({i});
        for (int j = 0; j < 6; ++j)
          if (in_edge(x, kTetEdge[j][0], kTetEdge[j][1])) add({kTetEdge[j][0], kTetEdge[j][1]});
        for (int i = 0; i < 4; ++i)
          if (in_face(x, kTetFace[i][0], kTetFace[i][1], kTetFace[i][2]))
            add({kTetFace[i][0], kTetFace[i][1], kTetFace[i][2]});
        for (std::size_t a = 1; a < found.size(); ++a)
          stats.merged_vertices += out.nodes.unite(found[0], found[a]) ? 1 : 0;
      }
    }
  }
}

void prepare(Context& cx, ExtractStats& stats) {
  const TetMesh& m = cx.m;
  cx.face_tr.assign(m.n_faces(), GridTransition{});
  for (int f = 0; f < m.n_faces(); ++f) {
    if (m.is_boundary_face(f)) continue;
    if (cx.pa.face_rotation[f] < 0) {
      cx.face_tr[f].valid = false;
      continue;
    }
    cx.face_tr[f] = GridTransition::from(cx.pa.transition(2 * f));
  }
  cx.edge_canon.assign(6 * static_cast<std::size_t>(m.n_tets()), GridTransition{});
  for (int e = 0; e < m.n_edges(); ++e) {
    const auto tets = m.edge_tets(e);
    const auto faces = m.edge_faces(e);
    GridTransition acc;
    for (std::size_t k = 0; k < tets.size(); ++k) {
      const int t = tets[k];
      if (k > 0) {
        const int f = faces[k];
        const int h = m.halfface_tet(2 * f) == t ? 2 * f : 2 * f + 1;
        acc = cx.halfface_tr(h).then(acc);
      }
      for (int j = 0; j < 6; ++j)
        if (m.tet_edge(t, j) == e) cx.edge_canon[6 * static_cast<std::size_t>(t) + j] = acc;
    }
  }
  cx.tet_skipped.assign(m.n_tets(), 0);
  for (int t = 0; t < m.n_tets(); ++t) {
    const int s = cx.kind(t);
    if (s > 0) ++stats.proper_tets;
    if (s < 0) ++stats.inverted_tets;
    if (s == 0) ++stats.degenerate_tets;
    cx.tet_skipped[t] = s < 0;
  }
}

void mark_near_skipped(Context& cx) {
  const TetMesh& m = cx.m;
  cx.vertex_near_inverted.assign(m.n_vertices(), 0);
  cx.edge_near_inverted.assign(m.n_edges(), 0);
  cx.face_near_inverted.assign(m.n_faces(), 0);
  for (int t = 0; t < m.n_tets(); ++t) {
    if (!cx.tet_skipped[t]) continue;
    for (int i = 0; i < 4; ++i) {
      cx.vertex_near_inverted[m.tet(t)[i]] = 1;
      cx.face_near_inverted[m.tet_face(t, i)] = 1;
    }
    for (int j = 0; j < 6; ++j) cx.edge_near_inverted[m.tet_edge(t, j)] = 1;
  }
}

int find_piece(const Pieces& p, int t, const Vec3i& k) {
  auto less = [](const Vec3i& a, const Vec3i& b) {
    return std::lexicographical_compare(a.c.begin(), a.c.end(), b.c.begin(), b.c.end());
  };
  const auto first = p.list.begin() + p.tet_begin[t];
  const auto last = p.list.begin() + p.tet_begin[t + 1];
  const auto it = std::lower_bound(first, last, k,
                                   [&](const Piece& pc, const Vec3i& key) { return less(pc.k, key); });
  if (it == last || !(it->k == k)) return -1;
  return static_cast<int>(it - p.list.begin());
}

struct CellFlags {
  bool near_inverted = false, open = false, inconsistent = false;
};

/// A piece reached across a face: the piece, and the transition from its chart into the chart
/// of the piece the crossing started from.
struct Crossing {
  int piece;
  GridTransition to_start;
};

bool open_face_meets(const ParamMesh& pm, int t, int i, const Vec3i& k, bool& used_gmp) {
  return with_scaled_tet(pm, t, used_gmp, [&](const auto& st) {
    using Int = std::decay_t<decltype(st.d)>;
    const auto fp = face_points(st, i);
    if (is_zero(cross(sub(fp[1], fp[0]), sub(fp[2], fp[0])))) return false;
    return meets_cube<Int>(fp, st.d, k, Contact::Open);
  });
}

/// Pieces on the far side of local face i of piece p; routes through clusters of degenerate tets.
void cross_face(const Context& cx, const Pieces& pcs, int p, int i, std::vector<Crossing>& out,
                CellFlags& flags, ExtractStats& stats) {
  const TetMesh& m = cx.m;
  const Piece& pc = pcs.list[p];
  struct State {
    int tet;
    Vec3i k;
    GridTransition to_start;  // chart of tet -> chart of pc.tet
  };
  std::vector<State> stack;
  std::vector<std::pair<int, Vec3i>> visited;
  auto step = [&](int h, const Vec3i& k, const GridTransition& to_start) {
    const int t2 = m.halfface_tet(h ^ 1);
    if (t2 < 0) {
      flags.open = true;  // an open cube crosses the boundary: boundary not on integer planes
      return;
    }
    const GridTransition tr = cx.halfface_tr(h);
    if (!tr.valid) {
      flags.open = true;
      return;
    }
    const Vec3i k2 = tr.cube(k);
    const GridTransition back = tr.inverse().then(to_start);
    if (cx.kind(t2) < 0 || cx.tet_skipped[t2]) {
      flags.near_inverted = true;
      return;
    }
    if (cx.kind(t2) == 0) {
      for (const auto& [vt, vk] : visited)
        if (vt == t2 && vk == k2) return;
      if (static_cast<int>(visited.size()) >= cx.opt.max_bridge_tets) {
        flags.open = true;
        return;
      }
      visited.push_back({t2, k2});
      stack.push_back({t2, k2, back});
      ++stats.bridged_degenerate_faces;
      return;
    }
    const int q = find_piece(pcs, t2, k2);
    if (q < 0) {
      flags.inconsistent = true;
      return;
    }
    out.push_back({q, back});
  };
  step(m.tet_halfface(pc.tet, i), pc.k, GridTransition{});
  while (!stack.empty()) {
    const State s = stack.back();
    stack.pop_back();
    for (int g = 0; g < 4; ++g) {
      bool gmp = false;
      if (!open_face_meets(cx.pm, s.tet, g, s.k, gmp)) continue;
      step(m.tet_halfface(s.tet, g), s.k, s.to_start);
    }
  }
}

}  // namespace

Rational parametric_volume(const ParamMesh& pm) {
  Rational sum = 0;
  for (int t = 0; t < pm.mesh.n_tets(); ++t)
    sum += det3(pm.param(t, 0), pm.param(t, 1), pm.param(t, 2), pm.param(t, 3));
  sum /= 6;
  sum.canonicalize();
  return sum;
}

Result<ExtractResult> extract_hex_mesh(const ParamMesh& igm, const ParamAnalysis& pa,
                                       const ExtractOptions& options) {
  Stopwatch clock;
  ExtractResult res;
  ExtractStats& stats = res.stats;
  const TetMesh& m = igm.mesh;
  stats.tets = m.n_tets();
  if (static_cast<int>(pa.param_sign.size()) != m.n_tets() ||
      static_cast<int>(pa.face_rotation.size()) != m.n_faces())
    return make_error(ErrorCode::StageFailed, "extract: the analysis does not belong to this map");
  stats.igm = check_integer_grid_map(igm, pa);
  if (!stats.igm.ok() && !options.force) {
    return make_error(ErrorCode::InvalidInput,
                      (igm.source.empty() ? std::string("input") : igm.source) +
                          ": not an integer-grid map: " + stats.igm.first_problem,
                      stats.igm.offending);
  }

  Context cx(igm, pa, options);
  prepare(cx, stats);

  // Step 1: pieces (positive tets) and merges (degenerate tets).
  Pieces pcs;
  pcs.tet_begin.assign(m.n_tets() + 1, 0);
  // Oversized tets are only known after scaling; decide them first so that taint is complete.
  std::vector<char> oversized(m.n_tets(), 0);
  for (int t = 0; t < m.n_tets(); ++t) {
    if (cx.kind(t) <= 0) continue;
    bool gmp = false;
    const bool too_big = with_scaled_tet(igm, t, gmp, [&](const auto& st) {
      Vec3i lo, hi;
      if (!cube_range(st, lo, hi)) return true;
      std::int64_t count = 1;
      for (int j = 0; j < 3; ++j) {
        count *= std::max<std::int64_t>(0, hi[j] - lo[j] + 1);
        if (count > options.max_cubes_per_tet) return true;
      }
      return false;
    });
    if (too_big) cx.tet_skipped[t] = 1;
  }
  mark_near_skipped(cx);
  for (int t = 0; t < m.n_tets(); ++t) {
    pcs.tet_begin[t] = static_cast<int>(pcs.list.size());
    const int s = cx.kind(t);
    if (s < 0) continue;
    if (cx.tet_skipped[t]) {
      ++stats.oversized_tets;
      continue;
    }
    bool gmp = false;
    with_scaled_tet(igm, t, gmp, [&](const auto& st) {
      if (s > 0) {
        collect_pieces(cx, t, st, pcs, stats);
      } else {
        merge_degenerate(cx, t, st, pcs, stats);
      }
    });
    stats.exact_fallback_tets += gmp ? 1 : 0;
  }
  pcs.tet_begin[m.n_tets()] = static_cast<int>(pcs.list.size());
  stats.pieces = static_cast<std::int64_t>(pcs.list.size());
  options.logger.verbose("extract: " + std::to_string(stats.pieces) + " tet/cube pieces, " +
                         std::to_string(pcs.nodes.parent.size()) + " grid points");

  // Step 2: cells by breadth-first search over face crossings.
  const int np = static_cast<int>(pcs.list.size());
  std::vector<int> cell_of(np, -1);
  std::vector<GridTransition> to_root(np);
  std::vector<int> order;
  order.reserve(np);
  std::vector<Crossing> crossings;
  std::vector<std::array<int, 8>> hex_nodes;
  for (int start = 0; start < np; ++start) {
    if (cell_of[start] >= 0) continue;
    const int cell = stats.cells++;
    CellFlags flags;
    const std::size_t first = order.size();
    cell_of[start] = cell;
    to_root[start] = GridTransition{};
    order.push_back(start);
    for (std::size_t qi = first; qi < order.size(); ++qi) {
      const int p = order[qi];
      const Piece& pc = pcs.list[p];
      flags.near_inverted = flags.near_inverted || pc.tainted;
      flags.inconsistent = flags.inconsistent || pc.bad_corner;
      for (int i = 0; i < 4; ++i) {
        if (!(pc.face_mask & (1u << i))) continue;
        crossings.clear();
        cross_face(cx, pcs, p, i, crossings, flags, stats);
        for (const Crossing& c : crossings) {
          const GridTransition tr = c.to_start.then(to_root[p]);
          if (cell_of[c.piece] < 0) {
            cell_of[c.piece] = cell;
            to_root[c.piece] = tr;
            order.push_back(c.piece);
          } else if (cell_of[c.piece] != cell || !(to_root[c.piece] == tr)) {
            flags.inconsistent = true;  // multi-sheeted: the cube wraps around a holonomy
          }
        }
      }
    }
    if (flags.near_inverted) {
      ++stats.skipped_cells_near_inverted;
      continue;
    }
    if (flags.open) {
      ++stats.skipped_cells_open;
      continue;
    }
    // Step 3: corners in the root chart's local frame.
    const Vec3i k0 = pcs.list[start].k;
    std::array<int, 8> slot;
    slot.fill(-1);
    bool ok = !flags.inconsistent;
    for (std::size_t qi = first; qi < order.size() && ok; ++qi) {
      const Piece& pc = pcs.list[order[qi]];
      for (int ci = pc.corner_begin; ci < pc.corner_end && ok; ++ci) {
        const CornerRec& cr = pcs.corners[ci];
        const Vec3i c{pc.k[0] + (cr.bits & 1), pc.k[1] + ((cr.bits >> 1) & 1),
                      pc.k[2] + ((cr.bits >> 2) & 1)};
        const Vec3i r = to_root[order[qi]].apply(c) - k0;
        int bits = 0;
        for (int j = 0; j < 3; ++j) {
          if (r[j] < 0 || r[j] > 1) ok = false;
          bits |= static_cast<int>(r[j] & 1) << j;
        }
        if (!ok) break;
        const int node = pcs.nodes.find(cr.node);
        if (slot[bits] >= 0 && slot[bits] != node) ok = false;
        slot[bits] = node;
      }
    }
    for (int s : slot) ok = ok && s >= 0;
    if (!ok) {
      ++stats.skipped_cells_inconsistent;
      continue;
    }
    std::array<int, 8> sorted = slot;
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) {
      ++stats.skipped_cells_repeated_vertex;
      continue;
    }
    std::array<int, 8> hex;
    for (int bits = 0; bits < 8; ++bits) hex[kBitsToVtk[bits]] = slot[bits];
    hex_nodes.push_back(hex);
  }

  // Step 4: output vertices, one per used node class; merged classes take the centroid of their
  // members on the boundary if any, else of all members (hexex.md §9).
  NodeTable& nodes = pcs.nodes;
  const int nn = static_cast<int>(nodes.parent.size());
  std::vector<int> out_id(nn, -1);
  for (auto& hex : hex_nodes) {
    for (int& v : hex) {
      if (out_id[v] < 0) {
        out_id[v] = res.mesh.n_vertices();
        res.mesh.vertices.push_back({0, 0, 0});
      }
      v = out_id[v];
    }
  }
  res.mesh.hexes = std::move(hex_nodes);
  std::vector<Vec3d> sum_all(res.mesh.vertices.size(), {0, 0, 0});
  std::vector<Vec3d> sum_bnd(res.mesh.vertices.size(), {0, 0, 0});
  std::vector<int> n_all(res.mesh.vertices.size(), 0), n_bnd(res.mesh.vertices.size(), 0);
  for (int a = 0; a < nn; ++a) {
    const int o = out_id[nodes.find(a)];
    if (o < 0 || !nodes.has_pos[a]) continue;
    sum_all[o] += nodes.pos[a];
    ++n_all[o];
    if (nodes.boundary[a]) {
      sum_bnd[o] += nodes.pos[a];
      ++n_bnd[o];
    }
  }
  for (int o = 0; o < res.mesh.n_vertices(); ++o) {
    if (n_bnd[o] > 0) {
      res.mesh.vertices[o] = n_bnd[o] == 1 ? sum_bnd[o] : (1.0 / n_bnd[o]) * sum_bnd[o];
    } else if (n_all[o] > 0) {
      res.mesh.vertices[o] = n_all[o] == 1 ? sum_all[o] : (1.0 / n_all[o]) * sum_all[o];
    }
  }
  stats.hexes = res.mesh.n_hexes();
  stats.seconds = clock.seconds();
  options.logger.info("extract: " + std::to_string(stats.hexes) + " hexes, " +
                      std::to_string(res.mesh.n_vertices()) + " vertices" +
                      (stats.skipped_cells() > 0
                           ? ", " + std::to_string(stats.skipped_cells()) + " cells skipped"
                           : std::string()) +
                      " in " + std::to_string(stats.seconds) + " s");
  return res;
}

}  // namespace hexquant
