// SPDX-License-Identifier: MIT
// Exact geometric predicates. One orientation convention for the whole project:
// orient3d(a, b, c, d) = sign det(b - a, c - a, d - a); a tet (a, b, c, d) is positively oriented
// iff it is Positive (paper eq. 1 for parametric tets; the .hexex convention for both spaces).
#pragma once

#include <cstdint>

#include "core/rational.h"

namespace hexquant {

enum class Sign : std::int8_t { Negative = -1, Zero = 0, Positive = 1 };

inline Sign sign_of(const Rational& q) { return static_cast<Sign>(sgn(q)); }
inline int to_int(Sign s) { return static_cast<int>(s); }

/// Exact sign of det(b - a, c - a, d - a). A double filter with a proven forward error bound
/// (see predicates.cpp) decides most cases; the rest are evaluated in rationals.
Sign orient3d(const Vec3Q& a, const Vec3Q& b, const Vec3Q& c, const Vec3Q& d);
/// Same predicate on double input, evaluated exactly.
Sign orient3d(const Vec3d& a, const Vec3d& b, const Vec3d& c, const Vec3d& d);
/// Exact det(b - a, c - a, d - a) (six times the signed volume).
Rational det3(const Vec3Q& a, const Vec3Q& b, const Vec3Q& c, const Vec3Q& d);
/// Exact det(u, v, w) of three vectors.
Rational det3(const Vec3Q& u, const Vec3Q& v, const Vec3Q& w);

/// Counts how often the exact path was needed (filter failures), for --stats.
std::uint64_t orient3d_exact_fallbacks();

}  // namespace hexquant
