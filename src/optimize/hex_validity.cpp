// SPDX-License-Identifier: MIT
// Exact validity of a trilinear hex (hexopt.md §2.3). det dX is tri-quadratic, so it has 27
// tensor Bernstein coefficients; all positive => valid; a non-positive value at a point =>
// invalid; otherwise de Casteljau subdivision at 1/2 (dyadic, hence exact in rationals) decides
// or the depth cap answers "undecided" (det dX touches or nearly touches 0).
#include <algorithm>
#include <cmath>

#include "core/predicates.h"
#include "optimize/optimize.h"

namespace hexquant {
namespace {

// Corner (i, j, k) of the local cube -> position in HexMesh (VTK) order.
constexpr int kVtk[2][2][2] = {{{0, 4}, {3, 7}}, {{1, 5}, {2, 6}}};  // [i][j][k]
// Local cube coordinates of the VTK corners.
constexpr int kCube[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                             {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
// Corner tets (apex; u-, v-, w-neighbour), right-handed: Verdict's A_0..A_7.
constexpr int kCornerTets[8][4] = {{0, 1, 3, 4}, {1, 2, 0, 5}, {2, 3, 1, 6}, {3, 0, 2, 7},
                                   {4, 7, 5, 0}, {5, 4, 6, 1}, {6, 5, 7, 2}, {7, 6, 4, 3}};

int cube_orientation(const std::array<int, 4>& t) {
  int e[3][3];
  for (int c = 0; c < 3; ++c)
    for (int k = 0; k < 3; ++k) e[c][k] = kCube[t[c + 1]][k] - kCube[t[0]][k];
  return e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) -
         e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) +
         e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0]);
}

std::vector<std::array<int, 4>> make_tets58() {
  std::vector<std::array<int, 4>> out;
  for (const auto& t : kCornerTets) out.push_back({t[0], t[1], t[2], t[3]});
  auto is_corner_tet = [](std::array<int, 4> s) {
    std::sort(s.begin(), s.end());
    for (const auto& t : kCornerTets) {
      std::array<int, 4> c{t[0], t[1], t[2], t[3]};
      std::sort(c.begin(), c.end());
      if (c == s) return true;
    }
    return false;
  };
  for (int a = 0; a < 8; ++a)
    for (int b = a + 1; b < 8; ++b)
      for (int c = b + 1; c < 8; ++c)
        for (int d = c + 1; d < 8; ++d) {
          std::array<int, 4> t{a, b, c, d};
          const int o = cube_orientation(t);
          if (o == 0 || is_corner_tet(t)) continue;
          if (o < 0) std::swap(t[2], t[3]);
          out.push_back(t);
        }
  return out;
}

template <class V>
V edge_u(const std::array<V, 8>& x, int j, int k) {
  return x[kVtk[1][j][k]] - x[kVtk[0][j][k]];
}
template <class V>
V edge_v(const std::array<V, 8>& x, int i, int k) {
  return x[kVtk[i][1][k]] - x[kVtk[i][0][k]];
}
template <class V>
V edge_w(const std::array<V, 8>& x, int i, int j) {
  return x[kVtk[i][j][1]] - x[kVtk[i][j][0]];
}

// Weight 1 / (C(2,p) C(2,q) C(2,r)) of coefficient pqr: a power of two (exact in double).
double coefficient_weight(int p, int q, int r) {
  return 1.0 / ((p == 1 ? 2 : 1) * (q == 1 ? 2 : 1) * (r == 1 ? 2 : 1));
}

// Sum of |monomials| of det(a, b, c) with entry bounds sa, sb, sc (the filter's Perm).
double permanent(const Vec3d& a, const Vec3d& b, const Vec3d& c) {
  return a[0] * (b[1] * c[2] + b[2] * c[1]) + a[1] * (b[0] * c[2] + b[2] * c[0]) +
         a[2] * (b[0] * c[1] + b[1] * c[0]);
}

Vec3d abs_sum(const Vec3d& p, const Vec3d& q) {
  return {std::fabs(p[0]) + std::fabs(q[0]), std::fabs(p[1]) + std::fabs(q[1]),
          std::fabs(p[2]) + std::fabs(q[2])};
}

/// Coefficients in double plus, per coefficient, a proven bound on their absolute error.
/// Each determinant of exact-double differences has error <= 2.5e-15 Perm(S) (the bound of
/// core/predicates.cpp for exact double input, S = |x_a| + |x_b| per entry); the weighted sum of
/// at most 8 terms adds <= 7u sum |terms| <= 7u (1 + 1e-15) sum Perm(S); weights are powers of
/// two. So |b~ - b| <= (2.5e-15 + 7.8e-16) sum w Perm(S) < 4e-15 sum w Perm(S); we use 8e-15.
void bernstein_filtered(const std::array<Vec3d, 8>& x, std::array<double, 27>& b,
                        std::array<double, 27>& bound) {
  b.fill(0);
  bound.fill(0);
  for (int i = 0; i < 2; ++i)
    for (int ip = 0; ip < 2; ++ip)
      for (int j = 0; j < 2; ++j)
        for (int jp = 0; jp < 2; ++jp)
          for (int k = 0; k < 2; ++k)
            for (int kp = 0; kp < 2; ++kp) {
              const Vec3d eu = edge_u(x, j, k), ev = edge_v(x, i, kp), ew = edge_w(x, ip, jp);
              const Vec3d su = abs_sum(x[kVtk[1][j][k]], x[kVtk[0][j][k]]);
              const Vec3d sv = abs_sum(x[kVtk[i][1][kp]], x[kVtk[i][0][kp]]);
              const Vec3d sw = abs_sum(x[kVtk[ip][jp][1]], x[kVtk[ip][jp][0]]);
              const int p = i + ip, q = j + jp, r = k + kp;
              const double w = coefficient_weight(p, q, r);
              b[9 * p + 3 * q + r] += w * det3(eu, ev, ew);
              bound[9 * p + 3 * q + r] += w * permanent(su, sv, sw);
            }
  for (double& e : bound) e *= 8e-15;
}

Vec3Q to_q(const Vec3d& p) {
  return {from_double(p[0]), from_double(p[1]), from_double(p[2])};
}

std::array<Vec3Q, 8> to_q(const std::array<Vec3d, 8>& x) {
  std::array<Vec3Q, 8> q;
  for (int c = 0; c < 8; ++c) q[c] = to_q(x[c]);
  return q;
}

/// A sub-box of the local cube with the Bernstein coefficients of det dX restricted to it.
struct Box {
  std::array<Rational, 27> c;
  std::array<Rational, 3> lo;
  Rational size;
  int depth = 0;
};

/// Splits coefficient triples along `axis` at 1/2 (de Casteljau).
void split(const std::array<Rational, 27>& c, int axis, std::array<Rational, 27>& left,
           std::array<Rational, 27>& right) {
  const int stride = axis == 0 ? 9 : (axis == 1 ? 3 : 1);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      // Base index of the line along `axis` through the other two indices (a, b).
      const int base = axis == 0 ? 3 * a + b : (axis == 1 ? 9 * a + b : 9 * a + 3 * b);
      const Rational& c0 = c[base];
      const Rational& c1 = c[base + stride];
      const Rational& c2 = c[base + 2 * stride];
      const Rational mid = (c0 + 2 * c1 + c2) / 4;
      left[base] = c0;
      left[base + stride] = (c0 + c1) / 2;
      left[base + 2 * stride] = mid;
      right[base] = mid;
      right[base + stride] = (c1 + c2) / 2;
      right[base + 2 * stride] = c2;
    }
}

constexpr int kCornerCoef[8] = {0, 2, 6, 8, 18, 20, 24, 26};  // pqr in {0,2}^3

HexCertificate subdivide(std::array<Rational, 27> coef, int max_depth) {
  HexCertificate cert;
  std::vector<Box> stack;
  stack.push_back({std::move(coef), {Rational(0), Rational(0), Rational(0)}, Rational(1), 0});
  bool undecided = false;
  int deepest = 0;
  while (!stack.empty()) {
    Box box = std::move(stack.back());
    stack.pop_back();
    deepest = std::max(deepest, box.depth);
    for (int ci : kCornerCoef) {
      if (sgn(box.c[ci]) <= 0) {  // the value of det dX at a box corner
        cert.status = HexValidity::Invalid;
        cert.method = "subdivision";
        cert.depth = box.depth;
        const int p = ci / 9, q = (ci / 3) % 3, r = ci % 3;
        cert.witness = {Rational(box.lo[0] + box.size * (p / 2)),
                        Rational(box.lo[1] + box.size * (q / 2)),
                        Rational(box.lo[2] + box.size * (r / 2))};
        cert.witness_det = box.c[ci];
        return cert;
      }
    }
    if (std::all_of(box.c.begin(), box.c.end(), [](const Rational& v) { return sgn(v) > 0; }))
      continue;
    if (box.depth >= max_depth) {
      undecided = true;
      continue;
    }
    // Halve along u, then v, then w: 8 children.
    std::vector<std::pair<std::array<Rational, 27>, std::array<int, 3>>> parts{{box.c, {0, 0, 0}}};
    for (int axis = 0; axis < 3; ++axis) {
      std::vector<std::pair<std::array<Rational, 27>, std::array<int, 3>>> next;
      for (auto& [c, off] : parts) {
        std::array<Rational, 27> l, r;
        split(c, axis, l, r);
        auto off_r = off;
        off_r[axis] = 1;
        next.push_back({std::move(l), off});
        next.push_back({std::move(r), off_r});
      }
      parts = std::move(next);
    }
    const Rational half = box.size / 2;
    for (auto& [c, off] : parts) {
      Box child;
      child.c = std::move(c);
      for (int a = 0; a < 3; ++a) child.lo[a] = box.lo[a] + half * off[a];
      child.size = half;
      child.depth = box.depth + 1;
      stack.push_back(std::move(child));
    }
  }
  cert.depth = deepest;
  cert.status = undecided ? HexValidity::Undecided : HexValidity::Valid;
  cert.method = undecided ? "depth" : "subdivision";
  return cert;
}

HexCertificate corner_witness(const std::array<Vec3Q, 8>& x, int corner) {
  HexCertificate cert;
  cert.status = HexValidity::Invalid;
  cert.method = "corner";
  cert.witness = {Rational(kCube[corner][0]), Rational(kCube[corner][1]),
                  Rational(kCube[corner][2])};
  cert.witness_det = jacobian_det(x, cert.witness[0], cert.witness[1], cert.witness[2]);
  return cert;
}

HexCertificate exact_tail(const std::array<Vec3Q, 8>& q, int max_depth) {
  std::array<Rational, 27> b = bernstein_coefficients(q);
  if (std::all_of(b.begin(), b.end(), [](const Rational& v) { return sgn(v) > 0; })) {
    HexCertificate cert;
    cert.status = HexValidity::Valid;
    cert.method = "bernstein";
    return cert;
  }
  return subdivide(std::move(b), max_depth);
}

}  // namespace

const char* to_string(HexValidity v) {
  switch (v) {
    case HexValidity::Invalid:
      return "invalid";
    case HexValidity::Undecided:
      return "undecided";
    case HexValidity::Valid:
      return "valid";
  }
  return "?";
}

const std::vector<std::array<int, 4>>& hex_tets58() {
  static const std::vector<std::array<int, 4>> tets = make_tets58();
  return tets;
}

std::array<double, 9> hex_tet_reference(int i) {
  const auto& t = hex_tets58()[i];
  std::array<double, 9> m{};
  for (int c = 0; c < 3; ++c)
    for (int k = 0; k < 3; ++k) m[3 * c + k] = kCube[t[c + 1]][k] - kCube[t[0]][k];
  return m;
}

std::array<double, 27> bernstein_coefficients(const std::array<Vec3d, 8>& x) {
  std::array<double, 27> b, bound;
  bernstein_filtered(x, b, bound);
  return b;
}

std::array<Rational, 27> bernstein_coefficients(const std::array<Vec3Q, 8>& x) {
  std::array<Rational, 27> b;
  for (auto& v : b) v = 0;
  for (int i = 0; i < 2; ++i)
    for (int ip = 0; ip < 2; ++ip)
      for (int j = 0; j < 2; ++j)
        for (int jp = 0; jp < 2; ++jp)
          for (int k = 0; k < 2; ++k)
            for (int kp = 0; kp < 2; ++kp) {
              const int p = i + ip, q = j + jp, r = k + kp;
              b[9 * p + 3 * q + r] += det3(edge_u(x, j, k), edge_v(x, i, kp), edge_w(x, ip, jp)) *
                                      Rational(coefficient_weight(p, q, r));
            }
  return b;
}

Rational jacobian_det(const std::array<Vec3Q, 8>& x, const Rational& u, const Rational& v,
                      const Rational& w) {
  const Rational wu[2] = {1 - u, u}, wv[2] = {1 - v, v}, ww[2] = {1 - w, w};
  Vec3Q du, dv, dw;
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) {
      du += Rational(wv[a] * ww[b]) * edge_u(x, a, b);
      dv += Rational(wu[a] * ww[b]) * edge_v(x, a, b);
      dw += Rational(wu[a] * wv[b]) * edge_w(x, a, b);
    }
  return det3(du, dv, dw);
}

Rational exact_hex_volume(const std::array<Vec3Q, 8>& x) {
  Rational s = 0;
  for (const Rational& b : bernstein_coefficients(x)) s += b;
  return s / 27;
}

bool corners_positive(const std::array<Vec3d, 8>& x) {
  for (const auto& t : kCornerTets)
    if (orient3d(x[t[0]], x[t[1]], x[t[2]], x[t[3]]) != Sign::Positive) return false;
  return true;
}

bool tets58_positive(const std::array<Vec3d, 8>& x) {
  for (const auto& t : hex_tets58())
    if (orient3d(x[t[0]], x[t[1]], x[t[2]], x[t[3]]) != Sign::Positive) return false;
  return true;
}

HexCertificate certify_hex(const std::array<Vec3d, 8>& x, int max_depth) {
  for (int c = 0; c < 8; ++c) {
    const auto& t = kCornerTets[c];
    if (orient3d(x[t[0]], x[t[1]], x[t[2]], x[t[3]]) != Sign::Positive)
      return corner_witness(to_q(x), c);
  }
  HexCertificate cert;
  cert.status = HexValidity::Valid;
  if (tets58_positive(x)) {
    cert.method = "tets58";
    return cert;
  }
  std::array<double, 27> b, bound;
  bernstein_filtered(x, b, bound);
  bool all = true;
  // Tiny bounds mean products near the underflow range, where the error bound does not hold.
  for (int i = 0; i < 27 && all; ++i)
    all = std::isfinite(b[i]) && bound[i] > 1e-250 && b[i] > bound[i];
  if (all) {
    cert.method = "bernstein";
    return cert;
  }
  return exact_tail(to_q(x), max_depth);
}

HexCertificate certify_hex(const std::array<Vec3Q, 8>& x, int max_depth) {
  for (int c = 0; c < 8; ++c) {
    const auto& t = kCornerTets[c];
    if (orient3d(x[t[0]], x[t[1]], x[t[2]], x[t[3]]) != Sign::Positive) return corner_witness(x, c);
  }
  bool all58 = true;
  for (const auto& t : hex_tets58())
    all58 = all58 && orient3d(x[t[0]], x[t[1]], x[t[2]], x[t[3]]) == Sign::Positive;
  if (all58) {
    HexCertificate cert;
    cert.status = HexValidity::Valid;
    cert.method = "tets58";
    return cert;
  }
  return exact_tail(x, max_depth);
}

}  // namespace hexquant
