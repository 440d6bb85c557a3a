// SPDX-License-Identifier: MIT
// render(): fit the camera, project, rasterize band by band, box-filter, draw the overlays.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "render/canvas.h"
#include "render/render.h"

namespace hexquant {
namespace {

using render_detail::Canvas;
using render_detail::ScreenPoint;
using Colour = std::array<float, 3>;

constexpr int kBandSamples = 240;  // sample rows per band (a multiple of every supersample factor)

Colour to_float(Rgb c) {
  return {float(c.r), float(c.g), float(c.b)};
}

/// Vertices some primitive uses (the camera is fitted to them only).
std::vector<char> used_vertices(const Scene& s) {
  std::vector<char> used(s.vertices.size(), 0);
  for (const SceneFace& f : s.faces)
    for (int k = 0; k < f.n; ++k) used[f.v[k]] = 1;
  for (const ScenePolyline& l : s.lines)
    for (int v : l.v) used[v] = 1;
  for (const SceneDot& d : s.dots) used[d.v] = 1;
  return used;
}

/// Orthographic fit of the used vertices (and label anchors) into the free region.
Camera fit_camera(const Scene& s, const View& view, int x0, int y0, int w, int h) {
  Camera cam;
  cam.direction = view.direction;
  cam.up = view.up;
  cam.right = cross(view.up, view.direction);
  double lo[2] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  double hi[2] = {-lo[0], -lo[1]};
  auto extend = [&](const Vec3d& p) {
    const double q[2] = {dot(p, cam.right), dot(p, cam.up)};
    for (int k = 0; k < 2; ++k) lo[k] = std::min(lo[k], q[k]), hi[k] = std::max(hi[k], q[k]);
  };
  const std::vector<char> used = used_vertices(s);
  for (std::size_t v = 0; v < s.vertices.size(); ++v)
    if (used[v]) extend(s.vertices[v]);
  for (const SceneLabel& l : s.labels) extend(l.at);
  if (!(lo[0] <= hi[0])) lo[0] = hi[0] = lo[1] = hi[1] = 0;
  const double ex = hi[0] - lo[0], ey = hi[1] - lo[1];
  double scale = 1;
  if (ex > 0 && ey > 0)
    scale = std::min(w / ex, h / ey);
  else if (ex > 0)
    scale = w / ex;
  else if (ey > 0)
    scale = h / ey;
  cam.scale = scale;
  cam.cx = x0 + 0.5 * w - scale * 0.5 * (lo[0] + hi[0]);
  cam.cy = y0 + 0.5 * h + scale * 0.5 * (lo[1] + hi[1]);
  return cam;
}

/// Everything the bands need, computed once.
struct Prepared {
  std::vector<ScreenPoint> p;  // per vertex, in samples
  std::vector<Canvas::FaceStyle> style;
  std::vector<std::array<double, 2>> face_rows;  // sample row range per face
  std::vector<int> opaque, translucent;          // face order
  double unit = 1;                               // samples per "pixel of an 800-pixel image"
  double bias = 0;
};

Canvas::FaceStyle face_style(const Scene& s, const SceneFace& f, const Prepared& pr,
                             const Vec3d& light, int factor) {
  Canvas::FaceStyle st;
  const Vec3d& a = s.vertices[f.v[0]];
  Vec3d n = f.n == 4 ? cross(s.vertices[f.v[2]] - a, s.vertices[f.v[3]] - s.vertices[f.v[1]])
                     : cross(s.vertices[f.v[1]] - a, s.vertices[f.v[2]] - a);
  const double len = std::sqrt(dot(n, n));
  const double lambert = len > 0 ? std::abs(dot(n, light)) / len : 0;
  // Two-sided Lambert with ambient; translucent faces are shaded less (they are tints).
  const double k = f.opacity < 1 ? 0.75 + 0.25 * lambert : 0.3 + 0.7 * lambert;
  const Colour c = to_float(f.colour);
  for (int i = 0; i < 3; ++i) st.colour[i] = static_cast<float>(std::min(255.0, c[i] * k));
  st.opacity = f.opacity;
  if (f.outline) {
    double area2 = 0;  // twice the projected area, in samples
    for (int i = 0; i < f.n; ++i) {
      const ScreenPoint &p = pr.p[f.v[i]], &q = pr.p[f.v[(i + 1) % f.n]];
      st.sides[i] = {p.x, p.y, q.x, q.y};
      area2 += p.x * q.y - q.x * p.y;
    }
    st.n_sides = f.n;
    // Fade the outline on faces only a few pixels across, so fine meshes do not turn dark.
    const double side_px = std::sqrt(std::abs(area2) / 2) / factor;
    st.outline_strength = static_cast<float>(0.85 * std::clamp((side_px - 2) / 6, 0.0, 1.0));
    st.outline_half_width = static_cast<float>(std::max(0.0, 0.5 * pr.unit - 0.5));
    for (int i = 0; i < 3; ++i) st.outline_colour[i] = 0.3f * st.colour[i];
  }
  if (f.grid >= 0 && f.n == 3) {
    const ScreenPoint &p0 = pr.p[f.v[0]], &p1 = pr.p[f.v[1]], &p2 = pr.p[f.v[2]];
    const double ux = p1.x - p0.x, uy = p1.y - p0.y, vx = p2.x - p0.x, vy = p2.y - p0.y;
    const double det = ux * vy - uy * vx;
    const auto& g = s.grid[f.grid];
    for (int axis = 0; axis < 3 && det != 0; ++axis) {
      const double du = g[1][axis] - g[0][axis], dv = g[2][axis] - g[0][axis];
      const double ga = (du * vy - uy * dv) / det, gb = (ux * dv - du * vx) / det;
      const double norm = std::sqrt(ga * ga + gb * gb);
      // A parameter constant on the face (a face on a grid plane) draws no line across it.
      if (!(norm > 1e-9)) continue;
      st.grid[st.n_grid++] = {ga, gb, g[0][axis] - ga * p0.x - gb * p0.y, norm};
    }
    st.grid_half_width = static_cast<float>(std::max(0.0, 0.45 * pr.unit - 0.5));
  }
  return st;
}

Prepared prepare(const Scene& s, const Camera& cam, const RenderOptions& o, int factor) {
  Prepared pr;
  pr.unit = std::max(0.5, o.height / 800.0) * factor;
  pr.p.resize(s.vertices.size());
  double zlo = std::numeric_limits<double>::infinity(), zhi = -zlo;
  for (std::size_t v = 0; v < s.vertices.size(); ++v) {
    const Vec3d q = cam.project(s.vertices[v]);
    pr.p[v] = {factor * q[0], factor * q[1], q[2]};
    zlo = std::min(zlo, q[2]), zhi = std::max(zhi, q[2]);
  }
  // Lines and dots on a face must win against it although both interpolate the same depth at
  // slightly different points: a bias of 0.5% of the scene's depth range.
  pr.bias = zhi > zlo ? 0.005 * (zhi - zlo) : 1e-9;
  const Vec3d light = [&] {
    Vec3d l = (-0.35) * cam.right + 0.55 * cam.up + 0.76 * cam.direction;
    return (1 / std::sqrt(dot(l, l))) * l;
  }();
  pr.style.reserve(s.faces.size());
  pr.face_rows.resize(s.faces.size());
  std::vector<double> far(s.faces.size());
  for (std::size_t i = 0; i < s.faces.size(); ++i) {
    const SceneFace& f = s.faces[i];
    pr.style.push_back(face_style(s, f, pr, light, factor));
    double lo = std::numeric_limits<double>::infinity(), hi = -lo, z = -lo;
    for (int k = 0; k < f.n; ++k) {
      const ScreenPoint& q = pr.p[f.v[k]];
      lo = std::min(lo, q.y), hi = std::max(hi, q.y), z = std::max(z, q.z);
    }
    pr.face_rows[i] = {lo - 2, hi + 2};
    far[i] = z;
    (f.opacity < 1 ? pr.translucent : pr.opaque).push_back(static_cast<int>(i));
  }
  // Back to front by the farthest corner; ties by index (deterministic).
  std::sort(pr.translucent.begin(), pr.translucent.end(),
            [&](int a, int b) { return far[a] != far[b] ? far[a] > far[b] : a < b; });
  return pr;
}

void draw_face(Canvas& c, const Scene& s, const Prepared& pr, int i) {
  const double band_lo = c.y_offset(), band_hi = c.y_offset() + c.rows();
  if (pr.face_rows[i][1] < band_lo || pr.face_rows[i][0] > band_hi) return;
  const SceneFace& f = s.faces[i];
  const auto& p = pr.p;
  c.fill_triangle(p[f.v[0]], p[f.v[1]], p[f.v[2]], pr.style[i]);
  if (f.n == 4) c.fill_triangle(p[f.v[0]], p[f.v[2]], p[f.v[3]], pr.style[i]);
}

void draw_band(Canvas& c, const Scene& s, const Prepared& pr) {
  c.set_depth_bias(pr.bias);
  for (int i : pr.opaque) draw_face(c, s, pr, i);
  const double band_lo = c.y_offset(), band_hi = c.y_offset() + c.rows();
  for (const ScenePolyline& l : s.lines) {
    const double hw = std::max(0.0, 0.5 * l.width * pr.unit - 0.5);
    const Colour col = to_float(l.colour);
    for (std::size_t k = 0; k + 1 < l.v.size(); ++k) {
      const ScreenPoint &a = pr.p[l.v[k]], &b = pr.p[l.v[k + 1]];
      if (std::max(a.y, b.y) + hw + 2 < band_lo || std::min(a.y, b.y) - hw - 2 > band_hi) continue;
      c.draw_segment(a, b, hw, col);
    }
  }
  for (const SceneDot& d : s.dots) {
    const ScreenPoint& p = pr.p[d.v];
    const double r = d.radius * pr.unit;
    if (p.y + r + 2 < band_lo || p.y - r - 2 > band_hi) continue;
    c.draw_dot(p, r, std::max(1.0, 0.3 * r), to_float(d.colour), {255, 255, 255});
  }
  for (int i : pr.translucent) draw_face(c, s, pr, i);
}

}  // namespace

Rendering render(const Scene& scene, const RenderOptions& o) {
  using namespace render_detail;
  Rendering out;
  const int factor = std::clamp(o.supersample, 1, 4);
  const int W = std::max(1, o.width), H = std::max(1, o.height);
  Image& img = out.image;
  img.width = W;
  img.height = H;
  img.rgb.resize(3 * static_cast<std::size_t>(W) * H);
  for (std::size_t i = 0; i < img.rgb.size(); i += 3)
    img.rgb[i] = o.background.r, img.rgb[i + 1] = o.background.g, img.rgb[i + 2] = o.background.b;

  const int ts = text_scale(img);
  const int margin =
      o.margin >= 0 ? o.margin : static_cast<int>(std::lround(0.04 * std::min(W, H)));
  const int legend_w = o.legend ? legend_width(scene, ts) : 0;
  const int caption_h = o.caption ? caption_height(scene, ts) : 0;
  const int free_w = std::max(1, W - 2 * margin - legend_w);
  const int free_h = std::max(1, H - 2 * margin - caption_h);
  out.camera = fit_camera(scene, o.view, margin, margin + caption_h, free_w, free_h);

  const Prepared pr = prepare(scene, out.camera, o, factor);
  const int rows = H * factor;
  for (int y0 = 0; y0 < rows; y0 += kBandSamples) {
    Canvas band(W * factor, std::min(kBandSamples, rows - y0), y0, o.background);
    draw_band(band, scene, pr);
    band.downsample_into(img, factor);
  }

  const bool labels =
      o.labels == LabelPolicy::On || (o.labels == LabelPolicy::Auto && scene.labels.size() <= 400);
  if (labels) out.labels_drawn = draw_labels(img, scene, out.camera, ts);
  out.labels_skipped = static_cast<int>(scene.labels.size()) - out.labels_drawn;
  if (o.caption) draw_caption(img, scene, margin, ts);
  if (o.legend) draw_legend(img, scene, margin, margin + caption_h, ts);
  return out;
}

}  // namespace hexquant
