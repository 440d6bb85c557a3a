// SPDX-License-Identifier: MIT
// `hexquant render` and `mesh --png` without a display: every --what writes a PNG of the requested
// size, the JSON report describes it, and the motorcycle complex of the L-prism shows its arcs.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <functional>
#include <sstream>

#include "render/render.h"
#include "support/test_support.h"

namespace hexquant {
namespace {

using test::run_cli;

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Image read_png(const std::string& path) {
  auto img = decode_png(slurp(path));
  EXPECT_TRUE(img) << path;
  return img ? *img : Image{};
}

/// Connected components (8-neighbourhood) of the pixels satisfying `pred`, ignoring components
/// smaller than `min_pixels` (anti-aliasing specks where two colours meet).
int components(const Image& img, const std::function<bool(Rgb)>& pred, int min_pixels) {
  std::vector<int> mark(static_cast<std::size_t>(img.width) * img.height, 0);
  int count = 0;
  std::vector<int> stack;
  for (int start = 0; start < img.width * img.height; ++start) {
    if (mark[start] || !pred(img.at(start % img.width, start / img.width))) continue;
    int size = 0;
    stack.push_back(start);
    mark[start] = 1;
    while (!stack.empty()) {
      const int p = stack.back();
      stack.pop_back();
      ++size;
      const int x = p % img.width, y = p / img.width;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int qx = x + dx, qy = y + dy;
          if (qx < 0 || qy < 0 || qx >= img.width || qy >= img.height) continue;
          const int q = qy * img.width + qx;
          if (!mark[q] && pred(img.at(qx, qy))) mark[q] = 1, stack.push_back(q);
        }
    }
    count += size >= min_pixels;
  }
  return count;
}

/// Within `tol` of a palette colour in every channel (lines are drawn unshaded).
std::function<bool(Rgb)> near(Rgb c, int tol) {
  return [c, tol](Rgb p) {
    return std::abs(p.r - c.r) <= tol && std::abs(p.g - c.g) <= tol && std::abs(p.b - c.b) <= tol;
  };
}

class RenderCli : public ::testing::Test {
 protected:
  void SetUp() override {
    // The point of the command: no display needed (children inherit the environment).
    unsetenv("DISPLAY");
    unsetenv("WAYLAND_DISPLAY");
    dir_ = test::temp_dir();
  }
  std::string path(const std::string& name) const { return dir_ + "/" + name; }
  /// The L-prism: the union of [0,2]x[0,1]x[0,1] and [0,1]x[1,2]x[0,1], walls on the unit grid.
  std::string l_prism() {
    const std::string out = path("L.hexex");
    const auto r = run_cli({"generate", "polycube", "--boxes", "0,0,0,2,1,1;0,1,0,1,2,1", "--walls",
                            "--resolution", "2", "-o", out, "-q"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return out;
  }
  std::string dir_;
};

TEST_F(RenderCli, MotorcycleComplexOfTheLPrismShowsItsArcs) {
  const std::string in = l_prism(), png = path("mc.png");
  // From +z the drawing is planar (no crossings): top and bottom arcs coincide, vertical arcs
  // shrink to their end points, so every component below is predicted from the construction.
  const auto r = run_cli({"render", in, "-o", png, "--what", "complex", "--walls-from-input",
                          "--patches", "none", "--no-legend", "--no-caption", "--view", "z",
                          "--size", "900", "900", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_EQ(j["what"], "complex");
  EXPECT_EQ(j["written"], true);
  // Walls on the unit grid of the L: the inner walls x = 1 and y = 1 each meet the boundary in
  // three non-crease arcs; every other arc lies on a crease, every corner is a singular node.
  EXPECT_EQ(j["boundary_arcs"], 6);
  EXPECT_EQ(j["regular_arcs"], 0);
  EXPECT_EQ(j["singular_nodes"], 12);
  const Image img = read_png(png);
  ASSERT_EQ(img.width, 900);
  ASSERT_EQ(img.height, 900);
  // Seen from above: the two inner walls are two blue segments from the outline to the concave
  // corner; the crease outline (red) is cut by the six corner dots into the L's six sides; the
  // twelve corners coincide in pairs (six dark dots).
  EXPECT_EQ(components(img, near(Palette::kBoundary, 60), 20), 2);
  EXPECT_EQ(components(img, near(Palette::kSingular, 60), 20), 6);
  EXPECT_EQ(components(img, near(Palette::kNode, 30), 4), 6);
  EXPECT_EQ(components(img, near(Palette::kRegular, 60), 1), 0);
}

TEST_F(RenderCli, QuantizationHighlightsZeroArcsAndLabelsLengths) {
  const std::string in = l_prism(), png = path("q.png");
  const auto r = run_cli({"render", in, "-o", png, "--what", "quantization", "--walls-from-input",
                          "--scale", "1", "--size", "800", "600", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_EQ(j["valid_quantization"], true);
  // Unit cells at scale 1: every arc has length 1, nothing is zero, one label per arc.
  EXPECT_EQ(j["zero_arcs"], 0);
  EXPECT_EQ(j["hexes"], 3);
  EXPECT_EQ(j["scene"]["labels"], j["arcs"]);
  EXPECT_GT(j["scene"]["labels_drawn"].get<int>(), 0);
  const Image img = read_png(png);
  EXPECT_EQ(img.width, 800);
  EXPECT_EQ(img.height, 600);
}

TEST_F(RenderCli, EveryWhatWritesAPictureOfTheRequestedSize) {
  const std::string in = l_prism();
  for (const char* what : {"mesh", "complex", "quantization", "igm", "tets"}) {
    const std::string png = path(std::string(what) + ".png");
    const auto r = run_cli({"render", in, "-o", png, "--what", what, "--walls-from-input", "--size",
                            "320", "200", "--json"});
    ASSERT_EQ(r.exit_code, 0) << what << ": " << r.err;
    EXPECT_EQ(r.json()["png_bytes"].get<std::size_t>(), slurp(png).size()) << what;
    const Image img = read_png(png);
    EXPECT_EQ(img.width, 320) << what;
    EXPECT_EQ(img.height, 200) << what;
    int drawn = 0;  // something beyond the background
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) drawn += !(img.at(x, y) == Rgb{255, 255, 255});
    EXPECT_GT(drawn, 320 * 200 / 20) << what;
  }
}

TEST_F(RenderCli, MeshPngAndHexMeshFilesRenderTheSamePicture) {
  const std::string in = l_prism(), mesh = path("L.mesh"), png = path("L.png");
  const auto m = run_cli({"mesh", in, "-o", mesh, "--walls-from-input", "--scale", "2", "--png",
                          png, "--png-size", "300", "200", "--json"});
  ASSERT_EQ(m.exit_code, 0) << m.err;
  EXPECT_EQ(m.json()["png"], png);
  const std::string again = path("again.png");
  const auto r = run_cli({"render", mesh, "-o", again, "--size", "300", "200", "--no-legend",
                          "--view", "z", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_EQ(j["hexes"], 24);  // 3 unit cubes at scale 2
  EXPECT_EQ(j["negative_jacobian_hexes"], 0);
  EXPECT_EQ(read_png(png).width, 300);
  // From +z the L covers three of the four quadrants of its bounding square: the empty one
  // (x > 1, y > 1, top right on screen) stays background.
  const Image img = read_png(again);
  const Rgb empty = img.at(300 / 2 + 60, 200 / 2 - 40), full = img.at(300 / 2 - 40, 200 / 2 + 40);
  EXPECT_EQ(empty, (Rgb{255, 255, 255}));
  EXPECT_NE(full, (Rgb{255, 255, 255}));
}

TEST_F(RenderCli, SingularGraphIsColouredByValence) {
  // prism-k has one interior singular edge chain of valence k along its axis: valence 5 is drawn
  // red, valence 3 blue; neither colour appears for the other prism.
  const Rgb kValence5{220, 35, 35}, kValence3{40, 90, 230};
  for (int k : {3, 5}) {
    const std::string in = path("prism" + std::to_string(k) + ".hexex"), png = path("t.png");
    ASSERT_EQ(
        run_cli({"generate", "prism-" + std::to_string(k), "--resolution", "2", "-o", in, "-q"})
            .exit_code,
        0);
    const auto r = run_cli({"render", in, "-o", png, "--what", "tets", "--no-legend",
                            "--no-caption", "--size", "600", "600", "--json"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto j = r.json();
    int interior = 0;
    for (const auto& kind : j["singular_by_kind"])
      if (!kind["boundary"].get<bool>()) {
        EXPECT_EQ(kind["quarter_turns"], k);
        interior += kind["edges"].get<int>();
      }
    EXPECT_GT(interior, 0);
    const Image img = read_png(png);
    // The axis (possibly cut where a crease in front of it crosses it) in its colour.
    const int mine = components(img, near(k == 5 ? kValence5 : kValence3, 40), 30);
    const int other = components(img, near(k == 5 ? kValence3 : kValence5, 40), 1);
    EXPECT_GE(mine, 1) << "prism-" << k;
    EXPECT_LE(mine, 3) << "prism-" << k;
    EXPECT_EQ(other, 0) << "prism-" << k;
  }
}

TEST_F(RenderCli, UsageErrorsAreOneJsonObject) {
  const std::string in = l_prism();
  for (const std::vector<std::string>& bad :
       {std::vector<std::string>{"--view", "sideways"}, {"--cut", "q:0.5"}, {"--size", "4", "4"}}) {
    std::vector<std::string> args{"render", in, "-o", path("bad.png"), "--json"};
    args.insert(args.end(), bad.begin(), bad.end());
    const auto r = run_cli(args);
    EXPECT_EQ(r.exit_code, 64) << bad[0];
    EXPECT_EQ(r.json()["ok"], false) << bad[0];
    EXPECT_TRUE(slurp(path("bad.png")).empty());
  }
}

}  // namespace
}  // namespace hexquant
