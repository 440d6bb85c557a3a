// SPDX-License-Identifier: MIT
// Pictures are checked by their pixels: where the geometry must land (orthographic fit), which
// colours must appear (negative hexes, interior faces exposed by a cut), determinism, PNG round
// trip.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "render/render.h"
#include "support/hex_grid.h"
#include "support/test_support.h"

namespace hexquant {
namespace {

HexMesh grid_mesh(int nx, int ny, int nz) { return test::hex_grid(nx, ny, nz, /*bent=*/false); }

/// Square picture, no legend or caption, so the fitted scene fills [margin, size - margin)^2.
RenderOptions bare(int size, int margin, const char* view) {
  RenderOptions o;
  o.width = o.height = size;
  o.margin = margin;
  o.legend = o.caption = false;
  o.view = *parse_view(view);
  return o;
}

bool is_background(Rgb c) {
  return c == Rgb{255, 255, 255};
}
/// Palette::kNegative after any shading: strong red and blue, little green.
bool is_magenta(Rgb c) {
  return c.r > 90 && c.b > 90 && c.g < 40 && std::abs(int(c.r) - int(c.b)) < 40;
}
/// The high end of the scaled-Jacobian ramp (SJ near 1), shaded: blue dominates red.
bool is_good_sj(Rgb c) {
  return c.b > c.r + 30 && c.b > c.g;
}
/// The low end of the ramp: red dominates blue.
bool is_poor_sj(Rgb c) {
  return c.r > c.b + 60;
}

template <class Pred>
int count_pixels(const Image& img, Pred pred, int x0 = 0, int y0 = 0, int x1 = -1, int y1 = -1) {
  if (x1 < 0) x1 = img.width;
  if (y1 < 0) y1 = img.height;
  int n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) n += pred(img.at(x, y)) ? 1 : 0;
  return n;
}

TEST(Render, UnitCubeFromPlusZCoversTheFittedSquare) {
  const HexMesh cube = grid_mesh(1, 1, 1);
  HexSceneOptions ho;
  HexSceneStats st;
  const Scene s = hex_mesh_scene(cube, ho, &st);
  EXPECT_EQ(st.faces, 6);
  const Rendering r = render(s, bare(200, 20, "z"));
  ASSERT_EQ(r.image.width, 200);
  ASSERT_EQ(r.image.height, 200);
  // The cube's top face projects to [20, 180)^2: inside (away from the anti-aliased border) every
  // pixel is drawn, outside every pixel is background.
  for (int y = 0; y < 200; ++y) {
    for (int x = 0; x < 200; ++x) {
      const bool inside = x >= 21 && x < 179 && y >= 21 && y < 179;
      const bool outside = x < 19 || x >= 181 || y < 19 || y >= 181;
      if (inside) {
        ASSERT_FALSE(is_background(r.image.at(x, y))) << x << "," << y;
      }
      if (outside) {
        ASSERT_TRUE(is_background(r.image.at(x, y))) << x << "," << y;
      }
    }
  }
  // A perfect cube has SJ 1: the face interior shows the top of the ramp, nothing negative.
  EXPECT_TRUE(is_good_sj(r.image.at(100, 100)));
  EXPECT_EQ(count_pixels(r.image, is_magenta), 0);
}

TEST(Render, SameInputGivesTheSamePngBytes) {
  const HexMesh m = grid_mesh(3, 2, 2);
  const Scene s = hex_mesh_scene(m, {});
  RenderOptions o;
  o.width = 320;
  o.height = 240;
  const std::string a = encode_png(render(s, o).image), b = encode_png(render(s, o).image);
  EXPECT_EQ(a, b);
  auto img = decode_png(a);
  ASSERT_TRUE(img);
  EXPECT_EQ(img->width, 320);
  EXPECT_EQ(img->height, 240);
  EXPECT_EQ(img->rgb, render(s, o).image.rgb);
  EXPECT_FALSE(decode_png("not a png at all"));
  EXPECT_FALSE(decode_png(a.substr(0, a.size() / 2)));
}

TEST(Render, OneNegativeHexShowsTheNegativeColourWhereItIs) {
  // Two unit cubes side by side along x; the right one has its corner order mirrored (bottom and
  // top quads swapped), so all its corner Jacobians are negative.
  HexMesh m = grid_mesh(2, 1, 1);
  auto& h = m.hexes[1];
  std::swap_ranges(h.begin(), h.begin() + 4, h.begin() + 4);
  HexSceneStats st;
  const Scene s = hex_mesh_scene(m, {}, &st);
  EXPECT_EQ(st.negative_hexes, 1);
  EXPECT_LT(st.min_sj, 0);
  // From +z the picture is 2:1; fitted into 360 x 200 minus 20 around: left cube x in
  // [20, 180), right cube [180, 340), both y in [20, 180).
  RenderOptions o = bare(0, 20, "z");
  o.width = 360;
  o.height = 200;
  const Image img = render(s, o).image;
  const int left = count_pixels(img, is_magenta, 25, 25, 175, 175);
  const int right = count_pixels(img, is_magenta, 185, 25, 335, 175);
  EXPECT_EQ(left, 0);
  EXPECT_GT(right, 150 * 150 * 9 / 10);  // the right face, minus its outline
  EXPECT_GT(count_pixels(img, is_good_sj, 25, 25, 175, 175), 150 * 150 * 9 / 10);
  EXPECT_EQ(count_pixels(img, is_good_sj, 185, 25, 335, 175), 0);
}

TEST(Render, CutAtHalfShowsTheInteriorFaces) {
  // 2 x 2 x 2 cubes whose top layer is sheared (poor scaled Jacobian); the bottom layer stays
  // perfect. From +z the whole mesh shows the sheared layer; cut z:0.5 removes it and exposes
  // the tops of the bottom layer (interior faces, SJ 1).
  HexMesh m = grid_mesh(2, 2, 2);
  for (Vec3d& v : m.vertices)
    if (v[2] == 2) v[0] += 1.5;
  HexSceneOptions whole, cut;
  cut.cut = *parse_cut("z:0.5");
  HexSceneStats sw, sc;
  const Scene s_whole = hex_mesh_scene(m, whole, &sw), s_cut = hex_mesh_scene(m, cut, &sc);
  EXPECT_EQ(sw.cut_faces, 0);
  EXPECT_EQ(sc.kept_hexes, 4);
  EXPECT_EQ(sc.cut_faces, 4);
  const Image a = render(s_whole, bare(200, 20, "z")).image;
  const Image b = render(s_cut, bare(200, 20, "z")).image;
  const int area = 200 * 200;
  EXPECT_GT(count_pixels(a, is_poor_sj), area / 5);
  EXPECT_EQ(count_pixels(a, is_good_sj), 0);  // the perfect layer is hidden
  EXPECT_GT(count_pixels(b, is_good_sj), area / 2);
  EXPECT_EQ(count_pixels(b, is_poor_sj), 0);
  // Cutting from the other side keeps the sheared layer only.
  cut.cut = *parse_cut("-z:0.5");
  const Image c = render(hex_mesh_scene(m, cut), bare(200, 20, "z")).image;
  EXPECT_EQ(count_pixels(c, is_good_sj), 0);
}

TEST(Render, ParsesViewsAndCuts) {
  EXPECT_TRUE(parse_view("iso"));
  EXPECT_TRUE(parse_view("-x"));
  EXPECT_TRUE(parse_view("30,20"));
  EXPECT_FALSE(parse_view("diagonal"));
  EXPECT_FALSE(parse_view("10,95"));
  const View z = *parse_view("z");
  EXPECT_DOUBLE_EQ(z.direction[2], 1);
  EXPECT_DOUBLE_EQ(z.up[1], 1);
  auto c = parse_cut("-y:0.25");
  ASSERT_TRUE(c);
  EXPECT_EQ(c->axis, 1);
  EXPECT_TRUE(c->remove_below);
  EXPECT_DOUBLE_EQ(c->fraction, 0.25);
  EXPECT_EQ(parse_cut("none")->axis, -1);
  EXPECT_FALSE(parse_cut("w:0.5"));
  EXPECT_FALSE(parse_cut("x:1.5"));
  EXPECT_FALSE(parse_cut("x"));
}

TEST(Render, LinesAndDotsLandWhereProjected) {
  // A horizontal and a vertical polyline and a dot, seen from +z: a cross of the line colour.
  Scene s;
  s.vertices = {{0, 0, 0}, {10, 0, 0}, {10, 10, 0}, {0, 10, 0}, {5, 5, 0}};
  s.lines.push_back({{0, 1}, Palette::kSingular, 3});
  s.lines.push_back({{1, 2}, Palette::kSingular, 3});
  s.dots.push_back({4, Palette::kNode, 5});
  // 800 pixels high: a width-3 line is 3 pixels wide.
  const Image img = render(s, bare(800, 50, "z")).image;
  // Vertex (0, 0) -> pixel (50, 750), (10, 0) -> (750, 750), (10, 10) -> (750, 50).
  auto red = [](Rgb c) { return c.r > 150 && c.g < 90 && c.b < 90; };
  EXPECT_TRUE(red(img.at(400, 749)));
  EXPECT_TRUE(red(img.at(400, 750)));
  EXPECT_TRUE(red(img.at(749, 400)));
  EXPECT_TRUE(red(img.at(750, 400)));
  EXPECT_TRUE(is_background(img.at(400, 745)));
  EXPECT_TRUE(is_background(img.at(400, 755)));
  EXPECT_TRUE(is_background(img.at(745, 400)));
  EXPECT_TRUE(is_background(img.at(300, 500)));  // inside the corner, away from the dot
  const Rgb centre = img.at(400, 400);
  EXPECT_LT(centre.r + centre.g + centre.b, 3 * 60);  // the dark dot
}

TEST(Render, LegendAndCaptionDrawText) {
  const Scene s = hex_mesh_scene(grid_mesh(1, 1, 1), {});
  RenderOptions o;
  o.width = 400;
  o.height = 300;
  const Image with = render(s, o).image;
  o.legend = o.caption = false;
  const Image without = render(s, o).image;
  auto dark = [](Rgb c) { return c.r < 80 && c.g < 80 && c.b < 80; };
  // Caption band at the top left and the legend column at the right hold dark text pixels.
  EXPECT_GT(count_pixels(with, dark, 0, 0, 200, 30), 50);
  EXPECT_EQ(count_pixels(without, dark, 0, 0, 200, 30), 0);
  EXPECT_GT(count_pixels(with, dark, 300, 0, 400, 300), 50);
}

}  // namespace
}  // namespace hexquant
