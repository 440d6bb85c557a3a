// SPDX-License-Identifier: MIT
// box, prism-k, ring; option parsing and validation; the generate() entry point.
#include <charconv>
#include <cmath>
#include <numbers>

#include "generate/builder.h"

namespace hexquant {
namespace gen {
namespace {

// Cells along an axis of extent L: max(1, ceil(L * resolution)).
long cells_along(const Rational& extent, int resolution) {
  const Rational x = extent * resolution;
  mpz_class c;
  mpz_cdiv_q(c.get_mpz_t(), x.get_num_mpz_t(), x.get_den_mpz_t());
  return std::max(1L, c.get_si());
}

bool never_wall(const Vec3Q&, const Vec3Q&, const Vec3Q&) { return false; }

}  // namespace

Result<GeneratedShape> make_box(const GenerateOptions& o) {
  long n[3];
  Vec3Q h;
  for (int a = 0; a < 3; ++a) {
    n[a] = cells_along(o.extents[a], o.resolution);
    h[a] = o.extents[a] / n[a];
  }
  MeshBuilder b;
  auto id = [&](long i, long j, long k) {
    return static_cast<int>(i + (n[0] + 1) * (j + (n[1] + 1) * k));
  };
  for (long k = 0; k <= n[2]; ++k)
    for (long j = 0; j <= n[1]; ++j)
      for (long i = 0; i <= n[0]; ++i) {
        // Position = parameter, rounded to doubles.
        b.add_vertex(to_double(Vec3Q(h[0] * i, h[1] * j, h[2] * k)));
      }
  for (long k = 0; k < n[2]; ++k)
    for (long j = 0; j < n[1]; ++j)
      for (long i = 0; i < n[0]; ++i) {
        std::array<int, 8> v;
        for (int c = 0; c < 8; ++c) v[c] = id(i + (c & 1), j + ((c >> 1) & 1), k + (c >> 2));
        b.add_cell(v, cell_params(Vec3Q(h[0] * i, h[1] * j, h[2] * k), h));
      }
  ExpectedStructure e;
  e.boundary_singular_edges_by_quarter_turns[1] = static_cast<int>(4 * (n[0] + n[1] + n[2]));
  e.singular_nodes = 8;
  e.singular_links = 12;
  e.mc_blocks = 1;
  e.mc_patches = 6;
  e.mc_arcs = 12;
  e.mc_nodes = 8;
  e.wall_faces = static_cast<int>(4 * (n[0] * n[1] + n[1] * n[2] + n[2] * n[0]));
  e.boundary_regions = 6;
  e.parametric_volume_exact = o.extents[0] * o.extents[1] * o.extents[2];
  return finish(std::move(b), std::move(e), "box", {o, never_wall});
}

// Sector i is the kite (centre, P_i, M_i, P_{i+1}) with right angles at the rays' ends, mapped
// bilinearly from [0,1]^2 (centre -> (0,0), P_i -> (1,0), M_i -> (1,1), P_{i+1} -> (0,1)), times
// [0,1] in w = z. The chart of sector i+1 is that of sector i turned by -90 degrees about w, so
// the holonomy around the axis is k quarter turns.
Result<GeneratedShape> make_prism(const GenerateOptions& o) {
  const int k = o.prism_valence, n = o.resolution;
  const double pi = std::numbers::pi;
  const double outer = 1.0 / std::cos(pi / k);
  auto ray = [&](int j) { return Vec3d(std::cos(2 * pi * j / k), std::sin(2 * pi * j / k), 0.0); };
  auto mid = [&](int i) {
    return Vec3d(outer * std::cos(2 * pi * (i + 0.5) / k), outer * std::sin(2 * pi * (i + 0.5) / k),
                 0.0);
  };
  MeshBuilder b;
  std::vector<int> centre(n + 1, -1);
  std::vector<int> on_ray(static_cast<std::size_t>(k) * n * (n + 1), -1);      // [ray][a-1][c]
  std::vector<int> inside(static_cast<std::size_t>(k) * n * n * (n + 1), -1);  // [i][a-1][b-1][c]
  // Vertex of sector i at grid point (a, b, c); rays and the axis are shared between sectors.
  auto vertex = [&](int i, int a, int bb, int c) {
    const double s = static_cast<double>(a) / n, t = static_cast<double>(bb) / n;
    const double z = static_cast<double>(c) / n;
    int* slot;
    Vec3d p;
    if (a == 0 && bb == 0) {
      slot = &centre[c];
      p = Vec3d(0, 0, z);
    } else if (bb == 0 || a == 0) {
      const int j = bb == 0 ? i : (i + 1) % k;
      const int r = bb == 0 ? a : bb;
      slot = &on_ray[(static_cast<std::size_t>(j) * n + (r - 1)) * (n + 1) + c];
      p = (static_cast<double>(r) / n) * ray(j);
      p[2] = z;
    } else {
      slot = &inside[((static_cast<std::size_t>(i) * n + (a - 1)) * n + (bb - 1)) * (n + 1) + c];
      p = (s * (1 - t)) * ray(i) + (s * t) * mid(i) + ((1 - s) * t) * ray(i + 1);
      p[2] = z;
    }
    if (*slot < 0) *slot = b.add_vertex(p);
    return *slot;
  };
  const Vec3Q size(frac(1, n), frac(1, n), frac(1, n));
  for (int i = 0; i < k; ++i)
    for (int c = 0; c < n; ++c)
      for (int bb = 0; bb < n; ++bb)
        for (int a = 0; a < n; ++a) {
          std::array<int, 8> v;
          for (int q = 0; q < 8; ++q) v[q] = vertex(i, a + (q & 1), bb + ((q >> 1) & 1), c + (q >> 2));
          b.add_cell(v, cell_params(Vec3Q(frac(a, n), frac(bb, n), frac(c, n)), size));
        }
  ExpectedStructure e;
  e.interior_singular_edges_by_quarter_turns[k] = n;
  // Convex: k vertical edges at the outer midpoints, 2k outer edges on the top and on the bottom.
  e.boundary_singular_edges_by_quarter_turns[1] = 5 * k * n;
  e.singular_nodes = 2 * (k + 1);  // axis ends + outer midpoints, top and bottom
  e.singular_links = 3 * k + 1;
  e.mc_blocks = k;
  e.mc_patches = 5 * k;     // k half-planes + per block top, bottom and two outer sides
  e.mc_arcs = 8 * k + 1;    // axis, rays (top, bottom), verticals at ray ends and midpoints,
                            // outer edges (top, bottom)
  e.mc_nodes = 4 * k + 2;   // axis ends, ray ends and midpoints (top, bottom)
  e.wall_faces = 10 * k * n * n;  // boundary 8kn^2 + half-planes 2kn^2
  e.boundary_regions = k + 2;     // top, bottom, and k sides (each two patches across a ray end)
  e.parametric_volume_exact = k;
  // Walls: the half-planes from the axis, u = 0 (ray i+1) and v = 0 (ray i) of each sector.
  auto is_wall = [](const Vec3Q& p0, const Vec3Q& p1, const Vec3Q& p2) {
    for (int a = 0; a < 2; ++a)
      if (sgn(p0[a]) == 0 && sgn(p1[a]) == 0 && sgn(p2[a]) == 0) return true;
    return false;
  };
  return finish(std::move(b), std::move(e), "prism-" + std::to_string(k), {o, is_wall});
}

// Prism i of the ring spans angles -2 pi i / N .. -2 pi (i + 1) / N (clockwise, so that u around,
// v radially outwards, w up is positively oriented) between radii 1 and 2 and heights 0 and 1,
// mapped from [i, i+1] x [0,1]^2; the last layer of cells reaches u = N, where the vertices of
// prism 0 (u = 0) are reused: the transition there is u -> u - N.
Result<GeneratedShape> make_ring(const GenerateOptions& o) {
  const int segments = o.ring_segments, n = o.resolution;
  const long around = static_cast<long>(segments) * n;
  const double pi = std::numbers::pi;
  auto corner = [&](int i, double r) {
    const double th = -2 * pi * i / segments;
    return Vec3d(r * std::cos(th), r * std::sin(th), 0.0);
  };
  MeshBuilder b;
  for (int c = 0; c <= n; ++c)
    for (int bb = 0; bb <= n; ++bb)
      for (long g = 0; g < around; ++g) {
        const int i = static_cast<int>(g / n);
        const double s = static_cast<double>(g % n) / n, t = static_cast<double>(bb) / n;
        Vec3d p = ((1 - s) * (1 - t)) * corner(i, 1) + (s * (1 - t)) * corner(i + 1, 1) +
                  ((1 - s) * t) * corner(i, 2) + (s * t) * corner(i + 1, 2);
        p[2] = static_cast<double>(c) / n;
        b.add_vertex(p);
      }
  auto id = [&](long g, int bb, int c) {
    return static_cast<int>(g % around + around * (bb + static_cast<long>(n + 1) * c));
  };
  const Vec3Q size(frac(1, n), frac(1, n), frac(1, n));
  for (int c = 0; c < n; ++c)
    for (int bb = 0; bb < n; ++bb)
      for (long g = 0; g < around; ++g) {
        std::array<int, 8> v;
        for (int q = 0; q < 8; ++q) v[q] = id(g + (q & 1), bb + ((q >> 1) & 1), c + (q >> 2));
        b.add_cell(v, cell_params(Vec3Q(frac(g, n), frac(bb, n), frac(c, n)), size));
      }
  ExpectedStructure e;
  e.boundary_singular_edges_by_quarter_turns[1] = static_cast<int>(4 * around);
  e.singular_nodes = 0;
  e.singular_links = 4;  // four cycles: inner/outer x bottom/top
  e.wall_faces = static_cast<int>(8 * around * n);  // boundary faces
  e.boundary_regions = 4;
  e.parametric_volume_exact = segments;
  auto out = finish(std::move(b), std::move(e), "ring", {o, never_wall});
  // One toroidal block: the motorcycle complex counts do not apply.
  if (out) out->expected.mc_blocks = out->expected.mc_patches = out->expected.mc_arcs =
      out->expected.mc_nodes = -1;
  return out;
}

}  // namespace gen

int ExpectedStructure::singular_edges() const {
  int s = 0;
  for (auto [q, c] : interior_singular_edges_by_quarter_turns) s += c;
  for (auto [q, c] : boundary_singular_edges_by_quarter_turns) s += c;
  return s;
}

Result<ShapeKind> parse_shape(std::string_view name, int& prism_valence) {
  if (name == "box") return ShapeKind::Box;
  if (name == "polycube") return ShapeKind::Polycube;
  if (name == "ring") return ShapeKind::Ring;
  if (name.substr(0, 6) == "prism-") {
    const std::string_view k = name.substr(6);
    int v = 0;
    const auto [p, ec] = std::from_chars(k.data(), k.data() + k.size(), v);
    if (ec == std::errc() && p == k.data() + k.size() && v >= 3 && v <= 8 && v != 4) {
      prism_valence = v;
      return ShapeKind::Prism;
    }
  }
  return make_error(ErrorCode::Usage, "unknown shape '" + std::string(name) +
                                          "' (expected box, polycube, prism-K with K in "
                                          "{3,5,6,7,8}, or ring)");
}

Result<std::vector<IntBox>> parse_boxes(std::string_view text) {
  std::vector<IntBox> boxes;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find(';', start), text.size());
    const std::string_view entry = text.substr(start, end - start);
    start = end + 1;
    if (entry.find_first_not_of(" \t") == std::string_view::npos) {
      if (end >= text.size()) break;
      continue;
    }
    std::array<int, 6> v{};
    std::size_t pos = 0;
    int count = 0;
    bool good = true;
    while (good && pos <= entry.size() && count < 7) {
      const std::size_t comma = std::min(entry.find(',', pos), entry.size());
      std::string_view tok = entry.substr(pos, comma - pos);
      while (!tok.empty() && (tok.front() == ' ' || tok.front() == '\t')) tok.remove_prefix(1);
      while (!tok.empty() && (tok.back() == ' ' || tok.back() == '\t')) tok.remove_suffix(1);
      int x = 0;
      const auto [p, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), x);
      good = !tok.empty() && ec == std::errc() && p == tok.data() + tok.size();
      if (good && count < 6) v[count] = x;
      ++count;
      pos = comma + 1;
      if (comma >= entry.size()) break;
    }
    const std::string quoted = "'" + std::string(entry) + "'";
    if (!good || count != 6) {
      return make_error(ErrorCode::Usage, "--boxes: entry " + quoted +
                                              " is not six integers x0,y0,z0,x1,y1,z1");
    }
    IntBox b;
    for (int a = 0; a < 3; ++a) {
      b.lo[a] = v[a];
      b.hi[a] = v[a + 3];
      if (b.lo[a] >= b.hi[a])
        return make_error(ErrorCode::Usage, "--boxes: entry " + quoted + " is empty (needs x0 < x1, "
                                                                         "y0 < y1, z0 < z1)");
      if (std::abs(b.lo[a]) > 1000 || std::abs(b.hi[a]) > 1000)
        return make_error(ErrorCode::Usage, "--boxes: entry " + quoted +
                                                " has a coordinate outside [-1000, 1000]");
    }
    boxes.push_back(b);
  }
  if (boxes.empty()) return make_error(ErrorCode::Usage, "--boxes: no box given");
  return boxes;
}

std::string format_boxes(const std::vector<IntBox>& boxes) {
  std::string s;
  for (const IntBox& b : boxes) {
    if (!s.empty()) s += ';';
    for (int a = 0; a < 6; ++a) {
      if (a) s += ',';
      s += std::to_string(a < 3 ? b.lo[a] : b.hi[a - 3]);
    }
  }
  return s;
}

namespace {
constexpr double kMaxTets = 2.0e7;
}

Result<bool> validate(const GenerateOptions& o) {
  auto usage = [](const std::string& m) -> Result<bool> { return make_error(ErrorCode::Usage, m); };
  if (o.resolution < 1 || o.resolution > 1000) return usage("--resolution must be in [1, 1000]");
  if (!(o.jitter >= 0 && o.jitter <= 0.5)) return usage("--jitter must be in [0, 0.5]");
  const double r3 = std::pow(static_cast<double>(o.resolution), 3);
  double tets = 0;
  switch (o.shape) {
    case ShapeKind::Box: {
      tets = 6;
      for (int a = 0; a < 3; ++a) {
        if (sgn(o.extents[a]) <= 0) return usage("--extents must be positive");
        if (o.extents[a] > 1e6) return usage("--extents must be at most 1e6");
        tets *= std::max(1.0, std::ceil(o.extents[a].get_d() * o.resolution));
      }
      break;
    }
    case ShapeKind::Polycube: {
      if (o.boxes.empty() == (o.random_boxes == 0))
        return usage("polycube needs exactly one of --boxes and --random");
      if (o.random_boxes < 0 || o.random_boxes > 60) return usage("--random must be in [1, 60]");
      double cells = 0;
      for (const IntBox& b : o.boxes) {
        double c = 1;
        for (int a = 0; a < 3; ++a) {
          if (b.lo[a] >= b.hi[a]) return usage("polycube: a box is empty");
          c *= b.hi[a] - b.lo[a];
        }
        cells += c;
      }
      if (o.random_boxes > 0) cells = std::pow(4.0 + o.random_boxes / 3, 3);
      tets = 6 * cells * r3;
      break;
    }
    case ShapeKind::Prism:
      if (o.prism_valence < 3 || o.prism_valence > 8 || o.prism_valence == 4)
        return usage("prism valence must be 3, 5, 6, 7 or 8");
      tets = 6.0 * o.prism_valence * r3;
      break;
    case ShapeKind::Ring:
      if (o.ring_segments < 3 || o.ring_segments > 10000)
        return usage("--segments must be in [3, 10000]");
      tets = 6.0 * o.ring_segments * r3;
      break;
  }
  if (tets > kMaxTets) {
    return usage("the shape would have about " + std::to_string(static_cast<long long>(tets)) +
                 " tets (limit 2e7): lower --resolution");
  }
  return true;
}

Result<GeneratedShape> generate(const GenerateOptions& o) {
  auto valid = validate(o);
  if (!valid) return valid.error();
  Stopwatch sw;
  Result<GeneratedShape> out = make_error(ErrorCode::StageFailed, "generate: unknown shape");
  switch (o.shape) {
    case ShapeKind::Box: out = gen::make_box(o); break;
    case ShapeKind::Polycube: out = gen::make_polycube(o); break;
    case ShapeKind::Prism: out = gen::make_prism(o); break;
    case ShapeKind::Ring: out = gen::make_ring(o); break;
  }
  if (out) {
    ExpectedStructure& e = out->expected;
    e.parametric_volume_exact.canonicalize();
    e.parametric_volume = e.parametric_volume_exact.get_d();
    o.logger.verbose("generated " + out->name + ": " + std::to_string(out->mesh.mesh.n_tets()) +
                     " tets in " + std::to_string(sw.seconds()) + " s");
  }
  return out;
}

}  // namespace hexquant
