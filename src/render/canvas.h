// SPDX-License-Identifier: MIT
// Internal to src/render: the supersampled canvas, its primitives and the final-resolution
// overlays (text, legend, labels).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "render/render.h"

namespace hexquant::render_detail {

/// A projected point in sample units (x right, y down) with its depth (smaller is closer).
struct ScreenPoint {
  double x = 0, y = 0, z = 0;
};

/// Colour and depth per sample of a band of sample rows [y_offset, y_offset + rows) of the whole
/// supersampled picture (bands bound the memory; primitives use whole-picture coordinates and are
/// clipped to the band). Colours are blended in floats and rounded once when the band is
/// box-filtered down into the image.
class Canvas {
 public:
  Canvas(int width, int rows, int y_offset, Rgb background);
  int width() const { return w_; }
  int rows() const { return h_; }
  int y_offset() const { return y_off_; }

  /// Per-face extras of fill_triangle.
  struct FaceStyle {
    std::array<float, 3> colour{};  // shaded fill colour
    float opacity = 1;              // < 1: blend, test against depth - bias, no depth write
    // Outline: the sides (a, b) of the face polygon (up to 4), half width and strength.
    int n_sides = 0;
    std::array<std::array<double, 4>, 4> sides{};  // x0, y0, x1, y1
    float outline_half_width = 0, outline_strength = 0;
    std::array<float, 3> outline_colour{};
    // Integer grid: per axis the screen-plane u(x, y) = a x + b y + c and its gradient norm.
    int n_grid = 0;
    std::array<std::array<double, 4>, 3> grid{};  // a, b, c, |grad|
    float grid_half_width = 0;
  };
  /// Covers the samples inside triangle (a, b, c) (either orientation) by exact fixed-point edge
  /// functions with the top-left rule.
  void fill_triangle(const ScreenPoint& a, const ScreenPoint& b, const ScreenPoint& c,
                     const FaceStyle& style);
  /// A segment of half width hw (samples) with round caps, analytic coverage, depth-tested
  /// against depth + bias; writes depth where it covers at least half a sample.
  void draw_segment(const ScreenPoint& a, const ScreenPoint& b, double hw,
                    const std::array<float, 3>& colour);
  /// A disc of radius r with a rim of width rim in rim_colour.
  void draw_dot(const ScreenPoint& p, double r, double rim, const std::array<float, 3>& colour,
                const std::array<float, 3>& rim_colour);

  void set_depth_bias(double bias) { bias_ = bias; }
  /// Box filter: factor x factor samples per pixel, written into the image rows of this band.
  void downsample_into(Image& image, int factor) const;

 private:
  void blend(std::size_t i, const std::array<float, 3>& c, float alpha);
  int w_, h_, y_off_;
  double bias_ = 0;
  std::vector<float> depth_;
  std::vector<float> colour_;  // 3 per sample
};

// ---------------------------------------------------------------------------------------------
// Final-resolution overlays (overlay.cpp)

/// The built-in 5x7 bitmap font (9 rows with descenders), ASCII 32..126; other bytes print '?'.
inline constexpr int kGlyphWidth = 5, kGlyphHeight = 9, kGlyphAdvance = 6, kLineHeight = 11;
/// Row bits of a glyph (bit 4 = leftmost column).
const std::array<std::uint8_t, kGlyphHeight>& glyph(char c);

int text_width(std::string_view text, int scale);
/// Draws text with its top-left corner at (x, y), clipped to the image.
void draw_text(Image& image, int x, int y, std::string_view text, Rgb colour, int scale);
/// Fills a rectangle, blended with `alpha`.
void fill_rect(Image& image, int x0, int y0, int x1, int y1, Rgb colour, float alpha = 1);

/// Text scale for an image: 1 below 1200 pixels height, 2 below 1800, ...
int text_scale(const Image& image);
/// Width of the legend column (0 if the scene has no legend).
int legend_width(const Scene& scene, int scale);
int caption_height(const Scene& scene, int scale);
void draw_caption(Image& image, const Scene& scene, int margin, int scale);
/// The legend column at the right, from row `top` down (below the caption, which may be wider
/// than the scene area).
void draw_legend(Image& image, const Scene& scene, int margin, int top, int scale);
/// Greedy placement at the projected anchors: a label is drawn unless its box overlaps one drawn
/// before or leaves the image. Returns the number drawn.
int draw_labels(Image& image, const Scene& scene, const Camera& camera, int scale);

}  // namespace hexquant::render_detail
