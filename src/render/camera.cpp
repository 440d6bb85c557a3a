// SPDX-License-Identifier: MIT
// Views, the orthographic camera and the cut plane syntax.
#include <cmath>
#include <numbers>
#include <string>

#include "render/render.h"

namespace hexquant {
namespace {

Vec3d normalized(const Vec3d& a) {
  return (1 / norm(a)) * a;
}

/// z up, unless the view looks along z (then y up).
View make_view(std::string name, const Vec3d& direction) {
  View v;
  v.name = std::move(name);
  v.direction = normalized(direction);
  const Vec3d hint = std::abs(v.direction[2]) > 0.999 ? Vec3d{0, 1, 0} : Vec3d{0, 0, 1};
  const Vec3d right = normalized(cross(hint, v.direction));
  v.up = cross(v.direction, right);
  return v;
}

bool number(std::string_view s, double& out) {
  return parse_double(s, out) == ParseStatus::Ok;
}

}  // namespace

Result<View> parse_view(std::string_view text) {
  struct Named {
    const char* name;
    Vec3d d;
  };
  static const Named kNamed[] = {{"iso", {1, 1, 1}}, {"-iso", {-1, -1, -1}}, {"x", {1, 0, 0}},
                                 {"-x", {-1, 0, 0}}, {"y", {0, 1, 0}},       {"-y", {0, -1, 0}},
                                 {"z", {0, 0, 1}},   {"-z", {0, 0, -1}}};
  for (const Named& n : kNamed)
    if (text == n.name) return make_view(n.name, n.d);
  const auto comma = text.find(',');
  double az = 0, el = 0;
  if (comma != std::string_view::npos && number(text.substr(0, comma), az) &&
      number(text.substr(comma + 1), el) && std::abs(el) <= 90) {
    const double a = az * std::numbers::pi / 180, e = el * std::numbers::pi / 180;
    return make_view(std::string(text),
                     {std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e)});
  }
  return make_error(ErrorCode::Usage,
                    "view '" + std::string(text) +
                        "': expected iso, -iso, x, -x, y, -y, z, -z or AZ,EL in degrees");
}

Vec3d Camera::project(const Vec3d& p) const {
  return {cx + scale * dot(p, right), cy - scale * dot(p, up), -dot(p, direction)};
}

RenderOptions::RenderOptions() : view(make_view("iso", {1, 1, 1})) {}

Result<CutPlane> parse_cut(std::string_view text) {
  CutPlane cut;
  if (text == "none" || text.empty()) return cut;
  std::string_view s = text;
  if (!s.empty() && s[0] == '-') {
    cut.remove_below = true;
    s.remove_prefix(1);
  }
  const auto colon = s.find(':');
  const std::string_view axis = s.substr(0, colon);
  cut.axis = axis == "x" ? 0 : axis == "y" ? 1 : axis == "z" ? 2 : -1;
  if (cut.axis < 0 || colon == std::string_view::npos ||
      !number(s.substr(colon + 1), cut.fraction) || cut.fraction < 0 || cut.fraction > 1)
    return make_error(ErrorCode::Usage, "cut '" + std::string(text) +
                                            "': expected AXIS:FRACTION or -AXIS:FRACTION (AXIS "
                                            "x, y or z, FRACTION in [0, 1]) or none");
  return cut;
}

}  // namespace hexquant
