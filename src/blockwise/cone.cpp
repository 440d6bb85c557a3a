// SPDX-License-Identifier: MIT
// The cone map of a block: both the seamless block box and its layout image are star-shaped from
// their centres (the box is convex; the layout is a box up to the collapse displacements), and
// every cell (centre, patch centre, consecutive boundary nodes) is a positive simplex in both, so
// the piecewise affine map through the cells is a bijection of the block onto its image whose
// restriction to each patch is the patch's fan map, the same from both sides.
#include "blockwise/cone.h"

#include <cmath>
#include <string>

#include "core/predicates.h"

namespace hexquant::blockwise {

Rational Plane::eval(const Vec3Q& x) const {
  Rational s = n[0] * x[0];
  s += n[1] * x[1];
  s += n[2] * x[2];
  s -= k;
  return s;
}

void Plane::round() {
  for (int i = 0; i < 3; ++i) nd[i] = n[i].get_d();
  nd[3] = k.get_d();
}

int Plane::sign(const Vec3Q& x, const Vec3d& xd) const {
  // Every rounded input has relative error <= 2^-52; the products and the three additions add
  // <= 4 u (u = 2^-53) of sum |terms|: 4e-15 * sum |terms| bounds the error with a wide margin.
  const double t0 = nd[0] * xd[0], t1 = nd[1] * xd[1], t2 = nd[2] * xd[2];
  const double h = t0 + t1 + t2 - nd[3];
  const double mag = std::abs(t0) + std::abs(t1) + std::abs(t2) + std::abs(nd[3]);
  if (std::isfinite(h) && mag > 1e-200 && std::abs(h) > 4e-15 * mag) return h > 0 ? 1 : -1;
  return sgn(eval(x));
}

Vec3Q Affine::apply(const Vec3Q& x) const {
  Vec3Q y = b;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) y[r] += m[3 * r + c] * x[c];
  return y;
}

Affine affine_through(const std::array<Vec3Q, 4>& src, const std::array<Vec3Q, 4>& dst) {
  // M = E_dst * E_src^-1 with E the matrices of edge vectors from point 0 (as columns).
  std::array<Vec3Q, 3> es, ed;
  for (int j = 0; j < 3; ++j) {
    es[j] = src[j + 1] - src[0];
    ed[j] = dst[j + 1] - dst[0];
  }
  auto at = [&](int r, int c) -> const Rational& { return es[c][r]; };  // E_src(r, c)
  // Inverse by the adjugate: inv(i, j) = cofactor(j, i) / det.
  std::array<Rational, 9> inv;
  Rational det = det3(es[0], es[1], es[2]);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const int r0 = (j + 1) % 3, r1 = (j + 2) % 3, c0 = (i + 1) % 3, c1 = (i + 2) % 3;
      Rational cof = at(r0, c0) * at(r1, c1) - at(r0, c1) * at(r1, c0);
      inv[3 * i + j] = cof / det;
    }
  }
  Affine a;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      Rational s(0);
      for (int k = 0; k < 3; ++k) s += ed[k][r] * inv[3 * k + c];
      a.m[3 * r + c] = s;
    }
  }
  a.b = dst[0];
  const Vec3Q ms = [&] {
    Vec3Q y{Rational(0), Rational(0), Rational(0)};
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) y[r] += a.m[3 * r + c] * src[0][c];
    return y;
  }();
  a.b -= ms;
  return a;
}

namespace {

Plane plane_through(const Vec3Q& a, const Vec3Q& b, const Vec3Q& c, const Vec3Q& inside) {
  const Vec3Q u = b - a, v = c - a;
  Plane p;
  p.n = Vec3Q(Rational(u[1] * v[2] - u[2] * v[1]), Rational(u[2] * v[0] - u[0] * v[2]),
              Rational(u[0] * v[1] - u[1] * v[0]));
  p.k = p.n[0] * a[0] + p.n[1] * a[1] + p.n[2] * a[2];
  if (sgn(p.eval(inside)) > 0) {
    p.n = -p.n;
    p.k = -p.k;
  }
  p.round();
  return p;
}

Vec3Q average(const std::vector<Vec3Q>& pts) {
  Vec3Q s{Rational(0), Rational(0), Rational(0)};
  for (const Vec3Q& p : pts) s += p;
  return Rational(Rational(1) / Rational(static_cast<long>(pts.size()))) * s;
}

void set_bbox(ConeCell& cell) {
  for (int k = 0; k < 3; ++k) {
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (const Vec3Q& p : cell.src) {
      lo = std::min(lo, p[k].get_d());
      hi = std::max(hi, p[k].get_d());
    }
    const double pad = 1e-9 * (1 + std::abs(lo) + std::abs(hi));  // covers the rounding
    cell.lo[k] = lo - pad;
    cell.hi[k] = hi + pad;
  }
}

}  // namespace

Result<BlockCone> build_block_cone(const MotorcycleComplex& mc, const Layout& lay, BlockId b) {
  const Block& block = mc.blocks[b.idx];
  // Centres: the seamless box centre and the mean of the block's corner occurrences.
  const Vec3Q cb = Rational(1, 2) * (block.lo + block.hi);
  std::vector<Vec3Q> corners;
  for (const BlockNode& bn : block.nodes) {
    if (bn.location.dim != 0) continue;
    const int s = find_sector(mc, bn.node, b, bn.position);
    if (s >= 0) corners.push_back(lay.position[lay.occ.of(bn.node, s)]);
  }
  if (corners.size() != 8) {
    return make_error(ErrorCode::StageFailed,
                      "blockwise: block " + std::to_string(b.idx) + " has " +
                          std::to_string(corners.size()) + " corner nodes, not 8",
                      {b.idx});
  }
  const Vec3Q cb_img = average(corners);
  BlockCone cone;
  for (int d = 0; d < 6; ++d) {
    for (HalfPatchId hp : block.sides[d]) {
      auto loop = halfpatch_loop(mc, lay.occ, hp);
      if (!loop) return loop.error();
      const std::vector<LoopNode>& ln = *loop;
      std::vector<Vec3Q> pc_src, pc_img;
      for (std::size_t i = 0; i < ln.size(); ++i) {
        if (i == 0 || ln[i].run != ln[i - 1].run) {
          pc_src.push_back(ln[i].position);
          pc_img.push_back(lay.position[ln[i].occurrence]);
        }
      }
      const Vec3Q cp = average(pc_src), cp_img = average(pc_img);
      for (std::size_t i = 0; i < ln.size(); ++i) {
        const LoopNode& p = ln[i];
        const LoopNode& q = ln[(i + 1) % ln.size()];
        ConeCell cell;
        cell.src = {cb, cp, p.position, q.position};
        std::array<Vec3Q, 4> img{cb_img, cp_img, lay.position[p.occurrence],
                                 lay.position[q.occurrence]};
        const Sign s = orient3d(cell.src[0], cell.src[1], cell.src[2], cell.src[3]);
        if (s == Sign::Zero) {
          return make_error(ErrorCode::StageFailed,
                            "blockwise: a cone cell of block " + std::to_string(b.idx) +
                                " at patch " + std::to_string(hp.patch().idx) + " is flat",
                            {b.idx});
        }
        if (s == Sign::Negative) {
          std::swap(cell.src[2], cell.src[3]);
          std::swap(img[2], img[3]);
        }
        if (orient3d(img[0], img[1], img[2], img[3]) != Sign::Positive) {
          auto at = [&](const LoopNode& x) {
            const Vec3i& qx = lay.quantized[x.occurrence];
            const Vec3Q& dx = lay.dhat[x.occurrence];
            return "node " + std::to_string(x.node.idx) + " run " + std::to_string(x.run) + " Q (" +
                   std::to_string(qx[0]) + "," + std::to_string(qx[1]) + "," +
                   std::to_string(qx[2]) + ") Dhat (" + dx[0].get_str() + "," + dx[1].get_str() +
                   "," + dx[2].get_str() + ")";
          };
          return make_error(
              ErrorCode::CheckFailed,
              "blockwise: the layout image of a cone cell of block " + std::to_string(b.idx) +
                  " at patch " + std::to_string(hp.patch().idx) + " is not positive (" + at(p) +
                  "; " + at(q) + "; block box " + std::to_string(lay.qbox_lo[b.idx][0]) + "," +
                  std::to_string(lay.qbox_lo[b.idx][1]) + "," +
                  std::to_string(lay.qbox_lo[b.idx][2]) + " .. " +
                  std::to_string(lay.qbox_hi[b.idx][0]) + "," +
                  std::to_string(lay.qbox_hi[b.idx][1]) + "," +
                  std::to_string(lay.qbox_hi[b.idx][2]) + ")",
              {b.idx});
        }
        cell.map = affine_through(cell.src, img);
        for (int j = 0; j < 4; ++j) {
          cell.face[j] = plane_through(cell.src[(j + 1) % 4], cell.src[(j + 2) % 4],
                                       cell.src[(j + 3) % 4], cell.src[j]);
        }
        set_bbox(cell);
        cone.cells.push_back(std::move(cell));
      }
    }
  }
  return cone;
}

}  // namespace hexquant::blockwise
