// SPDX-License-Identifier: MIT
#include "untangle/energy.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace hexquant::untangle_detail {
namespace {

// Derivatives of f in the invariants (I2, I3): f = (1 - theta) I2 chi^(-2/3) + theta (I3^2+1)/chi.
struct InvariantDerivatives {
  double f2, f3, f23, f33;  // f_22 = 0
};

InvariantDerivatives invariant_derivatives(double i2, double d, double eps, double theta) {
  const Chi c = chi(d, eps);
  const double c23 = std::cbrt(c.v * c.v);  // chi^(2/3)
  const double c53 = c23 * c.v;             // chi^(5/3)
  InvariantDerivatives r;
  r.f2 = (1 - theta) / c23;
  r.f23 = -(2.0 / 3.0) * (1 - theta) * c.d1 / c53;
  r.f3 = -(2.0 / 3.0) * (1 - theta) * i2 * c.d1 / c53 +
         theta * (2 * d / c.v - (d * d + 1) * c.d1 / (c.v * c.v));
  r.f33 = (1 - theta) * i2 * ((10.0 / 9.0) * c.d1 * c.d1 / (c53 * c.v) - (2.0 / 3.0) * c.d2 / c53) +
          theta * (2 / c.v - 4 * d * c.d1 / (c.v * c.v) - (d * d + 1) * c.d2 / (c.v * c.v) +
                   2 * (d * d + 1) * c.d1 * c.d1 / (c.v * c.v * c.v));
  return r;
}

Eigen::Matrix3d cofactor(const Eigen::Matrix3d& j) {
  Eigen::Matrix3d cof;  // d det / dJ
  cof.row(0) = j.row(1).cross(j.row(2));
  cof.row(1) = j.row(2).cross(j.row(0));
  cof.row(2) = j.row(0).cross(j.row(1));
  return cof;
}

Vec9 vec(const Eigen::Matrix3d& m) {
  Vec9 v;
  for (int k = 0; k < 3; ++k)
    for (int l = 0; l < 3; ++l) v[3 * k + l] = m(k, l);
  return v;
}

}  // namespace

Chi chi(double d, double eps) {
  const double r = std::sqrt(eps * eps + d * d);
  Chi c;
  if (d >= 0) {
    c.v = 0.5 * (d + r);
    c.d1 = 0.5 + 0.5 * d / r;
  } else {
    c.v = eps * eps / (2 * (r - d));
    c.d1 = eps * eps / (2 * r * (r - d));
  }
  c.d2 = eps * eps / (2 * r * r * r);
  return c;
}

double f_eps(const Eigen::Matrix3d& j, double eps, double theta) {
  const double d = j.determinant();
  const Chi c = chi(d, eps);
  return (1 - theta) * j.squaredNorm() / std::cbrt(c.v * c.v) + theta * (d * d + 1) / c.v;
}

void f_eps_derivatives(const Eigen::Matrix3d& j, double eps, double theta, Vec9& grad,
                       ProjectedHessian& hess) {
  const double d = j.determinant();
  const double i2 = j.squaredNorm();
  const InvariantDerivatives f = invariant_derivatives(i2, d, eps, theta);
  grad = vec(2 * f.f2 * j + f.f3 * cofactor(j));

  // Signed SVD: U, V rotations, the sign of det J carried by s[2].
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(j, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d u = svd.matrixU(), v = svd.matrixV();
  Eigen::Vector3d s = svd.singularValues();
  if (u.determinant() < 0) {
    u.col(2) *= -1;
    s[2] *= -1;
  }
  if (v.determinant() < 0) {
    v.col(2) *= -1;
    s[2] *= -1;
  }
  const double inv_sqrt2 = std::sqrt(0.5);
  const int pairs[3][3] = {{0, 1, 2}, {1, 2, 0}, {0, 2, 1}};  // (i, j, third k)
  int m = 0;
  for (const auto& p : pairs) {
    const Eigen::Vector3d ui = u.col(p[0]), uj = u.col(p[1]);
    const Eigen::Vector3d vi = v.col(p[0]), vj = v.col(p[1]);
    const Eigen::Matrix3d a = ui * vj.transpose(), b = uj * vi.transpose();
    hess.mode[m] = inv_sqrt2 * (a - b);  // twist
    hess.lambda[m++] = 2 * f.f2 + f.f3 * s[p[2]];
    hess.mode[m] = inv_sqrt2 * (a + b);  // flip
    hess.lambda[m++] = 2 * f.f2 - f.f3 * s[p[2]];
  }
  // Scaling modes: the Hessian of f(I2 = |s|^2, I3 = s0 s1 s2) in s.
  const Eigen::Vector3d g2 = 2 * s;
  const Eigen::Vector3d g3(s[1] * s[2], s[0] * s[2], s[0] * s[1]);
  Eigen::Matrix3d k = Eigen::Matrix3d::Zero();
  k(0, 1) = k(1, 0) = s[2];
  k(0, 2) = k(2, 0) = s[1];
  k(1, 2) = k(2, 1) = s[0];
  const Eigen::Matrix3d a = 2 * f.f2 * Eigen::Matrix3d::Identity() + f.f3 * k +
                            f.f33 * g3 * g3.transpose() +
                            f.f23 * (g2 * g3.transpose() + g3 * g2.transpose());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(a);
  for (int c = 0; c < 3; ++c) {
    hess.mode[m] = u * es.eigenvectors().col(c).asDiagonal() * v.transpose();
    hess.lambda[m++] = es.eigenvalues()[c];
  }
  for (double& l : hess.lambda) l = std::isfinite(l) ? std::max(l, 0.0) : 0.0;
}

Mat9 f_eps_hessian(const Eigen::Matrix3d& j, double eps, double theta) {
  const double d = j.determinant();
  const InvariantDerivatives f = invariant_derivatives(j.squaredNorm(), d, eps, theta);
  const Vec9 g2 = 2 * vec(j), g3 = vec(cofactor(j));
  // Hessian of det: d2 det / dJ_ra dJ_sb = e(r,s,t) e(a,b,c) J_tc.
  Mat9 hd = Mat9::Zero();
  auto levi = [](int a, int b, int c) { return (a - b) * (b - c) * (c - a) / 2; };
  for (int r = 0; r < 3; ++r)
    for (int s = 0; s < 3; ++s) {
      if (r == s) continue;
      const int t = 3 - r - s;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) {
          if (a == b) continue;
          const int c = 3 - a - b;
          hd(3 * r + a, 3 * s + b) = levi(r, s, t) * levi(a, b, c) * j(t, c);
        }
    }
  return 2 * f.f2 * Mat9::Identity() + f.f3 * hd + f.f33 * g3 * g3.transpose() +
         f.f23 * (g2 * g3.transpose() + g3 * g2.transpose());
}

}  // namespace hexquant::untangle_detail
