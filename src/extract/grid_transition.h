// SPDX-License-Identifier: MIT
// Internal to the extract stage: a chart transition x -> R x + t with an integer translation
// (the transitions of an integer-grid map), acting on grid points and unit cubes.
#pragma once

#include "core/octahedral.h"
#include "core/rational.h"

namespace hexquant::extract_detail {

struct GridTransition {
  Rotation r;
  Vec3i t{0, 0, 0};
  bool valid = true;  // false: not a grid transition (non-integer translation or non-seamless)

  /// Converts an exact transition; invalid unless the translation is integral and small.
  static GridTransition from(const Transition& tr) {
    GridTransition g;
    g.r = tr.rotation;
    for (int i = 0; i < 3; ++i) {
      const Rational& x = tr.translation[i];
      if (x.get_den() != 1 || !x.get_num().fits_slong_p() ||
          mpz_sizeinbase(x.get_num().get_mpz_t(), 2) > 60) {
        g.valid = false;
        return g;
      }
      g.t[i] = x.get_num().get_si();
    }
    return g;
  }
  Vec3i apply(const Vec3i& x) const { return r.apply(x) + t; }
  /// Minimum corner of the image of the unit cube [k, k+1]^3.
  Vec3i cube(const Vec3i& k) const {
    Vec3i y;
    for (int i = 0; i < 3; ++i) {
      const std::int64_t v = k[r.axis(i)];
      y[i] = (r.sign(i) > 0 ? v : -v - 1) + t[i];
    }
    return y;
  }
  /// first.then(second) = second(first(x)).
  GridTransition then(const GridTransition& s) const {
    return {s.r * r, s.r.apply(t) + s.t, valid && s.valid};
  }
  GridTransition inverse() const {
    const Rotation inv = r.inverse();
    return {inv, -inv.apply(t), valid};
  }
  bool operator==(const GridTransition& o) const {
    return r == o.r && t == o.t && valid == o.valid;
  }
};

}  // namespace hexquant::extract_detail
