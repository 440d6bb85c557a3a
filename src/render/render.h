// SPDX-License-Identifier: MIT
// Stage (side branch, read-only on every other stage's values): pictures without a display.
// Turns a hex mesh, a motorcycle complex (with or without a quantization) or a parametrized tet
// mesh into a Scene, renders the scene with our own software rasterizer into an RGB Image and
// encodes it as PNG. No X server, no OpenGL, no threads: the same input and options give the same
// pixels and the same PNG bytes (bench/RESULTS-render.md: why not OSMesa).
//
// Requires: plain values of the other stages (HexMesh, MotorcycleComplex + the ParamMesh it lives
//   on, ParamMesh + ParamAnalysis); nothing about them is decided here.
// Produces: Scene (3D primitives + legend text), Image (RGB8), PNG bytes. Rendering is
//   orthographic: the scene's projected extent is fitted into the image minus the margin, the
//   legend column and the caption band (RenderOptions), so tests can predict pixel positions.
//
// Rasterization (canvas.cpp): vertices are snapped to 1/256 of a sample, triangles are covered by
// exact integer edge functions with the top-left rule (no sample is drawn twice by the two
// triangles of a quad), z-buffer, flat two-sided Lambert shading, quad outlines drawn inside each
// face from the sample's distance to the face boundary, polylines and dots with analytic coverage,
// translucent faces sorted back to front, all on a supersampled grid that is box-filtered down.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"
#include "core/rational.h"
#include "mc/mc.h"
#include "mesh/hex_mesh.h"
#include "param/param.h"

namespace hexquant {

// ---------------------------------------------------------------------------------------------
// Images

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Rgb&) const = default;
};

/// RGB8, row-major from the top-left pixel.
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // 3 bytes per pixel
  Rgb at(int x, int y) const {
    const std::size_t i = 3 * (static_cast<std::size_t>(y) * width + x);
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
};

/// PNG bytes (8-bit RGB, no time stamp or other metadata: deterministic).
std::string encode_png(const Image& image);
/// Decodes any 8-bit or 16-bit PNG libpng reads into RGB8 (alpha dropped); MalformedInput if the
/// bytes are not a PNG.
Result<Image> decode_png(std::string_view bytes);

// ---------------------------------------------------------------------------------------------
// Scenes

/// A planar (triangle) or quad face; quads are split along the 0-2 diagonal for filling, their
/// outline follows the four sides only.
struct SceneFace {
  std::array<int, 4> v{-1, -1, -1, -1};  // indices into Scene::vertices
  int n = 3;                             // 3 or 4
  Rgb colour;
  float opacity = 1;     // < 1: translucent (drawn after the opaque primitives, back to front)
  bool outline = false;  // draw the sides (faded on faces smaller than a few pixels)
  /// Triangles only: index into Scene::grid; the integer iso-lines of the three parameters,
  /// interpolated linearly over the triangle, are drawn on it (u red, v green, w blue).
  int grid = -1;
};
/// A polyline through Scene::vertices; width in pixels of an 800-pixel-high image (scaled with
/// the image). Lines lying on faces win the depth test against them (a small depth bias).
struct ScenePolyline {
  std::vector<int> v;
  Rgb colour;
  float width = 2;
};
struct SceneDot {
  int v = -1;
  Rgb colour;
  float radius = 4;  // pixels of an 800-pixel-high image; drawn with a thin dark rim
};
/// Text drawn at the projection of `at` (over everything, if it does not overlap a label drawn
/// before it).
struct SceneLabel {
  Vec3d at;
  std::string text;
  Rgb colour;
};
struct LegendEntry {
  Rgb colour;
  std::string text;
};
/// A vertical colour ramp in the legend: stops (value, colour) interpolated linearly, with
/// tick marks (value, text) beside it.
struct ColourBar {
  std::string title;
  std::vector<std::pair<double, Rgb>> stops;  // increasing values
  std::vector<std::pair<double, std::string>> marks;
};

struct Scene {
  std::vector<Vec3d> vertices;
  std::vector<SceneFace> faces;
  std::vector<ScenePolyline> lines;
  std::vector<SceneDot> dots;
  std::vector<SceneLabel> labels;
  std::vector<std::array<Vec3d, 3>> grid;  // parameters at the corners of grid triangles
  std::vector<std::string> caption;        // lines at the top left
  std::optional<ColourBar> colour_bar;
  std::vector<LegendEntry> legend;  // swatches below the colour bar
};

// ---------------------------------------------------------------------------------------------
// Rendering

/// Direction from the scene towards the (orthographic) camera, and the screen's up direction.
struct View {
  std::string name;
  Vec3d direction;  // unit
  Vec3d up;         // unit, perpendicular to direction
};
/// "iso" (from +x+y+z, z up), "-iso" (from -x-y-z), "x", "-x", "y", "-y" (z up), "z", "-z"
/// (y up), or "AZ,EL": azimuth from +x towards +y and elevation towards +z, in degrees.
/// Usage error otherwise.
Result<View> parse_view(std::string_view text);

/// Orthographic camera: pixel x = cx + scale * (p . right), pixel y = cy - scale * (p . up),
/// depth = -(p . direction) (smaller is closer). Pixel (i, j) covers [i, i+1) x [j, j+1).
struct Camera {
  Vec3d right, up, direction;
  double scale = 1, cx = 0, cy = 0;
  Vec3d project(const Vec3d& p) const;  // (pixel x, pixel y, depth)
};

enum class LabelPolicy { Auto, On, Off };

struct RenderOptions {
  int width = 1600, height = 1200;
  View view;            // default: parse_view("iso")
  int supersample = 2;  // samples per pixel along each axis (1..4)
  int margin = -1;      // pixels around the fitted scene; -1: 4% of the smaller side
  bool legend = true;   // colour bar + entries in a column at the right
  bool caption = true;  // caption lines at the top left
  LabelPolicy labels = LabelPolicy::Auto;  // Auto: draw labels if there are at most 400
  Rgb background{255, 255, 255};
  RenderOptions();
};

struct Rendering {
  Image image;
  Camera camera;
  int labels_drawn = 0, labels_skipped = 0;  // skipped: overlapping or outside the image
};

/// Renders the scene. An empty scene gives the background (and the caption).
Rendering render(const Scene& scene, const RenderOptions& options);

// ---------------------------------------------------------------------------------------------
// Scene builders

/// Cut-away: removes the cells (hexes or tets) whose centroid lies on the far side of the plane
/// at `fraction` of the bounding box along `axis`: above it (coordinate > plane) by default, below
/// it with `remove_below` ("-x:0.3").
struct CutPlane {
  int axis = -1;  // -1: no cut
  double fraction = 0.5;
  bool remove_below = false;
};
/// "x:0.5", "-z:0.25", "none"; Usage error otherwise (fraction in [0, 1]).
Result<CutPlane> parse_cut(std::string_view text);

/// The colours every picture shares (legends name them).
struct Palette {
  static constexpr Rgb kNegative{230, 0, 230};  // hexes with SJ < 0, inverted tets
  static constexpr Rgb kSingular{215, 35, 35};  // singular arcs
  static constexpr Rgb kBoundary{35, 85, 200};  // non-singular boundary arcs
  static constexpr Rgb kRegular{30, 160, 75};   // interior non-singular arcs
  static constexpr Rgb kZero{255, 140, 0};      // zero arcs and patches of a quantization
  static constexpr Rgb kNode{20, 20, 20};       // singular nodes
};
/// The scaled-Jacobian ramp over [0, 1] (red - orange - yellow - green - light blue).
Rgb sj_colour(double sj);

enum class HexColouring { ScaledJacobian, Block, None };
struct HexSceneOptions {
  HexColouring colouring = HexColouring::ScaledJacobian;
  std::vector<int> block;  // per hex (Block colouring; e.g. MEDIT references), else ignored
  CutPlane cut;
  std::string title;  // first caption line
};
struct HexSceneStats {
  int hexes = 0, kept_hexes = 0;
  int faces = 0;      // quads drawn
  int cut_faces = 0;  // of which interior quads exposed by the cut
  int negative_hexes = 0;
  double min_sj = 0, mean_sj = 0;
};
/// Boundary quads of the hexes the cut keeps (a quad of exactly one kept hex), flat-shaded with
/// outlines, coloured by the hex's 8-corner scaled Jacobian (extract/extract.h), its block id or
/// grey; legend: the ramp with min/mean marks and the number of negative hexes.
Scene hex_mesh_scene(const HexMesh& mesh, const HexSceneOptions& options,
                     HexSceneStats* stats = nullptr);

enum class PatchStyle { Translucent, None };
struct ComplexSceneOptions {
  PatchStyle patches = PatchStyle::Translucent;
  /// A quantization (one length per arc): zero arcs and zero-area patches in Palette::kZero and
  /// every arc labelled with its length.
  const std::vector<std::int64_t>* lengths = nullptr;
  std::string title;
};
struct ComplexSceneStats {
  int arcs = 0, singular_arcs = 0, boundary_arcs = 0, regular_arcs = 0;
  int singular_nodes = 0, patches = 0, zero_arcs = 0, zero_patches = 0, labels = 0;
};
/// Arcs as polylines coloured by kind (as write_mc_vtk: singular, boundary, regular), singular
/// nodes as dots, patches as translucent triangles (boundary patches lighter).
Scene complex_scene(const MotorcycleComplex& mc, const ParamMesh& mesh,
                    const ComplexSceneOptions& options, ComplexSceneStats* stats = nullptr);

struct TetSceneOptions {
  /// Integer-grid view: opaque boundary with the integer iso-lines of grid_scale * (u, v, w)
  /// drawn on it (u red, v green, w blue). Otherwise the boundary is translucent so that the
  /// interior singular graph shows.
  bool grid = false;
  double grid_scale = 1;
  CutPlane cut;
  std::string title;
};
struct TetSceneStats {
  int tets = 0, kept_tets = 0, faces = 0, inverted_tets = 0, grid_faces = 0;
  int singular_edges = 0;  // drawn (interior and boundary)
  /// (boundary?, quarter turns) -> singular edges, as drawn.
  std::vector<std::array<int, 3>> singular_by_kind;  // {boundary, quarter_turns, count}
};
/// Boundary of the kept tets; singular edges as polylines coloured by valence (interior: 3 blue,
/// 5 red, other purple; boundary: convex creases dark grey, concave orange, other purple),
/// singular nodes as dots, parametrically inverted tets' faces in Palette::kNegative.
Scene tet_scene(const ParamMesh& pm, const ParamAnalysis& pa, const TetSceneOptions& options,
                TetSceneStats* stats = nullptr);

}  // namespace hexquant
