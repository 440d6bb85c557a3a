// SPDX-License-Identifier: MIT
// Internal to src/render: small helpers the scene builders share.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "render/render.h"

namespace hexquant::render_detail {

inline Rgb mix(Rgb a, Rgb b, double t) {
  auto m = [t](int x, int y) { return static_cast<std::uint8_t>(std::lround(x + t * (y - x))); };
  return {m(a.r, b.r), m(a.g, b.g), m(a.b, b.b)};
}

/// A pastel colour per block id (12 colours, neighbouring ids differ).
inline Rgb block_colour(int id) {
  static constexpr Rgb kColours[12] = {{141, 211, 199}, {255, 255, 179}, {190, 186, 218},
                                       {251, 128, 114}, {128, 177, 211}, {253, 180, 98},
                                       {179, 222, 105}, {252, 205, 229}, {217, 217, 217},
                                       {188, 128, 189}, {204, 235, 197}, {255, 237, 111}};
  const unsigned u = static_cast<unsigned>(id) * 7u;  // a stride coprime to 12
  return kColours[u % 12];
}

inline std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

inline std::string cut_name(const CutPlane& c) {
  if (c.axis < 0) return "none";
  return std::string(c.remove_below ? "-" : "") + "xyz"[c.axis] + ":" + fixed(c.fraction, 2);
}

}  // namespace hexquant::render_detail
