// SPDX-License-Identifier: MIT
// Steps 1-2 of the rasterizing extractor (see raster.h): grid points per tet, their generators
// and owners, pre-images, and the corners each tet holds.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>

#include "extract/raster.h"

namespace hexquant::extract_detail {
namespace {

constexpr std::int64_t kCoordLimit = std::int64_t{1} << 30;

int local_edge_of(int a, int b) {
  for (int j = 0; j < 6; ++j)
    if ((kTetEdge[j][0] == a && kTetEdge[j][1] == b) ||
        (kTetEdge[j][0] == b && kTetEdge[j][1] == a))
      return j;
  return -1;
}

/// Local edge of tet t shared by its local faces i and k (the edge joining the other two).
int edge_of_faces(int i, int k) {
  int v[2], n = 0;
  for (int a = 0; a < 4; ++a)
    if (a != i && a != k) v[n++] = a;
  return local_edge_of(v[0], v[1]);
}

/// Output of one chunk of tets (deterministic concatenation afterwards).
struct Chunk {
  std::vector<RasterRecord> recs;
  std::vector<std::int64_t> count;  // records per tet of the chunk
  std::vector<std::int64_t> owned;  // indices into recs of the points this chunk owns
  std::vector<Vec3d> positions;     // their pre-images
  int big = 0;
  bool failed = false;
};

struct Rasterizer {
  const RasterMap& rm;
  const TetMesh& m;
  Chunk& out;

  bool owns(int t, std::uint8_t zero) const {
    const int nz = std::popcount(static_cast<unsigned>(zero));
    if (nz == 0) return true;
    if (nz == 1) {
      const int i = std::countr_zero(static_cast<unsigned>(zero));
      return m.halfface_tet(2 * m.tet_face(t, i)) == t;
    }
    if (nz == 2) {
      const int i = std::countr_zero(static_cast<unsigned>(zero));
      const int k = std::countr_zero(static_cast<unsigned>(zero & (zero - 1)));
      return m.edge_tets(m.tet_edge(t, edge_of_faces(i, k)))[0] == t;
    }
    const int v = std::countr_zero(static_cast<unsigned>(~zero & 15u));
    return m.vertex_tets(m.tet(t)[v])[0] == t;
  }

  /// Octants whose diagonal lies in t's closed cone at the point, with the tie rule.
  template <class G>
  std::uint8_t held_octants(int t, const G& g, std::uint8_t zero) const {
    if (zero == 0) return 0xff;
    std::uint8_t held = 0;
    for (int code = 0; code < 8; ++code) {
      const Vec3i s{(code & 1) ? 1 : -1, (code & 2) ? 1 : -1, (code & 4) ? 1 : -1};
      int ties[4], nt = 0;
      bool inside = true;
      for (int i = 0; i < 4 && inside; ++i) {
        if (!(zero & (1u << i))) continue;
        const int sg = g.sign_dir(i, s);
        if (sg < 0) inside = false;
        if (sg == 0) ties[nt++] = i;
      }
      if (!inside) continue;
      bool mine = true;
      if (nt == 1) {
        const int nb = m.halfface_tet(m.tet_halfface(t, ties[0]) ^ 1);
        mine = nb < 0 || t < nb;
      } else if (nt >= 2) {
        mine = rm.edge_min_tet[m.tet_edge(t, edge_of_faces(ties[0], ties[1]))] == t;
      }
      if (mine) held |= static_cast<std::uint8_t>(1u << code);
    }
    return held;
  }

  template <class G, class F>
  Vec3d pre_image(int t, const G& g, const std::array<F, 4>& f) const {
    std::array<int, 4> order{0, 1, 2, 3};
    std::sort(order.begin(), order.end(), [&](int a, int b) { return m.tet(t)[a] < m.tet(t)[b]; });
    Vec3d x{0, 0, 0};
    for (int i : order) {
      if (sign_of(f[i]) == 0) continue;
      x += ratio_to_double(f[i], g.det) * m.position(m.tet(t)[i]);
    }
    return x;
  }

  template <class G, class F>
  void emit(int t, const G& g, const Vec3i& q, const std::array<F, 4>& f) {
    RasterRecord r;
    for (int c = 0; c < 3; ++c) {
      if (q[c] <= -kCoordLimit || q[c] >= kCoordLimit) {
        out.failed = true;
        return;
      }
    }
    r.x = static_cast<std::int32_t>(q[0]);
    r.y = static_cast<std::int32_t>(q[1]);
    r.z = static_cast<std::int32_t>(q[2]);
    for (int i = 0; i < 4; ++i)
      if (sign_of(f[i]) == 0) r.zero |= static_cast<std::uint8_t>(1u << i);
    r.held = held_octants(t, g, r.zero);
    if (owns(t, r.zero)) {
      r.owned = 1;
      out.owned.push_back(static_cast<std::int64_t>(out.recs.size()));
      out.positions.push_back(pre_image(t, g, f));
    }
    out.recs.push_back(r);
  }

  /// All grid points of the closed tet, in (z, y, x) order. Per scanline the span comes from
  /// floating-point roots of the four planes and is then fixed by exact tests at its two ends
  /// only: the points between two exactly inside points are inside (convexity).
  template <class G>
  void raster_tet(int t, const G& g) {
    Vec3i lo, hi;
    bbox_of(g, lo, hi);
    for (int c = 0; c < 3; ++c)
      if (lo[c] > hi[c]) return;
    using F = decltype(g.f(0, Vec3i{}));
    std::array<F, 4> f;
    for (std::int64_t z = lo[2]; z <= hi[2]; ++z) {
      for (std::int64_t y = lo[1]; y <= hi[1]; ++y) {
        auto inside = [&](std::int64_t x) {
          for (int i = 0; i < 4; ++i)
            if (g.sign_f(i, Vec3i{x, y, z}) < 0) return false;
          return true;
        };
        long double xl = static_cast<long double>(lo[0]), xh = static_cast<long double>(hi[0]);
        bool empty = false;
        for (int i = 0; i < 4 && !empty; ++i) {
          const F c0 = g.f(i, Vec3i{lo[0], y, z});
          const int sg = slope_sign_of(g, i);
          if (sg == 0) {
            empty = sign_of(c0) < 0;
            continue;
          }
          const long double root = static_cast<long double>(lo[0]) - approx(c0) / slope_of(g, i);
          if (sg > 0) xl = std::max(xl, root);
          if (sg < 0) xh = std::min(xh, root);
        }
        if (empty || xl > xh + 2) continue;
        std::int64_t a =
            std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(xl)), lo[0], hi[0]);
        if (inside(a)) {
          while (a > lo[0] && inside(a - 1)) --a;
        } else {
          while (a < hi[0] && !inside(a)) ++a;
          if (!inside(a)) continue;
        }
        std::int64_t b =
            std::clamp<std::int64_t>(static_cast<std::int64_t>(std::ceil(xh)), a, hi[0]);
        if (inside(b)) {
          while (b < hi[0] && inside(b + 1)) ++b;
        } else {
          while (b > a && !inside(b)) --b;
        }
        for (std::int64_t x = a; x <= b; ++x) {
          const Vec3i q{x, y, z};
          for (int i = 0; i < 4; ++i) f[i] = g.f(i, q);
          emit(t, g, q, f);
        }
      }
    }
  }
};

void setup(const ParamAnalysis& pa, RasterMap& rm, bool& ok, std::string& reason) {
  const TetMesh& m = rm.m;
  rm.face_tr.assign(m.n_faces(), FastTransition{});
  for (const auto& [f, tr] : pa.transitions) {
    const GridTransition g = GridTransition::from(tr);
    if (!g.valid) {
      ok = false;
      reason = "face " + std::to_string(f) + " has no integer grid transition";
      return;
    }
    rm.face_tr[f] = FastTransition::from(g);
  }
  for (int f = 0; f < m.n_faces(); ++f) {
    if (!m.is_boundary_face(f) && pa.face_rotation[f] < 0) {
      ok = false;
      reason = "face " + std::to_string(f) + " is not seamless";
      return;
    }
  }
  rm.edge_canon.assign(6 * static_cast<std::size_t>(m.n_tets()), FastTransition{});
  rm.edge_min_tet.assign(m.n_edges(), -1);
  tbb::parallel_for(tbb::blocked_range<int>(0, m.n_edges(), 4096), [&](const auto& r) {
    for (int e = r.begin(); e < r.end(); ++e) {
      const auto tets = m.edge_tets(e);
      const auto faces = m.edge_faces(e);
      FastTransition acc;  // chart of tets[k] -> chart of tets[0]
      int mn = tets[0];
      for (std::size_t k = 0; k < tets.size(); ++k) {
        const int t = tets[k];
        mn = std::min(mn, t);
        if (k > 0) {
          const int f = faces[k];
          const int h = m.halfface_tet(2 * f) == t ? 2 * f : 2 * f + 1;
          acc = rm.halfface_tr(h).then(acc);
        }
        for (int j = 0; j < 6; ++j)
          if (m.tet_edge(t, j) == e) rm.edge_canon[6 * static_cast<std::size_t>(t) + j] = acc;
      }
      rm.edge_min_tet[e] = mn;
    }
  });
}

/// Owner tet and the point's coordinates in the owner's chart for a record of tet t.
bool owner_of(const RasterMap& rm, int t, const RasterRecord& r, int& owner, Vec3i& q) {
  const TetMesh& m = rm.m;
  const std::uint8_t zero = r.zero;
  const Vec3i p{r.x, r.y, r.z};
  const int nz = std::popcount(static_cast<unsigned>(zero));
  if (nz == 0) {
    owner = t;
    q = p;
  } else if (nz == 1) {
    const int h = m.tet_halfface(t, std::countr_zero(static_cast<unsigned>(zero)));
    owner = m.halfface_tet(h & ~1);
    q = (h & 1) ? rm.halfface_tr(h).apply(p) : p;
  } else if (nz == 2) {
    const int i = std::countr_zero(static_cast<unsigned>(zero));
    const int k = std::countr_zero(static_cast<unsigned>(zero & (zero - 1)));
    const int j = edge_of_faces(i, k);
    owner = m.edge_tets(m.tet_edge(t, j))[0];
    q = rm.edge_canon[6 * static_cast<std::size_t>(t) + j].apply(p);
  } else {
    const int v = m.tet(t)[std::countr_zero(static_cast<unsigned>(~zero & 15u))];
    owner = m.vertex_tets(v)[0];
    const Vec3Q& u = rm.pm.param_of(owner, v);
    for (int c = 0; c < 3; ++c) {
      if (u[c].get_den() != 1 || !u[c].get_num().fits_slong_p()) return false;
      q[c] = u[c].get_num().get_si();
    }
  }
  return true;
}

}  // namespace

std::int64_t RasterMap::find(int t, const Vec3i& q) const {
  const auto first = recs.begin() + rec_begin[t], last = recs.begin() + rec_begin[t + 1];
  const auto key = [](std::int64_t z, std::int64_t y, std::int64_t x) {
    return std::array<std::int64_t, 3>{z, y, x};
  };
  const auto want = key(q[2], q[1], q[0]);
  const auto it = std::lower_bound(first, last, want, [&](const RasterRecord& r, const auto& w) {
    return key(r.z, r.y, r.x) < w;
  });
  if (it == last || it->x != q[0] || it->y != q[1] || it->z != q[2]) return -1;
  return it - recs.begin();
}

bool rasterize(const ParamAnalysis& pa, RasterMap& rm, std::string& reason) {
  const TetMesh& m = rm.m;
  bool ok = true;
  setup(pa, rm, ok, reason);
  if (!ok) return false;

  constexpr int kChunk = 256;
  const int nt = m.n_tets();
  const int nchunks = (nt + kChunk - 1) / kChunk;
  std::vector<Chunk> chunks(nchunks);
  tbb::parallel_for(0, nchunks, [&](int ci) {
    Chunk& ch = chunks[ci];
    Rasterizer rz{rm, m, ch};
    AnyGeom g;
    const int t0 = ci * kChunk, t1 = std::min(nt, t0 + kChunk);
    ch.count.assign(t1 - t0, 0);
    for (int t = t0; t < t1 && !ch.failed; ++t) {
      const std::size_t before = ch.recs.size();
      build_geom(rm.in, t, g);
      ch.big += g.big ? 1 : 0;
      g.visit([&](const auto& geom) { rz.raster_tet(t, geom); });
      ch.count[t - t0] = static_cast<std::int64_t>(ch.recs.size() - before);
    }
  });

  // Concatenate; owned points are numbered in (tet, scanline) order.
  rm.rec_begin.assign(nt + 1, 0);
  std::vector<std::int64_t> chunk_rec(nchunks + 1, 0), chunk_vert(nchunks + 1, 0);
  for (int ci = 0; ci < nchunks; ++ci) {
    if (chunks[ci].failed) {
      reason = "a grid coordinate exceeds 2^30";
      return false;
    }
    rm.big_tets += chunks[ci].big;
    chunk_rec[ci + 1] = chunk_rec[ci] + static_cast<std::int64_t>(chunks[ci].recs.size());
    chunk_vert[ci + 1] = chunk_vert[ci] + static_cast<std::int64_t>(chunks[ci].owned.size());
    std::int64_t at = chunk_rec[ci];
    for (std::size_t k = 0; k < chunks[ci].count.size(); ++k) {
      rm.rec_begin[ci * kChunk + k] = at;
      at += chunks[ci].count[k];
    }
  }
  rm.rec_begin[nt] = chunk_rec[nchunks];
  if (chunk_vert[nchunks] >= (std::int64_t{1} << 31)) {
    reason = "more than 2^31 hex vertices";
    return false;
  }
  rm.recs.resize(chunk_rec[nchunks]);
  rm.positions.resize(chunk_vert[nchunks]);
  tbb::parallel_for(0, nchunks, [&](int ci) {
    Chunk& ch = chunks[ci];
    for (std::size_t k = 0; k < ch.owned.size(); ++k)
      ch.recs[ch.owned[k]].vertex = static_cast<int>(chunk_vert[ci] + static_cast<std::int64_t>(k));
    std::copy(ch.recs.begin(), ch.recs.end(), rm.recs.begin() + chunk_rec[ci]);
    std::copy(ch.positions.begin(), ch.positions.end(), rm.positions.begin() + chunk_vert[ci]);
    ch = Chunk{};
  });

  // Resolve the points this tet does not own through their generator's owner.
  std::atomic<bool> missing{false};
  tbb::parallel_for(tbb::blocked_range<int>(0, nt, 512), [&](const auto& r) {
    for (int t = r.begin(); t < r.end(); ++t) {
      for (std::int64_t k = rm.rec_begin[t]; k < rm.rec_begin[t + 1]; ++k) {
        RasterRecord& rec = rm.recs[k];
        if (rec.vertex >= 0) continue;
        int owner = -1;
        Vec3i q;
        std::int64_t at = -1;
        if (owner_of(rm, t, rec, owner, q)) at = rm.find(owner, q);
        if (at < 0 || !rm.recs[at].owned) {
          missing = true;
          continue;
        }
        rec.vertex = rm.recs[at].vertex;
      }
    }
  });
  if (missing) {
    reason = "a grid point is missing in its generator's owner tet";
    return false;
  }
  return true;
}

}  // namespace hexquant::extract_detail
