// SPDX-License-Identifier: MIT
// Overlays at the final resolution: text, caption, legend (colour bar + swatches), labels.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "render/canvas.h"

namespace hexquant::render_detail {
namespace {

constexpr Rgb kText{35, 35, 35};

void put(Image& img, int x, int y, Rgb c, float alpha) {
  if (x < 0 || y < 0 || x >= img.width || y >= img.height) return;
  std::uint8_t* p = &img.rgb[3 * (static_cast<std::size_t>(y) * img.width + x)];
  const std::uint8_t c3[3] = {c.r, c.g, c.b};
  for (int k = 0; k < 3; ++k)
    p[k] = static_cast<std::uint8_t>(std::lround(p[k] + alpha * (c3[k] - p[k])));
}

Rgb ramp(const ColourBar& bar, double v) {
  const auto& s = bar.stops;
  if (v <= s.front().first) return s.front().second;
  for (std::size_t i = 1; i < s.size(); ++i) {
    if (v <= s[i].first) {
      const double t = (v - s[i - 1].first) / (s[i].first - s[i - 1].first);
      auto mix = [&](std::uint8_t a, std::uint8_t b) {
        return static_cast<std::uint8_t>(std::lround(a + t * (b - a)));
      };
      const Rgb a = s[i - 1].second, b = s[i].second;
      return {mix(a.r, b.r), mix(a.g, b.g), mix(a.b, b.b)};
    }
  }
  return s.back().second;
}

struct BarLayout {
  int bar_w, bar_h, gap;
};
BarLayout bar_layout(int scale, int image_h) {
  return {10 * scale, std::max(60, image_h * 3 / 10), 4 * scale};
}

}  // namespace

int text_width(std::string_view text, int scale) {
  return text.empty() ? 0 : static_cast<int>(text.size()) * kGlyphAdvance * scale - scale;
}

void draw_text(Image& img, int x, int y, std::string_view text, Rgb colour, int scale) {
  for (std::size_t n = 0; n < text.size(); ++n) {
    const auto& rows = glyph(text[n]);
    const int gx = x + static_cast<int>(n) * kGlyphAdvance * scale;
    for (int r = 0; r < kGlyphHeight; ++r)
      for (int c = 0; c < kGlyphWidth; ++c)
        if (rows[r] & (1 << (4 - c)))
          for (int j = 0; j < scale; ++j)
            for (int i = 0; i < scale; ++i)
              put(img, gx + c * scale + i, y + r * scale + j, colour, 1);
  }
}

void fill_rect(Image& img, int x0, int y0, int x1, int y1, Rgb colour, float alpha) {
  for (int y = std::max(0, y0); y < std::min(img.height, y1); ++y)
    for (int x = std::max(0, x0); x < std::min(img.width, x1); ++x) put(img, x, y, colour, alpha);
}

int text_scale(const Image& image) {
  return std::max(1, image.height / 600);
}

int legend_width(const Scene& s, int scale) {
  int w = 0;
  const int swatch = (kGlyphHeight - 2) * scale + 4 * scale;
  for (const LegendEntry& e : s.legend) w = std::max(w, swatch + text_width(e.text, scale));
  if (s.colour_bar) {
    const BarLayout b = bar_layout(scale, 0);
    w = std::max(w, text_width(s.colour_bar->title, scale));
    for (const auto& [v, t] : s.colour_bar->marks)
      w = std::max(w, b.bar_w + b.gap + text_width(t, scale));
  }
  return w > 0 ? w + 8 * scale : 0;
}

int caption_height(const Scene& s, int scale) {
  return static_cast<int>(s.caption.size()) * kLineHeight * scale +
         (s.caption.empty() ? 0 : 2 * scale);
}

void draw_caption(Image& img, const Scene& s, int margin, int scale) {
  for (std::size_t i = 0; i < s.caption.size(); ++i)
    draw_text(img, margin, margin + static_cast<int>(i) * kLineHeight * scale, s.caption[i], kText,
              scale);
}

void draw_legend(Image& img, const Scene& s, int margin, int top, int scale) {
  const int w = legend_width(s, scale);
  if (w == 0) return;
  const int x0 = img.width - margin - w + 4 * scale;
  int y = top;
  const int line = kLineHeight * scale;
  if (s.colour_bar && s.colour_bar->stops.size() >= 2) {
    const ColourBar& bar = *s.colour_bar;
    const BarLayout b = bar_layout(scale, img.height);
    draw_text(img, x0, y, bar.title, kText, scale);
    y += line + scale;
    const double lo = bar.stops.front().first, hi = bar.stops.back().first;
    for (int j = 0; j < b.bar_h; ++j) {  // top = high values
      const Rgb c = ramp(bar, hi - (hi - lo) * (j + 0.5) / b.bar_h);
      fill_rect(img, x0, y + j, x0 + b.bar_w, y + j + 1, c);
    }
    int last_text = -1000000;
    for (const auto& [v, t] : bar.marks) {
      const double f = std::clamp((hi - v) / (hi - lo), 0.0, 1.0);
      const int my = y + static_cast<int>(std::lround(f * (b.bar_h - 1)));
      fill_rect(img, x0 - 2 * scale, my, x0 + b.bar_w + 2 * scale, my + std::max(1, scale / 2 + 1),
                kText);
      // Marks in the order given; a text that would overlap the previous one moves down.
      int ty = std::max(my - (kGlyphHeight - 2) * scale / 2, last_text + line);
      draw_text(img, x0 + b.bar_w + b.gap, ty, t, kText, scale);
      last_text = ty;
    }
    y += std::max(b.bar_h, last_text + line - y) + line / 2;
  }
  const int sw = (kGlyphHeight - 2) * scale;
  for (const LegendEntry& e : s.legend) {
    fill_rect(img, x0, y, x0 + sw, y + sw, e.colour);
    draw_text(img, x0 + sw + 4 * scale, y, e.text, kText, scale);
    y += line + scale;
  }
}

int draw_labels(Image& img, const Scene& s, const Camera& cam, int scale) {
  struct Box {
    int x0, y0, x1, y1;
  };
  std::vector<Box> placed;
  int drawn = 0;
  const int pad = scale;
  for (const SceneLabel& l : s.labels) {
    const Vec3d p = cam.project(l.at);
    const int w = text_width(l.text, scale), h = (kGlyphHeight - 2) * scale;
    const int x = static_cast<int>(std::lround(p[0])) - w / 2;
    const int y = static_cast<int>(std::lround(p[1])) - h / 2;
    const Box b{x - pad, y - pad, x + w + pad, y + h + pad};
    if (b.x0 < 0 || b.y0 < 0 || b.x1 > img.width || b.y1 > img.height) continue;
    const bool overlaps = std::any_of(placed.begin(), placed.end(), [&](const Box& o) {
      return b.x0 < o.x1 && o.x0 < b.x1 && b.y0 < o.y1 && o.y0 < b.y1;
    });
    if (overlaps) continue;
    fill_rect(img, b.x0, b.y0, b.x1, b.y1, {255, 255, 255}, 0.8f);
    draw_text(img, x, y, l.text, l.colour, scale);
    placed.push_back(b);
    ++drawn;
  }
  return drawn;
}

}  // namespace hexquant::render_detail
