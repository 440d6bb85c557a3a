// SPDX-License-Identifier: MIT
// Quantization benchmark (src/quantize), four modes; every quantization is re-checked by the
// independent check_quantization and counted as certified only if it passes.
//
//   bench_quantize [--runs N] [--files S1,S2] [DATA_DIR]
//     Paper Table 1: every dataset file at s = 0 with the stored walls, ranges Z>0, Z>=0, Z: our
//     hexes and objective (9) next to the paper's hexes (paper_anchors.csv t1_*), CPU ms per arc
//     (median of --runs), iterations, checker rounds. Footer: per range the median ratio
//     ours/paper and the counts equal / better / worse; median ms per arc; max seconds per file.
//   bench_quantize --certify [--files ...]
//     Every file x 3 ranges x {stored walls, traced} x {s = 0, N = 1000}: certified count,
//     checker rounds, failures named.
//   bench_quantize --stress [--count K] [--seed S] [--n1000] [--no-dev]
//     The stress corpus (random polycubes with many boxes, thin slabs, notches, tunnels, every
//     other one also with straight feature curves on its boundary; refined
//     and scrambled variants; stored and traced walls; every dev file traced with --no-reduce and
//     with the full reduction), all at s = 0 in the three ranges (--n1000: also at N = 1000;
//     --no-dev: generated shapes only): certified rate, checker rounds.
//   bench_quantize --reduction [--files ...]
//     Traced complexes at s = 0: the default reduction (walls at singularities kept) vs the full
//     reduction: blocks and hexes per range.
// CPU times are process CPU (std::clock), since the machine is shared.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core/log.h"
#include "generate/generate.h"
#include "mc/mc.h"
#include "param/param.h"
#include "quantize/entities.h"
#include "quantize/quantize.h"
#include "quantize/separation.h"
#include "seamless/seamless.h"
#include "trace/trace.h"

using namespace hexquant;
namespace fs = std::filesystem;

namespace {

double cpu_seconds() {
  return static_cast<double>(std::clock()) / CLOCKS_PER_SEC;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

const ArcRange kRanges[3] = {ArcRange::Positive, ArcRange::NonNegative, ArcRange::Integer};
const char* const kRangeNames[3] = {"Z>0", "Z>=0", "Z"};

std::string short_name(const std::string& rel) {
  std::string s = fs::path(rel).stem().string();
  if (s.size() > 3 && s.substr(s.size() - 3) == "_MC") s.resize(s.size() - 3);
  if (s.size() > 30) s = s.substr(0, 4) + ".." + s.substr(s.size() - 24);
  return s;
}

// path -> {t1_Zpos, t1_Znonneg, t1_Z}
std::map<std::string, std::array<std::string, 3>> read_anchors(const std::string& dir) {
  std::map<std::string, std::array<std::string, 3>> out;
  std::ifstream in(dir + "/paper_anchors.csv");
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) f.push_back(cell);
    if (f.size() >= 5) out[f[0]] = {f[2], f[3], f[4]};
  }
  return out;
}

struct Config {
  std::string dir = HEXQUANT_DATA_DIR;
  std::string mode = "table1";
  int runs = 3, count = 120, first_range = 0;
  bool n1000 = false, dev = true;
  std::uint64_t seed = 1;
  std::vector<std::string> filters;
};

std::vector<std::string> dataset_files(const Config& c) {
  std::vector<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(c.dir + "/mc3d-samples")) {
    if (e.path().extension() != ".hexex") continue;
    const std::string rel = fs::relative(e.path(), c.dir).string();
    bool keep = c.filters.empty();
    for (const auto& f : c.filters) keep = keep || rel.find(f) != std::string::npos;
    if (keep) files.push_back(rel);
  }
  std::sort(files.begin(), files.end());
  return files;
}

// A dataset file, sanitized as every command does (a no-op for exactly seamless files).
Result<ParamMesh> load(const Config& c, const std::string& rel) {
  auto pm = load_param_mesh(c.dir + "/" + rel);
  if (!pm) return pm.error();
  SanitizeOptions so;
  so.align_walls = pm->has_walls;
  auto s = ensure_truly_seamless(*pm, so);
  if (!s) return s.error();
  return pm;
}

struct Complex {
  TracedComplex tc;
  std::string error;
};

Complex complex_of(const ParamMesh& pm, const ComplexSource& src) {
  Complex out;
  auto tc = motorcycle_complex_for(pm, src);
  if (!tc) {
    out.error = tc.error().message;
    return out;
  }
  const McValidation v = validate(tc->mc, tc->mesh, tc->analysis);
  if (!v.ok()) {
    out.error = "invalid complex: " + v.failures.front();
    return out;
  }
  out.tc = std::move(tc).value();
  return out;
}

ComplexSource stored() {
  ComplexSource s;
  s.walls_from_input = true;
  return s;
}

// One quantization, re-checked independently.
struct Outcome {
  bool ran = false, certified = false;
  std::int64_t hexes = -1;
  double objective = 0, cpu = 0;
  int iterations = 0, checker_rounds = 0;
  std::string error;
};

Outcome quantize_once(const MotorcycleComplex& mc, ArcRange range, double scale, double target,
                      bool discovery = true, std::vector<std::int64_t>* length = nullptr) {
  Outcome o;
  QuantizeOptions qo;
  qo.discovery = discovery;
  if (!discovery) qo.time_limit = 3000, qo.max_iterations = 5000;
  qo.scale = scale;
  qo.target_hexes = target;
  qo.range = range;
  const double c0 = cpu_seconds();
  auto q = quantize(mc, qo);
  o.cpu = cpu_seconds() - c0;
  if (!q) {
    o.error = q.error().message;
    return o;
  }
  o.ran = true;
  o.hexes = q->hexes;
  o.objective = q->objective;
  o.iterations = q->iterations;
  o.checker_rounds = q->checker_rounds;
  if (length) *length = q->length;
  const QuantizationCheck chk = check_quantization(mc, q->length);
  o.certified = chk.valid && q->hexes == quantized_hexes(mc, q->length);
  if (!chk.valid) o.error = chk.violations.empty() ? "inconsistent" : chk.violations.front();
  return o;
}

// ------------------------------------------------------------------------------------------
// Mode table1: paper Table 1.

int run_table1(const Config& c) {
  const auto anchors = read_anchors(c.dir);
  std::printf(
      "paper Table 1: s = 0, stored walls, median of %d runs; hexes (objective (9)) / "
      "paper hexes; CPU ms per arc\n\n",
      c.runs);
  std::printf("%-32s %5s | %-18s | %-18s | %-18s | %6s %6s %6s | %3s %3s\n", "file", "arcs",
              "Z>0 ours(obj)/paper", "Z>=0 ours(obj)/pap", "Z ours(obj)/paper", "ms/a+", "ms/a0",
              "ms/aZ", "it", "chk");
  std::vector<double> ms[3], ratios[3];
  int equal[3] = {}, better[3] = {}, worse[3] = {}, uncertified = 0;
  double max_file = 0;
  std::string max_name;
  for (const auto& rel : dataset_files(c)) {
    auto pm = load(c, rel);
    if (!pm) {
      std::printf("%s: %s\n", rel.c_str(), pm.error().message.c_str());
      continue;
    }
    const Complex cx = complex_of(*pm, stored());
    if (!cx.error.empty()) {
      std::printf("%s: %s\n", rel.c_str(), cx.error.c_str());
      continue;
    }
    const MotorcycleComplex& mc = cx.tc.mc;
    const auto it = anchors.find(rel);
    std::string cells[3];
    double per_arc[3] = {};
    int iterations = 0, checker = 0;
    for (int r = 0; r < 3; ++r) {
      std::vector<double> cpu;
      Outcome o;
      for (int k = 0; k < c.runs; ++k) {
        o = quantize_once(mc, kRanges[r], 0, 0);
        cpu.push_back(o.cpu);
        if (!o.ran) break;
      }
      uncertified += !o.certified;
      per_arc[r] = 1000 * median(cpu) / std::max(1, mc.n_arcs());
      ms[r].push_back(per_arc[r]);
      if (median(cpu) > max_file) max_file = median(cpu), max_name = short_name(rel);
      iterations = std::max(iterations, o.iterations);
      checker += o.checker_rounds;
      const std::string paper = it != anchors.end() ? it->second[r] : "-";
      if (it != anchors.end() && o.certified) {
        const double p = std::atof(paper.c_str());
        ratios[r].push_back(static_cast<double>(o.hexes) / p);
        equal[r] += o.hexes == static_cast<std::int64_t>(p);
        better[r] += o.hexes < static_cast<std::int64_t>(p);
        worse[r] += o.hexes > static_cast<std::int64_t>(p);
      }
      char buf[64];
      std::snprintf(buf, sizeof buf, "%4lld (%4.0f)%s / %s", static_cast<long long>(o.hexes),
                    o.objective, o.certified ? "" : "!", paper.c_str());
      cells[r] = buf;
    }
    std::printf("%-32s %5d | %-18s | %-18s | %-18s | %6.2f %6.2f %6.2f | %3d %3d\n",
                short_name(rel).c_str(), mc.n_arcs(), cells[0].c_str(), cells[1].c_str(),
                cells[2].c_str(), per_arc[0], per_arc[1], per_arc[2], iterations, checker);
  }
  std::printf("\n");
  for (int r = 0; r < 3; ++r)
    std::printf(
        "%-4s: anchored files %zu, median ours/paper %.3f, equal %d, better %d, worse %d; "
        "median CPU ms per arc %.3f\n",
        kRangeNames[r], ratios[r].size(), median(ratios[r]), equal[r], better[r], worse[r],
        median(ms[r]));
  std::printf("max CPU seconds of one quantization: %.2f (%s); uncertified: %d\n", max_file,
              max_name.c_str(), uncertified);
  return uncertified == 0 ? 0 : 1;
}

// ------------------------------------------------------------------------------------------
// Certification counts over a set of complexes.

struct Tally {
  int cases = 0, certified = 0, checker_rounds = 0, with_checker = 0;
  std::vector<double> ms_per_arc;
  double max_cpu = 0;
  std::vector<std::string> failures;
  void add(const std::string& what, const MotorcycleComplex& mc, const Outcome& o) {
    ++cases;
    certified += o.certified;
    checker_rounds += o.checker_rounds;
    with_checker += o.checker_rounds > 0;
    ms_per_arc.push_back(1000 * o.cpu / std::max(1, mc.n_arcs()));
    max_cpu = std::max(max_cpu, o.cpu);
    if (!o.certified) failures.push_back(what + ": " + o.error);
    if (o.checker_rounds > 0) std::fprintf(stderr, "  checker round(s): %s\n", what.c_str());
  }
  void print(const char* title) const {
    std::printf(
        "%s: %d / %d certified (%.1f %%); %d with checker rounds (%d rounds); median "
        "CPU ms per arc %.3f, max CPU s %.2f\n",
        title, certified, cases, cases ? 100.0 * certified / cases : 0.0, with_checker,
        checker_rounds, median(ms_per_arc), max_cpu);
    for (const auto& f : failures) std::printf("  NOT CERTIFIED %s\n", f.c_str());
  }
};

// All three ranges at s = 0 (and at N = 1000 if asked) on one complex.
void quantize_all(const std::string& what, const MotorcycleComplex& mc, bool with_n1000, Tally& t,
                  std::string* cells = nullptr) {
  for (int r = 0; r < 3; ++r) {
    for (int pass = 0; pass < (with_n1000 ? 2 : 1); ++pass) {
      const Outcome o = quantize_once(mc, kRanges[r], 0, pass == 0 ? 0 : 1000);
      t.add(what + " " + kRangeNames[r] + (pass == 0 ? " s=0" : " N=1000"), mc, o);
      if (cells) *cells += o.certified ? " ok" : " NO";
    }
  }
}

int run_certify(const Config& c) {
  Tally all;
  std::printf("certification: every file x 3 ranges x {stored, traced} x {s = 0, N = 1000}\n\n");
  for (const auto& rel : dataset_files(c)) {
    auto pm = load(c, rel);
    if (!pm) {
      std::printf("%s: %s\n", rel.c_str(), pm.error().message.c_str());
      continue;
    }
    std::string line = short_name(rel) + ":";
    for (int traced = 0; traced < 2; ++traced) {
      const Complex cx = complex_of(*pm, traced ? ComplexSource{} : stored());
      if (!cx.error.empty()) {
        line += traced ? " traced: " + cx.error : " stored: " + cx.error;
        continue;
      }
      line += traced ? " | traced" : " stored";
      quantize_all(rel + (traced ? " traced" : " stored"), cx.tc.mc, true, all, &line);
    }
    std::printf("%s\n", line.c_str());
    std::fflush(stdout);
  }
  std::printf("\n");
  all.print("dataset");
  return all.certified == all.cases ? 0 : 1;
}

// ------------------------------------------------------------------------------------------
// Stress corpus.

struct Rng {
  std::uint64_t s;
  std::uint64_t next() {
    s ^= s << 13, s ^= s >> 7, s ^= s << 17;
    return s;
  }
  int uniform(int lo, int hi) { return lo + static_cast<int>(next() % (hi - lo + 1)); }
};

// A frame of four boxes around a hole (genus 1), with random sizes; optionally a second hole.
std::vector<IntBox> tunnel_boxes(Rng& rng, bool two_holes) {
  const int w = rng.uniform(1, 3), h = rng.uniform(1, 3), d = rng.uniform(1, 4);
  const int hx = rng.uniform(1, 3), hy = rng.uniform(1, 3);
  const int X = 2 * w + hx, Y = 2 * h + hy;
  std::vector<IntBox> b = {{{0, 0, 0}, {X, h, d}},
                           {{0, Y - h, 0}, {X, Y, d}},
                           {{0, h, 0}, {w, Y - h, d}},
                           {{X - w, h, 0}, {X, Y - h, d}}};
  if (two_holes) {  // a second frame glued to the right side
    const int X2 = X + hx + w;
    b.push_back({{X, 0, 0}, {X2, h, d}});
    b.push_back({{X, Y - h, 0}, {X2, Y, d}});
    b.push_back({{X2 - w, h, 0}, {X2, Y - h, d}});
  }
  return b;
}

// An L, T or stair with one thin slab (extent 1 against up to 8) and a notch.
std::vector<IntBox> slab_notch_boxes(Rng& rng) {
  const int L = rng.uniform(4, 8), t = 1, wdt = rng.uniform(2, 5);
  std::vector<IntBox> b = {{{0, 0, 0}, {L, wdt, t}}, {{0, 0, t}, {rng.uniform(1, 3), wdt, L}}};
  const int nx = rng.uniform(1, L - 2), nw = rng.uniform(1, 2);
  // a block on top of the slab with a notch (gap) in the middle
  b.push_back({{nx + nw, 0, t}, {std::min(L, nx + nw + rng.uniform(1, 3)), wdt, t + 1}});
  return b;
}

// Feature curves on the boundary (critical links that are not singular): up to two straight lines
// on boundary faces of a polycube (identity map), each along a random axis at a box coordinate
// strictly inside the bounding box, so that it lies on the walls of the grid. Closed as the
// reader does (a vertex with other than 0 or 2 feature edges is a feature vertex). Returns the
// number of feature edges marked.
int mark_feature_lines(ParamMesh& pm, const std::vector<IntBox>& boxes, Rng& rng) {
  const TetMesh& m = pm.mesh;
  int marked = 0;
  for (int line = 0; line < 2; ++line) {
    const int axis = rng.uniform(0, 2), normal = (axis + rng.uniform(1, 2)) % 3;
    const int other = 3 - axis - normal;
    std::vector<int> inner;
    int lo = boxes[0].lo[other], hi = boxes[0].hi[other];
    for (const IntBox& b : boxes) lo = std::min(lo, b.lo[other]), hi = std::max(hi, b.hi[other]);
    for (const IntBox& b : boxes)
      for (int c : {b.lo[other], b.hi[other]})
        if (c > lo && c < hi) inner.push_back(c);
    if (inner.empty()) continue;
    const double at = inner[rng.uniform(0, static_cast<int>(inner.size()) - 1)];
    for (int f = 0; f < m.n_faces(); ++f) {
      if (!m.is_boundary_face(f)) continue;
      const auto& v = m.face_vertices(f);
      const double n = m.position(v[0])[normal];
      if (m.position(v[1])[normal] != n || m.position(v[2])[normal] != n) continue;
      for (int k = 0; k < 3; ++k) {
        const Vec3d& a = m.position(v[k]);
        const Vec3d& b = m.position(v[(k + 1) % 3]);
        if (a[other] != at || b[other] != at || a[axis] == b[axis]) continue;
        const int e = m.find_edge(v[k], v[(k + 1) % 3]);
        marked += !pm.feature_edge[e];
        pm.feature_edge[e] = 1;
      }
    }
  }
  pm.has_features = marked > 0;
  std::vector<int> degree(m.n_vertices(), 0);
  for (int e = 0; e < m.n_edges(); ++e)
    if (pm.feature_edge[e])
      for (int u : m.edge_vertices(e)) ++degree[u];
  for (int u = 0; u < m.n_vertices(); ++u) pm.feature_vertex[u] = degree[u] != 0 && degree[u] != 2;
  return marked;
}

void stress_case(const std::string& what, const ParamMesh& pm, bool n1000, Tally& t) {
  for (int traced = 0; traced < 2; ++traced) {
    const Complex cx = complex_of(pm, traced ? ComplexSource{} : stored());
    const std::string w = what + (traced ? " traced" : " stored");
    if (!cx.error.empty()) {
      std::fprintf(stderr, "  skipped %s: %s\n", w.c_str(), cx.error.c_str());
      continue;
    }
    quantize_all(w, cx.tc.mc, n1000, t);
  }
}

int run_stress(const Config& c) {
  Rng rng{c.seed * 0x9e3779b97f4a7c15ULL + 1};
  Tally shapes, variants, featured, dev;
  Stopwatch sw;
  auto generated = [&](GenerateOptions o, const std::string& what, Tally& t) {
    o.walls = true;
    auto g = generate(o);
    if (!g) {
      std::fprintf(stderr, "  generate %s: %s\n", what.c_str(), g.error().message.c_str());
      return;
    }
    stress_case(what, g->mesh, c.n1000, t);
  };
  // Random polycubes (many boxes), tunnels (genus 1 and 2), thin slabs with notches.
  for (int i = 0; i < c.count; ++i) {
    GenerateOptions o;
    o.shape = ShapeKind::Polycube;
    const int kind = i % 4;
    std::string what;
    if (kind <= 1) {
      o.random_boxes = rng.uniform(2, 9);
      o.seed = rng.next();
      what = "polycube random " + std::to_string(o.random_boxes) + " boxes seed " +
             std::to_string(o.seed);
    } else if (kind == 2) {
      o.boxes = tunnel_boxes(rng, rng.uniform(0, 2) == 0);
      what = "polycube tunnel " + format_boxes(o.boxes);
    } else {
      o.boxes = slab_notch_boxes(rng);
      what = "polycube slab " + format_boxes(o.boxes);
    }
    generated(o, what, shapes);
    // Every other shape also with feature curves on its boundary.
    if (i % 2 == 1) {
      GenerateOptions f = o;
      f.walls = true;
      auto g = generate(f);
      if (g && mark_feature_lines(g->mesh, g->boxes, rng) > 0)
        stress_case(what + " with feature lines", g->mesh, c.n1000, featured);
    }
    // Every fourth shape also scrambled and refined.
    if (i % 4 == 0) {
      GenerateOptions s = o;
      s.scramble = true;
      s.scramble_seed = rng.next();
      generated(s, what + " scrambled", variants);
      o.walls = true;
      auto g = generate(o);
      if (g) {
        auto r = refine(g->mesh, 1);
        if (r) stress_case(what + " refined", *r, c.n1000, variants);
      }
    }
  }
  // Prisms of every valence, scrambled.
  for (int k : {3, 5, 6, 7, 8}) {
    GenerateOptions o;
    o.shape = ShapeKind::Prism;
    o.prism_valence = k;
    o.resolution = 2;
    generated(o, "prism-" + std::to_string(k), variants);
    o.scramble = true;
    o.scramble_seed = rng.next();
    generated(o, "prism-" + std::to_string(k) + " scrambled", variants);
  }
  // Every dev file traced without reduction and with the full reduction.
  for (const auto& rel : c.dev ? dataset_files(c) : std::vector<std::string>{}) {
    auto pm = load(c, rel);
    if (!pm) continue;
    for (int full = 0; full < 2; ++full) {
      ComplexSource src;
      src.reduce = full == 1;
      src.keep_singular_walls = full == 0;
      const Complex cx = complex_of(*pm, src);
      const std::string what = short_name(rel) + (full ? " full reduction" : " no-reduce");
      if (!cx.error.empty()) {
        std::fprintf(stderr, "  skipped %s: %s\n", what.c_str(), cx.error.c_str());
        continue;
      }
      quantize_all(what, cx.tc.mc, c.n1000, dev);
    }
    std::fprintf(stderr, "  %s done (%.0f s)\n", short_name(rel).c_str(), sw.seconds());
  }
  std::printf("stress corpus at s = 0%s, ranges Z>0, Z>=0, Z (seed %llu, %d shapes)\n\n",
              c.n1000 ? " and N = 1000" : "", static_cast<unsigned long long>(c.seed), c.count);
  shapes.print("random polycubes / tunnels / slabs (stored and traced walls)");
  variants.print("scrambled / refined variants and prisms");
  featured.print("polycubes with feature lines on the boundary (stored and traced walls)");
  dev.print("dev files, traced --no-reduce and full reduction");
  const int cases = shapes.cases + variants.cases + featured.cases + dev.cases;
  const int ok = shapes.certified + variants.certified + featured.certified + dev.certified;
  std::printf("total: %d / %d certified (%.2f %%), %.0f s\n", ok, cases,
              cases ? 100.0 * ok / cases : 0.0, sw.seconds());
  return ok == cases ? 0 : 1;
}

// ------------------------------------------------------------------------------------------
// Reduction study.

int run_reduction(const Config& c) {
  std::printf(
      "traced complexes at s = 0: default reduction (keep walls at singularities) vs "
      "full reduction; blocks, hexes Z>0/Z>=0/Z (certified)\n\n");
  std::printf("%-32s | %6s %16s | %6s %16s\n", "file", "blocks", "default hexes", "blocks",
              "full hexes");
  int coarser_full = 0, coarser_default = 0, equal = 0;
  for (const auto& rel : dataset_files(c)) {
    auto pm = load(c, rel);
    if (!pm) continue;
    std::string cell[2];
    int blocks[2] = {-1, -1};
    std::int64_t z[2] = {-1, -1};
    for (int full = 0; full < 2; ++full) {
      ComplexSource src;
      src.keep_singular_walls = full == 0;
      const Complex cx = complex_of(*pm, src);
      if (!cx.error.empty()) {
        cell[full] = "error";
        continue;
      }
      blocks[full] = cx.tc.mc.n_blocks();
      for (int r = 0; r < 3; ++r) {
        const Outcome o = quantize_once(cx.tc.mc, kRanges[r], 0, 0);
        cell[full] += (r ? "/" : "") + std::to_string(o.hexes) + (o.certified ? "" : "!");
        if (r == 2 && o.certified) z[full] = o.hexes;
      }
    }
    if (z[0] >= 0 && z[1] >= 0) {
      coarser_full += z[1] < z[0];
      coarser_default += z[0] < z[1];
      equal += z[0] == z[1];
    }
    std::printf("%-32s | %6d %16s | %6d %16s\n", short_name(rel).c_str(), blocks[0],
                cell[0].c_str(), blocks[1], cell[1].c_str());
    std::fflush(stdout);
  }
  std::printf("\nrange Z: full reduction coarser on %d files, default coarser on %d, equal on %d\n",
              coarser_full, coarser_default, equal);
  return 0;
}

// ------------------------------------------------------------------------------------------
// Diagnosis: the solver against the checker-only optimum.

int run_diagnose(const Config& c) {
  std::printf(
      "diagnosis at s = 0, stored walls: ours vs the optimum with only the checker's cuts "
      "(every alternative); hexes (objective (9))\n\n");
  int disagree = 0;
  for (const auto& rel : dataset_files(c)) {
    auto pm = load(c, rel);
    if (!pm) continue;
    const Complex cx = complex_of(*pm, stored());
    if (!cx.error.empty()) continue;
    const MotorcycleComplex& mc = cx.tc.mc;
    std::string line = short_name(rel);
    for (int r = c.first_range; r < 3; ++r) {
      std::vector<std::int64_t> x;
      const Outcome ours = quantize_once(mc, kRanges[r], 0, 0);
      const Outcome chk = quantize_once(mc, kRanges[r], 0, 0, false, &x);
      char buf[400];
      std::snprintf(buf, sizeof buf, " | %s %lld (%.0f) / %lld (%.0f)%s%s", kRangeNames[r],
                    static_cast<long long>(ours.hexes), ours.objective,
                    static_cast<long long>(chk.hexes), chk.objective, chk.certified ? "" : "!",
                    chk.ran ? "" : (" failed: " + chk.error).c_str());
      line += buf;
      std::fprintf(stderr, "%s%s\n", short_name(rel).c_str(), buf);
      if (!chk.ran || chk.objective >= ours.objective) continue;
      ++disagree;
      // What does the discovery say about the checker's lower-objective solution?
      using namespace quantize_detail;
      const McIndex ix(mc);
      const EntityIndex ent = collect_entities(mc);
      const QCharts q = build_qcharts(mc, ix.positions, x);
      for (const LazyRow& lr : find_separation_violations(ix, ent, q, x))
        line += "\n    discovery: " + lr.what;
    }
    std::printf("%s\n", line.c_str());
    std::fflush(stdout);
  }
  std::printf("\ncases where the checker-only optimum is lower: %d\n", disagree);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Config c;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string { return i + 1 < argc ? argv[++i] : ""; };
    if (a == "--runs") {
      c.runs = std::max(1, std::atoi(value().c_str()));
    } else if (a == "--certify" || a == "--stress" || a == "--reduction" || a == "--diagnose") {
      c.mode = a.substr(2);
    } else if (a == "--from-range") {
      c.first_range = std::clamp(std::atoi(value().c_str()), 0, 2);
    } else if (a == "--n1000") {
      c.n1000 = true;
    } else if (a == "--no-dev") {
      c.dev = false;
    } else if (a == "--count") {
      c.count = std::max(1, std::atoi(value().c_str()));
    } else if (a == "--seed") {
      c.seed = std::strtoull(value().c_str(), nullptr, 10);
    } else if (a == "--files") {
      std::stringstream ss(value());
      std::string f;
      while (std::getline(ss, f, ',')) c.filters.push_back(f);
    } else {
      c.dir = a;
    }
  }
  if (c.mode == "certify") return run_certify(c);
  if (c.mode == "stress") return run_stress(c);
  if (c.mode == "reduction") return run_reduction(c);
  if (c.mode == "diagnose") return run_diagnose(c);
  return run_table1(c);
}
