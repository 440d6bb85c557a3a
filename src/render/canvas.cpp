// SPDX-License-Identifier: MIT
// The supersampled canvas: exact fixed-point triangle coverage, analytic line and dot coverage.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "render/canvas.h"

namespace hexquant::render_detail {
namespace {

// Vertices are snapped to 1/256 of a sample; edge functions of snapped points are exact in
// 64-bit integers for canvases up to 2^20 samples wide (products stay below 2^57).
constexpr std::int64_t kSub = 256;

std::int64_t snap(double v) {
  return static_cast<std::int64_t>(std::llround(v * kSub));
}

struct FixedPoint {
  std::int64_t x, y;
};

/// Twice the signed area of (a, b, p); positive when p is to the left of a -> b in a y-down
/// frame seen as y-up (the sign convention only has to be consistent).
std::int64_t edge(const FixedPoint& a, const FixedPoint& b, const FixedPoint& p) {
  return (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
}

/// Exactly one of the two directions of a non-degenerate edge owns the samples on it.
bool owns_edge(const FixedPoint& a, const FixedPoint& b) {
  const std::int64_t dy = b.y - a.y, dx = b.x - a.x;
  return dy < 0 || (dy == 0 && dx > 0);
}

double segment_distance(double px, double py, const std::array<double, 4>& s) {
  const double dx = s[2] - s[0], dy = s[3] - s[1];
  const double len2 = dx * dx + dy * dy;
  double t = len2 > 0 ? ((px - s[0]) * dx + (py - s[1]) * dy) / len2 : 0;
  t = std::clamp(t, 0.0, 1.0);
  const double ex = s[0] + t * dx - px, ey = s[1] + t * dy - py;
  return std::sqrt(ex * ex + ey * ey);
}

float coverage(double half_width, double distance) {
  return static_cast<float>(std::clamp(half_width + 0.5 - distance, 0.0, 1.0));
}

// Grid line colours by parameter axis (u, v, w).
constexpr std::array<std::array<float, 3>, 3> kGridColour{
    {{190, 40, 40}, {30, 140, 50}, {40, 70, 200}}};

}  // namespace

Canvas::Canvas(int width, int rows, int y_offset, Rgb background)
    : w_(width),
      h_(rows),
      y_off_(y_offset),
      depth_(static_cast<std::size_t>(width) * rows, std::numeric_limits<float>::infinity()),
      colour_(3 * static_cast<std::size_t>(width) * rows) {
  for (std::size_t i = 0; i < depth_.size(); ++i) {
    colour_[3 * i] = background.r;
    colour_[3 * i + 1] = background.g;
    colour_[3 * i + 2] = background.b;
  }
}

void Canvas::blend(std::size_t i, const std::array<float, 3>& c, float alpha) {
  float* d = &colour_[3 * i];
  for (int k = 0; k < 3; ++k) d[k] += alpha * (c[k] - d[k]);
}

void Canvas::fill_triangle(const ScreenPoint& a, const ScreenPoint& b, const ScreenPoint& c,
                           const FaceStyle& style) {
  FixedPoint p[3] = {{snap(a.x), snap(a.y)}, {snap(b.x), snap(b.y)}, {snap(c.x), snap(c.y)}};
  ScreenPoint s[3] = {a, b, c};
  std::int64_t area = edge(p[0], p[1], p[2]);
  if (area == 0) return;
  if (area < 0) {  // two-sided: make the orientation positive
    std::swap(p[1], p[2]);
    std::swap(s[1], s[2]);
    area = -area;
  }
  // Sample bounding box (sample (i, j) sits at (i + 1/2, j + 1/2)).
  const std::int64_t min_x = std::min({p[0].x, p[1].x, p[2].x});
  const std::int64_t max_x = std::max({p[0].x, p[1].x, p[2].x});
  const std::int64_t min_y = std::min({p[0].y, p[1].y, p[2].y});
  const std::int64_t max_y = std::max({p[0].y, p[1].y, p[2].y});
  const int x0 = std::max<std::int64_t>(0, (min_x - kSub / 2 + kSub - 1) / kSub - 1);
  const int x1 = static_cast<int>(std::min<std::int64_t>(w_ - 1, (max_x - kSub / 2) / kSub + 1));
  const int y0 = std::max<std::int64_t>(y_off_, (min_y - kSub / 2 + kSub - 1) / kSub - 1);
  const int y1 =
      static_cast<int>(std::min<std::int64_t>(y_off_ + h_ - 1, (max_y - kSub / 2) / kSub + 1));
  if (x0 > x1 || y0 > y1) return;

  // Depth plane z = zx * x + zy * y + z0 in sample coordinates.
  const double ux = s[1].x - s[0].x, uy = s[1].y - s[0].y, uz = s[1].z - s[0].z;
  const double vx = s[2].x - s[0].x, vy = s[2].y - s[0].y, vz = s[2].z - s[0].z;
  const double det = ux * vy - uy * vx;
  const double zx = (uz * vy - uy * vz) / det, zy = (ux * vz - uz * vx) / det;
  const double zc = s[0].z - zx * s[0].x - zy * s[0].y;

  const bool own[3] = {owns_edge(p[1], p[2]), owns_edge(p[2], p[0]), owns_edge(p[0], p[1])};
  const bool opaque = style.opacity >= 1;
  for (int j = y0; j <= y1; ++j) {
    const FixedPoint q0{x0 * kSub + kSub / 2, j * kSub + kSub / 2};
    std::int64_t e[3] = {edge(p[1], p[2], q0), edge(p[2], p[0], q0), edge(p[0], p[1], q0)};
    // Stepping one sample to the right changes edge(a, b, q) by -(b.y - a.y) * kSub.
    const std::int64_t step[3] = {-(p[2].y - p[1].y) * kSub, -(p[0].y - p[2].y) * kSub,
                                  -(p[1].y - p[0].y) * kSub};
    for (int i = x0; i <= x1; ++i, e[0] += step[0], e[1] += step[1], e[2] += step[2]) {
      bool inside = true;
      for (int k = 0; k < 3 && inside; ++k) inside = e[k] > 0 || (e[k] == 0 && own[k]);
      if (!inside) continue;
      const double px = i + 0.5, py = j + 0.5;
      const float z = static_cast<float>(zx * px + zy * py + zc);
      const std::size_t idx = static_cast<std::size_t>(j - y_off_) * w_ + i;
      if (opaque ? !(z < depth_[idx]) : !(z < depth_[idx] - bias_)) continue;
      std::array<float, 3> col = style.colour;
      for (int g = 0; g < style.n_grid; ++g) {
        const auto& pl = style.grid[g];
        const double u = pl[0] * px + pl[1] * py + pl[2];
        const double d = std::abs(u - std::round(u)) / pl[3];
        const float cov = coverage(style.grid_half_width, d);
        for (int k = 0; k < 3 && cov > 0; ++k) col[k] += cov * (kGridColour[g][k] - col[k]);
      }
      if (style.n_sides > 0 && style.outline_strength > 0) {
        double d = std::numeric_limits<double>::infinity();
        for (int k = 0; k < style.n_sides; ++k)
          d = std::min(d, segment_distance(px, py, style.sides[k]));
        const float cov = coverage(style.outline_half_width, d) * style.outline_strength;
        for (int k = 0; k < 3 && cov > 0; ++k) col[k] += cov * (style.outline_colour[k] - col[k]);
      }
      if (opaque) {
        depth_[idx] = z;
        float* out = &colour_[3 * idx];
        out[0] = col[0], out[1] = col[1], out[2] = col[2];
      } else {
        blend(idx, col, style.opacity);
      }
    }
  }
}

void Canvas::draw_segment(const ScreenPoint& a, const ScreenPoint& b, double hw,
                          const std::array<float, 3>& colour) {
  const double reach = hw + 1;
  const int x0 = std::max(0, static_cast<int>(std::floor(std::min(a.x, b.x) - reach)));
  const int x1 = std::min(w_ - 1, static_cast<int>(std::ceil(std::max(a.x, b.x) + reach)));
  const int y0 = std::max(y_off_, static_cast<int>(std::floor(std::min(a.y, b.y) - reach)));
  const int y1 = std::min(y_off_ + h_ - 1, static_cast<int>(std::ceil(std::max(a.y, b.y) + reach)));
  const double dx = b.x - a.x, dy = b.y - a.y, len2 = dx * dx + dy * dy;
  for (int j = y0; j <= y1; ++j) {
    for (int i = x0; i <= x1; ++i) {
      const double px = i + 0.5, py = j + 0.5;
      double t = len2 > 0 ? ((px - a.x) * dx + (py - a.y) * dy) / len2 : 0;
      t = std::clamp(t, 0.0, 1.0);
      const double ex = a.x + t * dx - px, ey = a.y + t * dy - py;
      const float cov = coverage(hw, std::sqrt(ex * ex + ey * ey));
      if (cov <= 0) continue;
      const std::size_t idx = static_cast<std::size_t>(j - y_off_) * w_ + i;
      const float z = static_cast<float>(a.z + t * (b.z - a.z));
      if (!(z <= depth_[idx] + bias_)) continue;
      blend(idx, colour, cov);
      if (cov >= 0.5f && z < depth_[idx]) depth_[idx] = z;
    }
  }
}

void Canvas::draw_dot(const ScreenPoint& p, double r, double rim,
                      const std::array<float, 3>& colour, const std::array<float, 3>& rim_colour) {
  const int x0 = std::max(0, static_cast<int>(std::floor(p.x - r - 1)));
  const int x1 = std::min(w_ - 1, static_cast<int>(std::ceil(p.x + r + 1)));
  const int y0 = std::max(y_off_, static_cast<int>(std::floor(p.y - r - 1)));
  const int y1 = std::min(y_off_ + h_ - 1, static_cast<int>(std::ceil(p.y + r + 1)));
  const float z = static_cast<float>(p.z);
  for (int j = y0; j <= y1; ++j) {
    for (int i = x0; i <= x1; ++i) {
      const double ex = i + 0.5 - p.x, ey = j + 0.5 - p.y;
      const double d = std::sqrt(ex * ex + ey * ey);
      const float cov = coverage(r - 0.5, d);
      if (cov <= 0) continue;
      const std::size_t idx = static_cast<std::size_t>(j - y_off_) * w_ + i;
      if (!(z <= depth_[idx] + 2 * bias_)) continue;
      const float inner = coverage(r - rim - 0.5, d);
      std::array<float, 3> c;
      for (int k = 0; k < 3; ++k) c[k] = rim_colour[k] + inner * (colour[k] - rim_colour[k]);
      blend(idx, c, cov);
      if (cov >= 0.5f) depth_[idx] = std::min(depth_[idx], z);
    }
  }
}

void Canvas::downsample_into(Image& img, int factor) const {
  const float inv = 1.0f / static_cast<float>(factor * factor);
  const int first = y_off_ / factor, last = std::min(img.height, (y_off_ + h_) / factor);
  for (int y = first; y < last; ++y) {
    for (int x = 0; x < img.width; ++x) {
      float sum[3] = {0, 0, 0};
      for (int j = 0; j < factor; ++j) {
        const std::size_t row = static_cast<std::size_t>(y * factor + j - y_off_) * w_;
        const float* s = &colour_[3 * (row + static_cast<std::size_t>(x) * factor)];
        for (int i = 0; i < factor; ++i)
          for (int k = 0; k < 3; ++k) sum[k] += s[3 * i + k];
      }
      std::uint8_t* out = &img.rgb[3 * (static_cast<std::size_t>(y) * img.width + x)];
      for (int k = 0; k < 3; ++k)
        out[k] = static_cast<std::uint8_t>(std::clamp(std::lround(sum[k] * inv), 0L, 255L));
    }
  }
}

}  // namespace hexquant::render_detail
