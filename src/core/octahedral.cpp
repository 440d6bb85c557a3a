// SPDX-License-Identifier: MIT
#include "core/octahedral.h"

#include <algorithm>
#include <stdexcept>

namespace hexquant {
namespace {

struct Table {
  std::array<std::array<std::int8_t, 3>, 24> axis{};
  std::array<std::array<std::int8_t, 3>, 24> sign{};
  std::array<std::array<std::uint8_t, 24>, 24> mul{};
  std::array<std::uint8_t, 24> inv{};
  std::array<std::int8_t, 24> order{};
  std::array<std::int8_t, 24> coord_axis{};

  int find(const std::array<int, 3>& ax, const std::array<int, 3>& sg) const {
    for (int r = 0; r < 24; ++r) {
      bool same = true;
      for (int i = 0; i < 3; ++i) same = same && axis[r][i] == ax[i] && sign[r][i] == sg[i];
      if (same) return r;
    }
    return -1;
  }

  Table() {
    // Enumerate signed permutations with determinant +1; the identity comes first because the
    // permutations and sign patterns are enumerated in lexicographic order starting at (0,1,2),+++.
    std::array<int, 3> perm{0, 1, 2};
    int n = 0;
    do {
      const int inversions = (perm[0] > perm[1]) + (perm[0] > perm[2]) + (perm[1] > perm[2]);
      const int perm_sign = inversions % 2 == 0 ? 1 : -1;
      for (int s = 0; s < 8; ++s) {
        const std::array<int, 3> sg{(s & 4) ? -1 : 1, (s & 2) ? -1 : 1, (s & 1) ? -1 : 1};
        if (perm_sign * sg[0] * sg[1] * sg[2] != 1) continue;
        for (int i = 0; i < 3; ++i) {
          axis[n][i] = static_cast<std::int8_t>(perm[i]);
          sign[n][i] = static_cast<std::int8_t>(sg[i]);
        }
        ++n;
      }
    } while (std::next_permutation(perm.begin(), perm.end()));
    if (n != 24) throw std::logic_error("octahedral group enumeration");
    for (int a = 0; a < 24; ++a) {
      for (int b = 0; b < 24; ++b) {
        // (A B x)[i] = sa_i (B x)[pa_i] = sa_i sb_{pa_i} x[pb_{pa_i}]
        std::array<int, 3> ax{}, sg{};
        for (int i = 0; i < 3; ++i) {
          const int j = axis[a][i];
          ax[i] = axis[b][j];
          sg[i] = sign[a][i] * sign[b][j];
        }
        mul[a][b] = static_cast<std::uint8_t>(find(ax, sg));
      }
    }
    for (int a = 0; a < 24; ++a) {
      for (int b = 0; b < 24; ++b) {
        if (mul[a][b] == 0) inv[a] = static_cast<std::uint8_t>(b);
      }
      // Order of the element: smallest k with a^k = id.
      int k = 1, p = a;
      while (p != 0) {
        p = mul[a][p];
        ++k;
      }
      order[a] = static_cast<std::int8_t>(a == 0 ? 1 : k);
      // A rotation about coordinate axis k fixes e_k (slot k reads axis k with sign +).
      coord_axis[a] = -1;
      if (a != 0) {
        for (int i = 0; i < 3; ++i) {
          const bool fixes = axis[a][i] == i && sign[a][i] == 1;
          if (fixes) coord_axis[a] = static_cast<std::int8_t>(i);
        }
      }
    }
  }
};

const Table& table() {
  static const Table t;
  return t;
}

}  // namespace

Rotation Rotation::from_index(int index) {
  if (index < 0 || index >= kCount) throw std::out_of_range("rotation index");
  return Rotation(static_cast<std::uint8_t>(index));
}

bool Rotation::from_signed_permutation(std::array<int, 3> axes, std::array<int, 3> signs,
                                       Rotation& out) {
  const int r = table().find(axes, signs);
  if (r < 0) return false;
  out = Rotation(static_cast<std::uint8_t>(r));
  return true;
}

int Rotation::axis(int i) const { return table().axis[index_][i]; }
int Rotation::sign(int i) const { return table().sign[index_][i]; }

int Rotation::image_of_axis(int j, int& sign_out) const {
  for (int i = 0; i < 3; ++i) {
    if (axis(i) == j) {
      sign_out = sign(i);
      return i;
    }
  }
  sign_out = 0;
  return -1;
}

Rotation Rotation::inverse() const { return Rotation(table().inv[index_]); }
Rotation Rotation::operator*(Rotation other) const {
  return Rotation(table().mul[index_][other.index_]);
}
int Rotation::order() const { return table().order[index_]; }
int Rotation::coordinate_axis() const { return table().coord_axis[index_]; }

std::string Rotation::to_string() const {
  std::string s = "(";
  for (int i = 0; i < 3; ++i) {
    if (i) s += ',';
    s += sign(i) < 0 ? '-' : '+';
    s += static_cast<char>('u' + axis(i));
  }
  return s + ")";
}

}  // namespace hexquant
