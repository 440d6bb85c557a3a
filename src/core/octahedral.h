// SPDX-License-Identifier: MIT
// The octahedral group Oct (the 24 rotations of the cube) and chart transitions (paper eq. 2).
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "core/rational.h"

namespace hexquant {

/// A rotation of Oct, a signed permutation matrix with determinant +1, acting by
/// (R x)[i] = sign(i) * x[axis(i)]. Stored as its index 0..23 into a static table; index 0 is the
/// identity. Composition and inverse are table lookups.
class Rotation {
 public:
  constexpr Rotation() = default;
  static Rotation from_index(int index);
  /// The rotation with (R x)[i] = signs[i] * x[axes[i]]; returns false if not a proper rotation.
  static bool from_signed_permutation(std::array<int, 3> axes, std::array<int, 3> signs,
                                      Rotation& out);
  static Rotation identity() { return {}; }
  static constexpr int kCount = 24;

  int index() const { return index_; }
  bool is_identity() const { return index_ == 0; }
  /// Source axis read by output slot i.
  int axis(int i) const;
  /// Sign applied to output slot i (+1 or -1).
  int sign(int i) const;
  /// Image of the unit axis e_j: R e_j = sign * e_{slot}. Returns slot, writes sign.
  int image_of_axis(int j, int& sign_out) const;

  Rotation inverse() const;
  /// (*this * other)(x) = this(other(x)).
  Rotation operator*(Rotation other) const;
  bool operator==(const Rotation&) const = default;

  template <class V>
  V apply(const V& x) const {
    V r;
    for (int i = 0; i < 3; ++i) {
      r[i] = x[axis(i)];
      if (sign(i) < 0) r[i] = -r[i];
    }
    return r;
  }
  /// Order of the element in the group: 1 (identity), 4 (quarter turn about a coordinate axis),
  /// 2 (half turn about a coordinate or face-diagonal axis), 3 (third turn about a body diagonal).
  int order() const;
  /// For a quarter or half turn about a coordinate axis, that axis (0..2); otherwise -1.
  int coordinate_axis() const;
  std::string to_string() const;

 private:
  explicit constexpr Rotation(std::uint8_t index) : index_(index) {}
  std::uint8_t index_ = 0;
};

/// A chart transition T(x) = R x + t with an exact translation.
struct Transition {
  Rotation rotation;
  Vec3Q translation;

  static Transition identity() { return {}; }
  bool is_identity() const {
    return rotation.is_identity() && translation[0] == 0 && translation[1] == 0 &&
           translation[2] == 0;
  }
  Vec3Q apply(const Vec3Q& x) const { return rotation.apply(x) + translation; }
  /// Applies only the rotation (for difference vectors).
  Vec3Q apply_vector(const Vec3Q& v) const { return rotation.apply(v); }
  /// first.then(second) is x -> second(first(x)): rotation R2 R1, translation R2 t1 + t2.
  Transition then(const Transition& second) const {
    return {second.rotation * rotation, second.rotation.apply(translation) + second.translation};
  }
  Transition inverse() const {
    const Rotation inv = rotation.inverse();
    return {inv, -inv.apply(translation)};
  }
  bool operator==(const Transition& o) const {
    return rotation == o.rotation && translation == o.translation;
  }
};

}  // namespace hexquant
