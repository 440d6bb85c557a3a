// SPDX-License-Identifier: MIT
// The stress corpus of the integer-grid map (issue 13 "Corpus you build"), run by bench_igm:
// every dev file at N in {1, 100, 1000, 10^4} and at s = 0 (range Z>=0), each dev file refined
// once and 3D-jittered (N = 1000), random jittered polycubes, prism-k (k = 3, 5, 6) at coarse
// resolution and s = 0, scrambled charts of generated shapes; with stored walls and traced.
// Every case runs the stages up to the map directly (sanitize, complex, quantization, path
// constraints, map) so that s = 0 works and the map's CPU time is its own. A case is a success
// iff the exact Def. 3 checker accepts the map and its volume is the quantized hex count.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "blockwise/blockwise.h"
#include "generate/generate.h"
#include "igm/igm.h"
#include "mc/mc.h"
#include "quantize/quantize.h"
#include "seamless/seamless.h"
#include "trace/trace.h"

namespace fs = std::filesystem;

namespace hexquant::bench {
namespace {

struct Case {
  std::string family, name;
  std::function<Result<ParamMesh>()> input;
  double hexes = 0;  // target N (> 0), else `scale`
  double scale = 1;  // 0 = maximal coarseness
  ArcRange range = ArcRange::Integer;
  bool traced = true;
};

struct Outcome {
  bool valid = false;
  std::string failed;  // stage and reason if not valid
  int tets = 0, tets_added = 0, inverted_before = 0, rounds = 0;
  std::int64_t hexes = 0;
  std::string method, untangle, stop;
  std::string requantized = "-";  // auto: the range the blockwise fallback re-quantized with
  int wound = 0;
  double igm_cpu = -1, igm_wall = -1;  // -1: the map was not reached
};

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// The fallback of `--method auto`, as src/pipeline does it (blockwise_map): the blockwise map of
/// the same quantization; lengths >= 0 are needed (negative arcs: re-quantize with Z>=0), and zero
/// arcs the collapse plan refuses need Z>0. Valid iff the exact Def. 3 verdict holds and the
/// map's volume is the hex count of the quantization it was built for.
void blockwise_fallback(const TracedComplex& cx, Quantization q, double scale, Outcome& o) {
  auto requantize = [&](ArcRange range, const char* name) -> bool {
    QuantizeOptions qo;
    qo.scale = scale;
    qo.range = range;
    qo.time_limit = 120;
    auto r = quantize(cx.mc, qo);
    if (!r || !check_quantization(cx.mc, r->length).valid) {
      o.failed += "; blockwise: re-quantization with " + std::string(name) + " failed";
      return false;
    }
    q = std::move(r).value();
    o.requantized = name;
    return true;
  };
  if (q.negative_arcs > 0 && !requantize(ArcRange::NonNegative, "Z>=0")) return;
  const std::clock_t c0 = std::clock();
  auto b = compute_blockwise_igm(cx.mesh, cx.analysis, cx.mc, q.length);
  if (!b && b.error().code == ErrorCode::StageFailed && q.zero_arcs > 0) {
    o.failed += "; blockwise refused: " + b.error().message.substr(0, 160);
    if (!requantize(ArcRange::Positive, "Z>0")) return;
    b = compute_blockwise_igm(cx.mesh, cx.analysis, cx.mc, q.length);
  }
  const double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
  o.igm_cpu = std::max(0.0, o.igm_cpu) + cpu;
  if (!b) {
    o.failed += "; blockwise: " + b.error().message;
    return;
  }
  const IgmReport& br = b->igm.report;
  o.igm_wall = std::max(0.0, o.igm_wall) + br.seconds;
  o.method = "blockw";
  o.tets_added = br.tets_added;
  if (!br.valid_igm) {
    o.failed += "; blockwise: " + br.check.reason;
    return;
  }
  if (br.hexes != q.hexes) {
    o.failed += "; blockwise: volume differs from its quantization";
    return;
  }
  o.hexes = q.hexes;
  o.valid = true;
  o.failed.clear();
}

Outcome run_case(const Case& c, const IgmOptions& igm_options, bool fallback) {
  Outcome o;
  auto fail = [&](const std::string& stage, const std::string& why) {
    o.failed = stage + ": " + why;
    return o;
  };
  auto in = c.input();
  if (!in) return fail("input", in.error().message);
  ParamMesh pm = std::move(in).value();
  ParamAnalysis pa;
  SanitizeOptions so;
  so.align_walls = pm.has_walls;
  if (auto s = ensure_truly_seamless(pm, so, &pa); !s) return fail("sanitize", s.error().message);
  ComplexSource src;
  src.walls_from_input = !c.traced;
  auto cx = motorcycle_complex_for(pm, src);
  if (!cx) return fail("complex", cx.error().message);
  if (const McValidation v = validate(cx->mc, cx->mesh, cx->analysis); !v.ok())
    return fail("complex", "invalid: " + v.failures.front());
  o.tets = cx->mesh.mesh.n_tets();
  const double volume = pa.parametric_volume;
  QuantizeOptions qo;
  qo.scale = c.hexes > 0 ? scale_for_hex_count(c.hexes, volume) : c.scale;
  qo.range = c.range;
  qo.time_limit = 120;
  auto q = quantize(cx->mc, qo);
  if (!q) return fail("quantize", q.error().message);
  if (!check_quantization(cx->mc, q->length).valid) return fail("quantize", "invalid");
  o.hexes = q->hexes;
  auto pcs = extract_path_constraints(cx->mc, cx->mesh, cx->analysis, *q);
  if (!pcs) return fail("path_constraints", pcs.error().message);
  IgmOptions io = igm_options;
  io.scale = scale_for_hex_count(static_cast<double>(q->hexes), volume);
  auto r = compute_integer_grid_map(cx->mesh, cx->analysis, *pcs, io);
  if (!r) {
    fail("igm", r.error().message);
    if (fallback) blockwise_fallback(*cx, *q, qo.scale, o);
    return o;
  }
  const IgmReport& ir = r->report;
  o.igm_cpu = ir.cpu_seconds;
  o.igm_wall = ir.seconds;
  o.method = ir.method;
  o.tets_added = ir.tets_added;
  o.inverted_before = ir.inverted_tets_before;
  o.rounds = ir.untangle_ran ? ir.untangle.outer_iterations : 0;
  o.untangle = ir.untangle_ran ? ir.untangle.stop_reason : "-";
  o.stop = ir.global_stop.empty() ? "-" : ir.global_stop;
  o.wound = ir.wound_edges;
  if (!ir.valid_igm || ir.hexes != q->hexes) {
    fail("igm", !ir.valid_igm ? ir.check.reason : "volume differs from the quantization");
    if (fallback) blockwise_fallback(*cx, *q, qo.scale, o);
    return o;
  }
  o.valid = true;
  return o;
}

std::vector<fs::path> dev_files(const std::string& filter) {
  std::vector<fs::path> files;
  const fs::path root = fs::path(HEXQUANT_DATA_DIR) / "mc3d-samples";
  if (!fs::is_directory(root)) return files;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.path().extension() == ".hexex" && e.path().string().find(filter) != std::string::npos)
      files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

std::string short_name(const std::string& s) {
  return s.size() > 30 ? s.substr(0, 13) + ".." + s.substr(s.size() - 15) : s;
}

Result<ParamMesh> generated(GenerateOptions g) {
  auto s = generate(g);
  if (!s) return s.error();
  return std::move(s->mesh);
}

struct Config {
  std::string families, files;
  bool stored = true, traced = true;
  int polycubes = 12;
  bool fallback = false;  // --method auto: the blockwise map where the global one fails
  IgmOptions igm;
};

// The dev relatives of the held-out failures (issue 13): a hole (n02c box_cyl, s15c cylinder),
// cavities (s10 cyl_cutsphere, cube_sphere), fillets (s13 cube_rounded_2), interior singular
// nodes (tetrahedra, dodecahedra, the bridge), made harder without changing the map's structure:
// scrambled charts, strong 3D jitter, refined then jittered or scrambled; at N = 1 and 1000.
bool hard_relative(const std::string& name) {
  for (const char* k : {"n02c", "s15c", "s10c", "s10u", "cube_sphere", "s13c", "s13u",
                        "tetrahedron", "s06c", "s06u", "s09c"})
    if (name.find(k) != std::string::npos) return true;
  return false;
}

template <class Add>
void add_hard_variants(Add& add, const std::vector<fs::path>& files, bool traced,
                       const std::string& w) {
  using Variant = std::function<Result<ParamMesh>(ParamMesh)>;
  const std::pair<const char*, Variant> variants[] = {
      {"scrambled", [](ParamMesh pm) -> Result<ParamMesh> { return scramble_charts(pm, 3); }},
      {"jittered 0.5", [](ParamMesh pm) { return jitter_positions(pm, 0.5, 11); }},
      {"refined+jittered",
       [](ParamMesh pm) -> Result<ParamMesh> {
         auto r = refine(pm, 1);
         if (!r) return r.error();
         return jitter_positions(*r, 0.5, 5);
       }},
      {"refined+scrambled",
       [](ParamMesh pm) -> Result<ParamMesh> {
         auto r = refine(pm, 1);
         if (!r) return r.error();
         return scramble_charts(*r, 9);
       }},
  };
  for (const fs::path& f : files) {
    if (!hard_relative(f.stem().string())) continue;
    const std::string path = f.string();
    for (const auto& [vname, variant] : variants) {
      auto input = [path, variant]() -> Result<ParamMesh> {
        auto pm = load_param_mesh(path);
        if (!pm) return pm.error();
        return variant(std::move(pm).value());
      };
      for (double n : {1.0, 1000.0}) {
        char fam[64];
        std::snprintf(fam, sizeof fam, "hard %s N=%g", vname, n);
        add({fam + w, f.stem().string(), input, n, 1, ArcRange::Integer, traced});
      }
    }
  }
}

std::vector<Case> build_corpus(const Config& cfg) {
  std::vector<Case> cases;
  std::vector<std::pair<bool, const char*>> walls;
  if (cfg.stored) walls.push_back({false, "stored"});
  if (cfg.traced) walls.push_back({true, "traced"});
  auto add = [&](Case c) {
    if (cfg.families.empty() || c.family.find(cfg.families) != std::string::npos)
      cases.push_back(std::move(c));
  };
  const std::vector<fs::path> files = dev_files(cfg.files);
  for (const auto& [traced, wname] : walls) {
    const std::string w = std::string(" ") + wname;
    for (const fs::path& f : files) {
      const std::string path = f.string(), name = f.stem().string();
      auto load = [path] { return load_param_mesh(path); };
      for (double n : {1.0, 100.0, 1000.0, 10000.0}) {
        char fam[64];
        std::snprintf(fam, sizeof fam, "dev N=%g", n);
        add({fam + w, name, load, n, 1, ArcRange::Integer, traced});
      }
      add({"dev s=0 Z>=0" + w, name, load, 0, 0, ArcRange::NonNegative, traced});
      add({"dev refined N=1000" + w, name,
           [path]() -> Result<ParamMesh> {
             auto pm = load_param_mesh(path);
             if (!pm) return pm.error();
             return refine(*pm, 1);
           },
           1000, 1, ArcRange::Integer, traced});
      add({"dev jittered N=1000" + w, name,
           [path]() -> Result<ParamMesh> {
             auto pm = load_param_mesh(path);
             if (!pm) return pm.error();
             return jitter_positions(*pm, 0.3, 7);
           },
           1000, 1, ArcRange::Integer, traced});
    }
    // Generated shapes: "stored" = the generator's known walls.
    for (int seed = 1; seed <= cfg.polycubes; ++seed) {
      GenerateOptions g;
      g.shape = ShapeKind::Polycube;
      g.random_boxes = 3 + seed % 6;
      g.seed = static_cast<std::uint64_t>(seed);
      g.resolution = 2;
      g.jitter = 0.3;
      g.walls = !traced;
      for (double n : {100.0, 1000.0})
        add({"polycube jittered N=" + std::to_string(static_cast<int>(n)) + w,
             "polycube-" + std::to_string(seed), [g] { return generated(g); }, n, 1,
             ArcRange::Integer, traced});
    }
    for (int k : {3, 5, 6}) {
      GenerateOptions g;
      g.shape = ShapeKind::Prism;
      g.prism_valence = k;
      g.walls = !traced;
      const std::string name = "prism-" + std::to_string(k);
      for (double n : {1.0, 8.0, 27.0, 64.0})
        add({"prism coarse" + w, name + " N=" + std::to_string(static_cast<int>(n)),
             [g] { return generated(g); }, n, 1, ArcRange::Integer, traced});
      add({"prism coarse" + w, name + " s=0", [g] { return generated(g); }, 0, 0,
           ArcRange::NonNegative, traced});
    }
    add_hard_variants(add, files, traced, w);
    const std::pair<ShapeKind, int> shapes[] = {
        {ShapeKind::Box, 0}, {ShapeKind::Polycube, 0}, {ShapeKind::Prism, 5}, {ShapeKind::Ring, 0}};
    for (const auto& [kind, valence] : shapes) {
      for (std::uint64_t seed = 1; seed <= 3; ++seed) {
        GenerateOptions g;
        g.shape = kind;
        g.prism_valence = valence > 0 ? valence : 3;
        g.random_boxes = kind == ShapeKind::Polycube ? 5 : 0;
        g.seed = seed;
        g.extents = {Rational(13, 10), Rational(7, 10), Rational(21, 10)};
        g.resolution = 2;
        g.scramble = true;
        g.scramble_seed = seed;
        g.walls = !traced && kind != ShapeKind::Ring;
        if (kind == ShapeKind::Ring && !traced) continue;  // no known walls (toroidal block)
        const char* names[] = {"box", "polycube", "prism", "ring"};
        add({"scrambled N=100" + w,
             std::string(names[static_cast<int>(kind)]) + "-" + std::to_string(seed),
             [g] { return generated(g); }, 100, 1, ArcRange::Integer, traced});
      }
    }
  }
  return cases;
}

}  // namespace

int run_corpus(int argc, char** argv) {
  Config cfg;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() { return i + 1 < argc ? std::string(argv[++i]) : std::string(); };
    if (a == "--corpus") {
    } else if (a == "--families") {
      cfg.families = next();
    } else if (a == "--files") {
      cfg.files = next();
    } else if (a == "--walls") {
      const std::string w = next();
      cfg.stored = w != "traced";
      cfg.traced = w != "stored";
    } else if (a == "--polycubes") {
      cfg.polycubes = std::atoi(next().c_str());
    } else if (a == "--refinement-rounds") {
      cfg.igm.refinement_rounds = std::atoi(next().c_str());
    } else if (a == "--cpu-budget") {
      cfg.igm.cpu_budget_seconds = std::atof(next().c_str());
    } else if (a == "--method") {
      const std::string m = next();
      if (m != "auto" && m != "global") {
        std::fprintf(stderr, "bench_igm: --method auto|global\n");
        return 64;
      }
      cfg.fallback = m == "auto";
    } else if (a == "--verbose") {
      cfg.igm.logger = Logger::stderr_logger(LogLevel::Verbose);
    } else if (a == "--untangle-time-limit") {
      cfg.igm.injectivity.time_limit_seconds = std::atof(next().c_str());
    } else {
      std::fprintf(stderr,
                   "usage: bench_igm [--corpus] [--families SUBSTRING] [--files SUBSTRING] "
                   "[--walls stored|traced|both] [--polycubes K] [--method auto|global] "
                   "[--refinement-rounds R] "
                   "[--untangle-time-limit S] [--cpu-budget S] [--verbose]\n");
      return 64;
    }
  }
  const std::vector<Case> cases = build_corpus(cfg);
  std::printf(
      "integer-grid map stress corpus: %zu cases, method %s (igm cpu = process CPU seconds of "
      "the map stage, all threads, global + blockwise fallback; wall on a shared machine)\n",
      cases.size(), cfg.fallback ? "auto (global, else blockwise)" : "global");
  std::printf("%-36s %-32s %7s %7s %5s %-7s %5s %4s %-20s %5s %-18s %-5s %7s %7s  %s\n", "family",
              "case", "tets", "hexes", "inv0", "method", "added", "rnds", "untangle", "wound",
              "global stop", "requ", "igm cpu", "wall", "result");
  struct Family {
    int n = 0, valid = 0, via_blockwise = 0;
    std::vector<double> cpu, wall;
    std::vector<std::string> failures;
  };
  std::map<std::string, Family> fam;
  std::vector<std::string> order;
  std::vector<double> cpu_valid, cpu_failed, wall_valid, wall_failed;
  for (const Case& c : cases) {
    const Outcome o = run_case(c, cfg.igm, cfg.fallback);
    if (!fam.count(c.family)) order.push_back(c.family);
    Family& f = fam[c.family];
    ++f.n;
    f.valid += o.valid;
    f.via_blockwise += o.valid && o.method == "blockw";
    if (o.igm_cpu >= 0) {
      f.cpu.push_back(o.igm_cpu);
      f.wall.push_back(o.igm_wall);
    }
    if (!o.valid) f.failures.push_back(c.name + ": " + o.failed);
    if (o.igm_cpu >= 0) {
      (o.valid ? cpu_valid : cpu_failed).push_back(o.igm_cpu);
      (o.valid ? wall_valid : wall_failed).push_back(o.igm_wall);
    }
    std::printf("%-36s %-32s %7d %7lld %5d %-7s %5d %4d %-20s %5d %-18s %-5s %7.2f %7.2f  %s\n",
                c.family.c_str(), short_name(c.name).c_str(), o.tets,
                static_cast<long long>(o.hexes), o.inverted_before, o.method.c_str(), o.tets_added,
                o.rounds, o.untangle.c_str(), o.wound, o.stop.c_str(), o.requantized.c_str(),
                o.igm_cpu, o.igm_wall, o.valid ? "valid" : o.failed.c_str());
    std::fflush(stdout);
  }
  std::printf("\n%-36s %6s %6s %7s %9s %9s %9s %9s %9s\n", "family", "cases", "valid", "rate",
              "cpu med", "cpu max", "wall med", "wall max", "via blockw");
  int n100 = 0, v100 = 0;
  for (const std::string& name : order) {
    const Family& f = fam[name];
    const double mx_c = f.cpu.empty() ? 0 : *std::max_element(f.cpu.begin(), f.cpu.end());
    const double mx_w = f.wall.empty() ? 0 : *std::max_element(f.wall.begin(), f.wall.end());
    std::printf("%-36s %6d %6d %6.1f%% %9.2f %9.2f %9.2f %9.2f %9d\n", name.c_str(), f.n, f.valid,
                100.0 * f.valid / std::max(1, f.n), median(f.cpu), mx_c, median(f.wall), mx_w,
                f.via_blockwise);
    const bool coarse = name.find("N=1 ") != std::string::npos ||
                        name.find("s=0") != std::string::npos ||
                        name.find("prism coarse") != std::string::npos;
    if (!coarse) {
      n100 += f.n;
      v100 += f.valid;
    }
  }
  int n_all = 0, v_all = 0;
  for (const std::string& name : order) {
    n_all += fam[name].n;
    v_all += fam[name].valid;
  }
  std::printf("\nat N >= 100: %d / %d valid (%.1f%%); all cases: %d / %d (%.1f%%)\n", v100, n100,
              100.0 * v100 / std::max(1, n100), v_all, n_all, 100.0 * v_all / std::max(1, n_all));
  auto max_of = [](const std::vector<double>& v) {
    return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
  };
  std::printf("map stage, valid:   %zu maps, cpu median %.2f s, max %.2f s (wall %.2f / %.2f)\n",
              cpu_valid.size(), median(cpu_valid), max_of(cpu_valid), median(wall_valid),
              max_of(wall_valid));
  std::printf("map stage, invalid: %zu maps, cpu median %.2f s, max %.2f s (wall %.2f / %.2f)\n",
              cpu_failed.size(), median(cpu_failed), max_of(cpu_failed), median(wall_failed),
              max_of(wall_failed));
  std::printf("\nfailures:\n");
  for (const std::string& name : order)
    for (const std::string& why : fam[name].failures)
      std::printf("  [%s] %s\n", name.c_str(), why.c_str());
  return 0;
}

}  // namespace hexquant::bench
