// SPDX-License-Identifier: MIT
// Step 1 of the extraction (see extract.cpp): pieces, face crossings, named corners, and merges
// inside degenerate tets. All predicates are exact (exact_grid.h).
#include "extract/pieces.h"

#include <algorithm>

#include "extract/exact_grid.h"

namespace hexquant::extract_detail {

mpz_class to_mpz(Int128 x) {
  const bool neg = x < 0;
  const UInt128 u = neg ? static_cast<UInt128>(-(x + 1)) + 1 : static_cast<UInt128>(x);
  mpz_class hi(static_cast<unsigned long>(static_cast<std::uint64_t>(u >> 64)));
  mpz_class lo(static_cast<unsigned long>(static_cast<std::uint64_t>(u)));
  mpz_class r = (hi << 64) + lo;
  return neg ? mpz_class(-r) : r;
}

namespace {

ScaledTet<mpz_class> scale_tet(const ParamMesh& pm, int t) {
  ScaledTet<mpz_class> st;
  st.d = 1;
  for (int i = 0; i < 4; ++i) {
    for (int c = 0; c < 3; ++c) {
      mpz_lcm(st.d.get_mpz_t(), st.d.get_mpz_t(), pm.param(t, i)[c].get_den_mpz_t());
    }
  }
  // Offset: floor of the first corner, when it fits (else 0; the GMP path copes with anything).
  mpz_class fl;
  for (int c = 0; c < 3; ++c) {
    const Rational& q = pm.param(t, 0)[c];
    mpz_fdiv_q(fl.get_mpz_t(), q.get_num_mpz_t(), q.get_den_mpz_t());
    st.offset[c] = mpz_sizeinbase(fl.get_mpz_t(), 2) < 60 ? fl.get_si() : 0;
  }
  for (int i = 0; i < 4; ++i) {
    for (int c = 0; c < 3; ++c) {
      const Rational& q = pm.param(t, i)[c];
      st.p[i][c] = q.get_num() * (st.d / q.get_den()) - st.d * st.offset[c];
    }
  }
  return st;
}

bool fits_small(const ScaledTet<mpz_class>& st) {
  if (mpz_sizeinbase(st.d.get_mpz_t(), 2) > kSmallScaleBits) return false;
  for (const auto& p : st.p) {
    for (const auto& c : p) {
      if (mpz_sizeinbase(c.get_mpz_t(), 2) > kSmallCoordBits) return false;
    }
  }
  return true;
}

ScaledTet<Int128> narrow(const ScaledTet<mpz_class>& st) {
  ScaledTet<Int128> r;
  r.d = st.d.get_si();
  r.offset = st.offset;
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
    pl.o[i] = dot(pl.n[i], a);
    for (int j = 0; j < 3; ++j) pl.nd[i][j] = st.d * pl.n[i][j];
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
  const CubeSat<Int> tet_sat(st.p, st.d);
  std::vector<CubeSat<Int>> face_sat;
  face_sat.reserve(4);
  for (int i = 0; i < 4; ++i) {
    const auto fp = face_points(st, i);
    face_sat.emplace_back(fp, st.d);
  }
  // Simplices of t shared with inverted or skipped tets, for the taint test.
  std::vector<CubeSat<Int>> taint;
  for (int i = 0; i < 4; ++i) {
    if (cx.vertex_near_inverted[m.tet(t)[i]]) {
      const std::array<IVec<Int>, 1> v{st.p[i]};
      taint.emplace_back(v, st.d);
    }
  }
  for (int j = 0; j < 6; ++j) {
    if (cx.edge_near_inverted[m.tet_edge(t, j)]) {
      const std::array<IVec<Int>, 2> e{st.p[kTetEdge[j][0]], st.p[kTetEdge[j][1]]};
      taint.emplace_back(e, st.d);
    }
  }
  for (int i = 0; i < 4; ++i) {
    if (cx.face_near_inverted[m.tet_face(t, i)]) {
      const auto fp = face_points(st, i);
      taint.emplace_back(fp, st.d);
    }
  }

  Vec3i k;
  for (k[0] = lo[0]; k[0] <= hi[0]; ++k[0]) {
    for (k[1] = lo[1]; k[1] <= hi[1]; ++k[1]) {
      for (k[2] = lo[2]; k[2] <= hi[2]; ++k[2]) {
        if (!tet_sat.meets(k, Contact::Open)) continue;
        Piece pc;
        pc.tet = t;
        pc.k = k + st.offset;  // pieces carry chart coordinates
        for (int i = 0; i < 4; ++i)
          if (face_sat[i].meets(k, Contact::Open)) pc.face_mask |= 1u << i;
        for (const auto& s : taint) {
          if (s.meets(k, Contact::Closed)) {
            pc.tainted = true;
            break;
          }
        }
        pc.corner_begin = static_cast<int>(out.corners.size());
        std::array<Int, 4> f;
        for (int bits = 0; bits < 8; ++bits) {
          const Vec3i c{k[0] + (bits & 1), k[1] + ((bits >> 1) & 1), k[2] + ((bits >> 2) & 1)};
          pl.eval_grid(c, f);
          if (sign_of(f[0]) < 0 || sign_of(f[1]) < 0 || sign_of(f[2]) < 0 || sign_of(f[3]) < 0)
            continue;
          int verts[4], nv = 0;
          for (int i = 0; i < 4; ++i)
            if (sign_of(f[i]) > 0) verts[nv++] = i;
          VertexKey key;
          bool boundary = false;
          if (!make_key(cx, t, std::span<const int>(verts, nv), c + st.offset, key, boundary)) {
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
          if (make_key(cx, t, std::span<const int>(verts.begin(), verts.size()), c + st.offset,
                       key, boundary))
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

}  // namespace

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

bool tet_too_large(const ParamMesh& pm, int t, std::int64_t max_cubes) {
  bool gmp = false;
  return with_scaled_tet(pm, t, gmp, [&](const auto& st) {
    Vec3i lo, hi;
    if (!cube_range(st, lo, hi)) return true;
    std::int64_t count = 1;
    for (int j = 0; j < 3; ++j) {
      count *= std::max<std::int64_t>(0, hi[j] - lo[j] + 1);
      if (count > max_cubes) return true;
    }
    return false;
  });
}

bool collect_tet(const Context& cx, int t, Pieces& out, ExtractStats& stats) {
  bool gmp = false;
  with_scaled_tet(cx.pm, t, gmp, [&](const auto& st) {
    if (cx.kind(t) > 0) {
      collect_pieces(cx, t, st, out, stats);
    } else {
      merge_degenerate(cx, t, st, out, stats);
    }
  });
  return gmp;
}

bool open_face_meets(const ParamMesh& pm, int t, int i, const Vec3i& k) {
  bool used_gmp = false;
  return with_scaled_tet(pm, t, used_gmp, [&](const auto& st) {
    using Int = std::decay_t<decltype(st.d)>;
    const auto fp = face_points(st, i);
    if (is_zero(cross(sub(fp[1], fp[0]), sub(fp[2], fp[0])))) return false;
    return meets_cube<Int>(fp, st.d, k - st.offset, Contact::Open);
  });
}

}  // namespace hexquant::extract_detail
