// SPDX-License-Identifier: MIT
// Step 3 of the rasterizing extractor (see raster.h): hexes by tracing between the corners.
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <atomic>

#include "extract/raster.h"

namespace hexquant::extract_detail {
namespace {

constexpr int kBitsToVtk[8] = {0, 1, 3, 2, 4, 5, 7, 6};  // local corner bits (u, v, w) -> VTK
constexpr int kMaxSteps = 100000;

Vec3i octant_vector(int code) {
  return {(code & 1) ? 1 : -1, (code & 2) ? 1 : -1, (code & 4) ? 1 : -1};
}
int octant_code(const Vec3i& s) {
  return (s[0] > 0 ? 1 : 0) | (s[1] > 0 ? 2 : 0) | (s[2] > 0 ? 4 : 0);
}

/// First nonzero sign of a sequence (the sign of a polynomial in an infinitesimal e).
int lexsign(int a, int b, int c, int d = 0) {
  return a != 0 ? a : b != 0 ? b : c != 0 ? c : d;
}

int edge_between(int i, int k, int& p, int& r) {
  int v[2], n = 0;
  for (int a = 0; a < 4; ++a)
    if (a != i && a != k) v[n++] = a;
  p = v[0];
  r = v[1];
  for (int j = 0; j < 6; ++j)
    if (kTetEdge[j][0] == p && kTetEdge[j][1] == r) return j;
  return -1;
}

/// For faces i != k of a positive tet: n_k x n_i = mu e with e = P_r - P_p, p < r the two
/// vertices off both faces. The sign of mu is the same for every positive tet (an orientation-
/// preserving affine map carries the normals by its cofactor matrix), so it is read off the unit
/// tet once.
struct MuTable {
  int sign[4][4] = {};
  MuTable() {
    TetGeom<Int128> g;
    g.st.d = 1;
    g.st.p = {IVec<Int128>{0, 0, 0}, IVec<Int128>{1, 0, 0}, IVec<Int128>{0, 1, 0},
              IVec<Int128>{0, 0, 1}};
    finish_geom(g);
    for (int i = 0; i < 4; ++i) {
      for (int k = 0; k < 4; ++k) {
        if (i == k) continue;
        int p = 0, r = 0;
        edge_between(i, k, p, r);
        sign[i][k] = sign_of(dot(cross(g.n[k], g.n[i]), sub(g.st.p[r], g.st.p[p])));
      }
    }
  }
};
const MuTable kMu;

struct GeomCache {
  const RasterInput& in;
  std::array<AnyGeom, 16> slot;
  const AnyGeom& get(int t) {
    AnyGeom& g = slot[static_cast<unsigned>(t) & 15u];
    if (g.tet != t) build_geom(in, t, g);
    return g;
  }
};

struct Target {
  int tet = -1;
  std::int64_t rec = -1;
  int code = 0;
  FastTransition tr;  // chart of the start tet -> chart of the target tet
};

/// Traces, inside the open cube, from the corner (t, q, s) to the corner at q + d (d = s_j e_j):
/// the path X(l) = q + e s + e^2 v + e^3 u + l d, l in [0, 1 - 2e], so its end is the octant
/// s - 2d at q + d. Exact: every sign is a polynomial in e evaluated lexicographically.
class Walker {
 public:
  explicit Walker(const RasterMap& rm) : rm_(rm), m_(rm.m), cache_{rm.in, {}} {}

  bool trace(int t, Vec3i q, Vec3i s, Vec3i d, Target& out) {
    Vec3i v{1, 0, 0}, u{0, 1, 0};      // with s = (+-1, +-1, +-1), {s, v, u} is a basis
    Vec3i qe = q + d, se = s - d - d;  // the end: octant se at qe
    FastTransition acc;
    auto cross_face = [&](int i) {
      const int h = m_.tet_halfface(t, i);
      const int nb = m_.halfface_tet(h ^ 1);
      if (nb < 0) return false;
      const FastTransition tr = rm_.halfface_tr(h);
      q = tr.apply(q);
      qe = tr.apply(qe);
      s = tr.rotate(s);
      se = tr.rotate(se);
      d = tr.rotate(d);
      v = tr.rotate(v);
      u = tr.rotate(u);
      acc = acc.then(tr);
      t = nb;
      return true;
    };
    // Locate the start q + e s + e^2 v + e^3 u: rotate off the faces it lies outside of.
    for (int it = 0;; ++it) {
      if (it > 64) return false;
      const int off = cache_.get(t).visit([&](const auto& g) {
        for (int i = 0; i < 4; ++i) {
          if (g.sign_f(i, q) != 0) continue;
          if (lexsign(g.sign_dir(i, s), g.sign_dir(i, v), g.sign_dir(i, u)) < 0) return i;
        }
        return -1;
      });
      if (off < 0) break;
      if (!cross_face(off)) return false;
    }
    for (int step = 0;; ++step) {
      if (step > kMaxSteps) return false;
      const int i =
          cache_.get(t).visit([&](const auto& g) { return exit_face(g, q, qe, s, se, v, u, d); });
      if (i == -1) break;
      if (!cross_face(i)) return false;
      ++steps;
    }
    // The end lies in t; the corner's holder by the tie rule of raster.cpp.
    Vec3i qh = qe, sh = se;
    int ties[4], nt = 0;
    bool ok = true;
    cache_.get(t).visit([&](const auto& g) {
      for (int i = 0; i < 4; ++i) {
        if (g.sign_f(i, qh) != 0) continue;
        const int sd = g.sign_dir(i, sh);
        if (sd < 0) ok = false;
        if (sd == 0) ties[nt++] = i;
      }
    });
    if (!ok) return false;
    auto move = [&](const FastTransition& tr, int to) {
      qh = tr.apply(qh);
      sh = tr.rotate(sh);
      acc = acc.then(tr);
      t = to;
    };
    if (nt == 1) {
      const int h = m_.tet_halfface(t, ties[0]);
      const int nb = m_.halfface_tet(h ^ 1);
      if (nb >= 0 && nb < t) move(rm_.halfface_tr(h), nb);
    } else if (nt >= 2) {
      int p = 0, r = 0;
      const int j = edge_between(ties[0], ties[1], p, r);
      const int e = m_.tet_edge(t, j);
      const int ht = rm_.edge_min_tet[e];
      if (ht != t) {
        int jh = 0;
        while (jh < 6 && m_.tet_edge(ht, jh) != e) ++jh;
        if (jh == 6) return false;
        const FastTransition tr = rm_.edge_canon[6 * static_cast<std::size_t>(t) + j].then(
            rm_.edge_canon[6 * static_cast<std::size_t>(ht) + jh].inverse());
        move(tr, ht);
      }
    }
    out.tet = t;
    out.rec = rm_.find(t, qh);
    out.code = octant_code(sh);
    out.tr = acc;
    return out.rec >= 0 && ((rm_.recs[out.rec].held >> out.code) & 1u);
  }

  std::int64_t steps = 0;

 private:
  /// The face through which the path leaves the tet, or -1 if its end lies inside.
  template <class G>
  static int exit_face(const G& g, const Vec3i& q, const Vec3i& qe, const Vec3i& s, const Vec3i& se,
                       const Vec3i& v, const Vec3i& u, const Vec3i& d) {
    int cand[4], nc = 0;
    for (int i = 0; i < 4; ++i) {
      if (g.sign_dir(i, d) >= 0) continue;  // the path does not approach face i
      if (lexsign(g.sign_f(i, qe), g.sign_dir(i, se), g.sign_dir(i, v), g.sign_dir(i, u)) < 0)
        cand[nc++] = i;
    }
    if (nc == 0) return -1;
    int best = cand[0];
    for (int c = 1; c < nc; ++c) {
      const int k = cand[c];
      // best is met before k iff f_k > 0 where the path meets face best's plane:
      // sign = -mu(best, k) * det(e, A - P_p, d) (Binet-Cauchy), e the edge of both faces.
      int p = 0, r = 0;
      edge_between(best, k, p, r);
      const int pl = lexsign(g.sign_edge(p, r, q, d), g.sign_edge_dir(p, r, s, d),
                             g.sign_edge_dir(p, r, v, d), g.sign_edge_dir(p, r, u, d));
      if (-kMu.sign[best][k] * pl < 0) best = k;
    }
    return best;
  }

  const RasterMap& rm_;
  const TetMesh& m_;
  GeomCache cache_;
};

struct CornerState {
  int tet = -1;
  std::int64_t rec = -1;
  int code = 0;
  FastTransition root_to;  // root chart -> chart of tet
};

/// The hex of the corner (t0, rec0, code0): its 8 corners by 7 traces (a spanning tree of the
/// cube), in the root corner's chart, whose local cube frame gives the VTK order.
bool hex_of(const RasterMap& rm, Walker& w, int t0, std::int64_t rec0, int code0,
            std::array<CornerState, 8>& c, std::array<int, 8>& hex) {
  const Vec3i s0 = octant_vector(code0);
  const int b0 = (s0[0] < 0 ? 1 : 0) | (s0[1] < 0 ? 2 : 0) | (s0[2] < 0 ? 4 : 0);
  for (auto& x : c) x.tet = -1;
  c[b0] = {t0, rec0, code0, FastTransition{}};
  // Fast path: the closed cube lies in the closed tet (all 8 corners are grid points of t0 whose
  // octants towards the cube t0 holds); then the open cube lies in the open tet, one hex.
  {
    const RasterRecord& r0 = rm.recs[rec0];
    const Vec3i lo{r0.x + std::min<std::int64_t>(s0[0], 0), r0.y + std::min<std::int64_t>(s0[1], 0),
                   r0.z + std::min<std::int64_t>(s0[2], 0)};
    bool inside = true;
    // Records are in (z, y, x) order: the corner at x + 1 is the next record, if it is present.
    for (int yz = 0; yz < 8 && inside; yz += 2) {
      const Vec3i p0 = lo + Vec3i{0, (yz >> 1) & 1, (yz >> 2) & 1};
      std::int64_t k = rm.find(t0, p0);
      for (int b = yz; b < yz + 2 && inside; ++b) {
        if (b == yz + 1) {
          const std::int64_t next = k + 1;
          const bool adjacent = k >= 0 && next < rm.rec_begin[t0 + 1] &&
                                rm.recs[next].x == p0[0] + 1 && rm.recs[next].y == p0[1] &&
                                rm.recs[next].z == p0[2];
          k = adjacent ? next : -1;
        }
        const int code = ((b & 1) ? 0 : 1) | ((b & 2) ? 0 : 2) | ((b & 4) ? 0 : 4);
        inside = k >= 0 && ((rm.recs[k].held >> code) & 1u);
        if (inside && b != b0) c[b] = {t0, k, code, FastTransition{}};
      }
    }
    if (!inside) {
      for (int b = 0; b < 8; ++b)
        if (b != b0) c[b].tet = -1;
    }
  }
  int queue[8], head = 0, tail = 0;
  queue[tail++] = b0;
  while (head < tail) {
    const int a = queue[head++];
    for (int j = 0; j < 3; ++j) {
      const int b = a ^ (1 << j);
      if (c[b].tet >= 0) continue;
      Vec3i s_root, d_root{0, 0, 0};
      for (int k = 0; k < 3; ++k) s_root[k] = ((a >> k) & 1) ? -1 : 1;
      d_root[j] = s_root[j];
      const FastTransition& rt = c[a].root_to;
      const RasterRecord& r = rm.recs[c[a].rec];
      Target tg;
      if (!w.trace(c[a].tet, Vec3i{r.x, r.y, r.z}, rt.rotate(s_root), rt.rotate(d_root), tg))
        return false;
      c[b] = {tg.tet, tg.rec, tg.code, rt.then(tg.tr)};
      queue[tail++] = b;
    }
  }
  for (int b = 0; b < 8; ++b) {
    Vec3i s_root;
    for (int k = 0; k < 3; ++k) s_root[k] = ((b >> k) & 1) ? -1 : 1;
    if (octant_code(c[b].root_to.rotate(s_root)) != c[b].code) return false;
    hex[kBitsToVtk[b]] = rm.recs[c[b].rec].vertex;
  }
  std::array<int, 8> sorted = hex;
  std::sort(sorted.begin(), sorted.end());
  return std::adjacent_find(sorted.begin(), sorted.end()) == sorted.end();
}

}  // namespace

bool assemble_hexes(RasterMap& rm, std::vector<std::array<int, 8>>& hexes, std::string& reason) {
  const std::int64_t n = static_cast<std::int64_t>(rm.recs.size());
  std::vector<std::atomic<std::uint8_t>> claimed(n), covered(n);
  std::vector<int> tet_of(n);
  tbb::parallel_for(tbb::blocked_range<int>(0, rm.m.n_tets(), 1024), [&](const auto& r) {
    for (int t = r.begin(); t < r.end(); ++t)
      for (std::int64_t k = rm.rec_begin[t]; k < rm.rec_begin[t + 1]; ++k) tet_of[k] = t;
  });
  using Emitted = std::pair<std::int64_t, std::array<int, 8>>;
  tbb::enumerable_thread_specific<std::vector<Emitted>> out;
  tbb::enumerable_thread_specific<Walker> walkers([&] { return Walker(rm); });
  std::atomic<bool> failed{false}, conflict{false};
  tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, n, 256), [&](const auto& range) {
    Walker& w = walkers.local();
    std::vector<Emitted>& mine = out.local();
    std::array<CornerState, 8> c;
    std::array<int, 8> hex;
    for (std::int64_t k = range.begin(); k < range.end() && !failed; ++k) {
      const std::uint8_t held = rm.recs[k].held;
      for (int code = 0; code < 8; ++code) {
        if (!((held >> code) & 1u) || ((claimed[k].load(std::memory_order_relaxed) >> code) & 1u))
          continue;
        if (!hex_of(rm, w, tet_of[k], k, code, c, hex)) {
          failed = true;
          break;
        }
        std::int64_t first = 8 * k + code;
        for (const auto& x : c) {
          first = std::min(first, 8 * x.rec + x.code);
          claimed[x.rec].fetch_or(static_cast<std::uint8_t>(1u << x.code));
        }
        // The hex is named by its smallest corner; whoever covers that corner first emits it.
        const std::int64_t fr = first / 8;
        const auto fbit = static_cast<std::uint8_t>(1u << (first % 8));
        if (covered[fr].fetch_or(fbit) & fbit) continue;
        for (const auto& x : c) {
          const auto bit = static_cast<std::uint8_t>(1u << x.code);
          if (8 * x.rec + x.code != first && (covered[x.rec].fetch_or(bit) & bit)) conflict = true;
        }
        mine.push_back({first, hex});
      }
    }
  });
  for (const Walker& w : walkers) rm.trace_steps += w.steps;
  if (failed) {
    reason = "a corner could not be traced to its neighbour in the cube";
    return false;
  }
  if (conflict) {
    reason = "a hex corner belongs to two hexes";
    return false;
  }
  std::atomic<bool> uncovered{false};
  tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, n, 4096), [&](const auto& r) {
    for (std::int64_t k = r.begin(); k < r.end(); ++k)
      if (covered[k].load() != rm.recs[k].held) uncovered = true;
  });
  if (uncovered) {
    reason = "a hex corner belongs to no hex";
    return false;
  }
  std::vector<Emitted> all;
  std::size_t total = 0;
  for (const auto& v : out) total += v.size();
  all.reserve(total);
  for (auto& v : out) {
    all.insert(all.end(), v.begin(), v.end());
    std::vector<Emitted>().swap(v);
  }
  tbb::parallel_sort(all.begin(), all.end(),
                     [](const Emitted& a, const Emitted& b) { return a.first < b.first; });
  hexes.resize(all.size());
  tbb::parallel_for(std::size_t{0}, all.size(), [&](std::size_t i) { hexes[i] = all[i].second; });
  return true;
}

}  // namespace hexquant::extract_detail
