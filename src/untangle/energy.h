// SPDX-License-Identifier: MIT
// The per-simplex energy f_eps of Garanzha et al. 2021 and its PSD-projected Hessian in J-space.
// Internal to the untangle stage (tested directly by tests/untangle).
#pragma once

#include <Eigen/Core>
#include <array>

namespace hexquant::untangle_detail {

using Vec9 = Eigen::Matrix<double, 9, 1>;
using Mat9 = Eigen::Matrix<double, 9, 9>;

/// chi(D, eps) = (D + sqrt(eps^2 + D^2)) / 2 and its first two derivatives in D; for D < 0 the
/// cancellation-free form eps^2 / (2 (sqrt(eps^2 + D^2) - D)).
struct Chi {
  double v, d1, d2;
};
Chi chi(double d, double eps);

/// f_eps(J) = (1 - theta) ||J||^2 / chi^(2/3) + theta (D^2 + 1) / chi, D = det J.
double f_eps(const Eigen::Matrix3d& j, double eps, double theta);

/// Gradient (vec index 3k + l <-> J(k, l)) and the eigen-system of the Hessian of f_eps at J with
/// negative eigenvalues clamped to 0: hessian+ = sum_m lambda[m] vec(mode[m]) vec(mode[m])^T,
/// modes orthonormal. Analytic (Smith, de Goes, Kim 2019): f_eps depends on J only through
/// I2 = ||J||^2 and I3 = det J, so with the signed SVD J = U diag(s) V^T the twist modes
/// U (e_i e_j^T - e_j e_i^T) V^T / sqrt 2 have eigenvalue 2 f_2 + f_3 s_k, the flip modes (with +)
/// 2 f_2 - f_3 s_k, and the three scaling modes U diag(w) V^T come from the 3x3 Hessian of f in s.
struct ProjectedHessian {
  std::array<Eigen::Matrix3d, 9> mode;
  std::array<double, 9> lambda;
};
void f_eps_derivatives(const Eigen::Matrix3d& j, double eps, double theta, Vec9& grad,
                       ProjectedHessian& hess);

/// The full (unprojected) Hessian in J-space, by the chain rule on (I2, I3); for tests.
Mat9 f_eps_hessian(const Eigen::Matrix3d& j, double eps, double theta);

}  // namespace hexquant::untangle_detail
