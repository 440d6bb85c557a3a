// SPDX-License-Identifier: MIT
// Benchmark of the hex geometry stage (src/optimize) on the meshes the pipeline produces.
//
//   bench_optimize [--hexes N] [--walls stored|traced|both] [--files S1,S2,..] [--json FILE] [-v]
//     Every dataset file at target N (default 1000): the pipeline without the stage
//     (run_pipeline, optimize = false), then optimize_hex_mesh on its mesh against the
//     integer-grid map's surface, then the extract structural checks on the result. Columns:
//     hexes, non-positive hexes (8-corner SJ <= 0) before -> after, min and mean SJ before ->
//     after, certified (exact) after, hex/tet volume, Hausdorff (relative, accurate) before ->
//     after, unfixed reasons, CPU seconds of the pipeline and of the stage (optimize_hex_mesh +
//     check_hex_mesh of its result, as run_pipeline runs it), stage share.
//   bench_optimize --coarsest [--targets bench/RESULTS-pipeline.md] [...]
//     The same at the coarsest valid target N of each file, read from the "ours" N column of
//     section 2 of RESULTS-pipeline.md; --scale F multiplies it (the paper's 1.5x and 2x).
//   bench_optimize --scaling [--files S] [--sizes 1000,10000,100000]
//     Stage cost against hex count on one model's meshes at growing N.
//   bench_optimize --synthetic [--sizes 1000,10000,100000]
//     Stage cost against hex count without the pipeline: an n^3 grid of a cube (n^3 ~ size)
//     with every interior vertex jittered by up to 0.3 h and one interior vertex in a thousand
//     pushed by 0.9 h (inverted hexes), against the cube's own boundary (surface_reference_of).
//
// Times are process CPU seconds (std::clock; the machine is shared, wall time is noisy) and
// wall seconds; nothing is asserted: this prints tables.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "optimize/optimize.h"
#include "pipeline/pipeline.h"

namespace fs = std::filesystem;
using namespace hexquant;
using Json = nlohmann::ordered_json;

namespace {

double cpu_seconds() {
  return static_cast<double>(std::clock()) / CLOCKS_PER_SEC;
}

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string short_name(const std::string& rel) {
  std::string s = fs::path(rel).stem().string();
  if (s.size() > 3 && s.substr(s.size() - 3) == "_MC") s.resize(s.size() - 3);
  if (s.size() > 30) s = s.substr(0, 4) + ".." + s.substr(s.size() - 24);
  return s;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string cell;
  while (std::getline(ss, cell, sep)) out.push_back(cell);
  return out;
}

std::string trim(std::string s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  std::size_t i = 0;
  while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
  return s.substr(i);
}

struct Config {
  double hexes = 1000;
  double scale = 1;  // --coarsest: multiplies the coarsest N (paper Sec. 7.1: 1.5x, 2x)
  std::string walls = "stored";
  std::vector<std::string> files;
  std::string json, targets = "bench/RESULTS-pipeline.md";
  bool coarsest = false, scaling = false, synthetic = false, verbose = false;
  std::vector<double> sizes{1000, 10000, 100000};
};

std::vector<std::string> dataset(const Config& c) {
  const fs::path root = fs::path(HEXQUANT_DATA_DIR) / "mc3d-samples";
  std::vector<std::string> out;
  if (!fs::exists(root)) return out;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (e.path().extension() != ".hexex") continue;
    const std::string rel = fs::relative(e.path(), HEXQUANT_DATA_DIR).string();
    bool keep = c.files.empty();
    for (const auto& f : c.files) keep = keep || rel.find(f) != std::string::npos;
    if (keep) out.push_back(rel);
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// "ours" N of RESULTS-pipeline.md section 2 per short file name.
std::map<std::string, double> coarsest_targets(const std::string& path) {
  std::map<std::string, double> t;
  std::ifstream in(path);
  std::string line;
  bool section = false;
  while (std::getline(in, line)) {
    if (line.rfind("## 2.", 0) == 0) section = true;
    if (!section || line.find('|') == std::string::npos) continue;
    const auto cells = split(line, '|');
    // file | paper round N ev sec | paper ours N ev sec | model
    if (cells.size() < 3) continue;
    const std::string name = trim(cells[0]);
    std::istringstream ours(cells[2]);
    std::string paper, hexes, n;
    if (!(ours >> paper >> hexes >> n)) continue;
    char* end = nullptr;
    const double v = std::strtod(n.c_str(), &end);
    if (end != n.c_str() && v > 0) t[name] = v;
  }
  return t;
}

struct Row {
  std::string name, walls;
  double target = 0;
  bool ran = false;
  std::string failed;
  int hexes = 0;
  GeometryStats before, after;
  int unfixed = 0;
  std::map<std::string, int> reasons;
  bool checks_pass = false;
  double pipeline_cpu = 0, stage_cpu = 0, stage_wall = 0;
};

Row run_file(const std::string& rel, double n, bool traced, const Config& c) {
  Row row;
  row.name = short_name(rel);
  row.walls = traced ? "traced" : "stored";
  auto pm = load_param_mesh((fs::path(HEXQUANT_DATA_DIR) / rel).string());
  if (!pm) {
    row.failed = "read: " + pm.error().message;
    return row;
  }
  PipelineOptions po;
  po.target_hexes = n;
  po.walls_from_input = !traced;
  po.optimize = false;
  if (c.verbose) po.logger = Logger::stderr_logger(LogLevel::Info);
  const double c0 = cpu_seconds();
  auto r = run_pipeline(std::move(*pm), po);
  row.pipeline_cpu = cpu_seconds() - c0;
  if (!r || !r->ok() || !r->mesh) {
    row.failed = !r ? r.error().message : (r->failed_stage + ": " + r->verdict);
    return row;
  }
  row.hexes = r->mesh->n_hexes();
  const ParamMesh& map = r->igm->map;
  const ParamAnalysis pa = analyze(map);
  // As the pipeline runs the stage: optimize without its own Hausdorff measurement, then the
  // extract checks (with the accurate Hausdorff distance) of the result.
  OptimizeOptions oo;
  oo.hausdorff = false;
  if (c.verbose) oo.logger = Logger::stderr_logger(LogLevel::Verbose);
  Stopwatch sw;
  const double c1 = cpu_seconds();
  auto opt = optimize_hex_mesh(*r->mesh, surface_reference(map, pa), oo);
  if (!opt) {
    row.failed = "optimize: " + opt.error().message;
    return row;
  }
  const HexMeshReport check = check_hex_mesh(opt->mesh, *r->reference);
  row.stage_cpu = cpu_seconds() - c1;
  row.stage_wall = sw.seconds();
  row.ran = true;
  row.before = opt->report.before;
  row.after = opt->report.after;
  row.before.hausdorff_relative = r->mesh_report->hausdorff_relative;
  row.after.hausdorff_relative = check.hausdorff_relative;
  row.unfixed = static_cast<int>(opt->report.unfixed.size());
  for (const auto& u : opt->report.unfixed) ++row.reasons[u.reason];
  row.checks_pass = check.valid_mesh;
  return row;
}

void print_rows(const std::vector<Row>& rows, const std::string& title) {
  std::printf("%s\n\n", title.c_str());
  std::printf(
      "%-30s %6s %8s %6s | %9s | %15s | %15s | %6s | %13s | %15s | %5s | %7s %7s %6s | %s\n",
      "file", "walls", "N", "hexes", "nonpos", "min SJ", "mean SJ", "cert", "hex/tet vol",
      "Hausdorff rel", "chk", "pipe", "stage", "share", "unfixed");
  for (const Row& r : rows) {
    if (!r.ran) {
      std::printf("%-30s %6s %8.3g %6s | %s\n", r.name.c_str(), r.walls.c_str(), r.target, "-",
                  r.failed.c_str());
      continue;
    }
    std::string reasons;
    for (const auto& [k, v] : r.reasons)
      reasons += (reasons.empty() ? "" : ",") + k + ":" + std::to_string(v);
    std::printf(
        "%-30s %6s %8.3g %6d | %4d->%-3d | %6.3f->%6.3f | %6.4f->%6.4f | %6d | %6.4f->%6.4f | "
        "%7.5f->%7.5f | %5s | %7.2f %7.3f %5.1f%% | %s\n",
        r.name.c_str(), r.walls.c_str(), r.target, r.hexes, r.before.quality.nonpositive,
        r.after.quality.nonpositive, r.before.quality.min_sj, r.after.quality.min_sj,
        r.before.quality.mean_sj, r.after.quality.mean_sj, r.after.certified, r.before.volume_ratio,
        r.after.volume_ratio, r.before.hausdorff_relative, r.after.hausdorff_relative,
        r.checks_pass ? "pass" : "FAIL", r.pipeline_cpu, r.stage_cpu,
        100 * r.stage_cpu / (r.pipeline_cpu + r.stage_cpu), reasons.c_str());
  }
  int ran = 0, pos_before = 0, pos_after = 0, mean_drop = 0, vol_bad = 0, checks = 0;
  int vol_lower = 0, hd_higher = 0;
  std::string vol_lower_files;
  std::vector<double> shares;
  for (const Row& r : rows) {
    if (!r.ran) continue;
    ++ran;
    pos_before += r.before.quality.nonpositive == 0;
    pos_after += r.after.quality.nonpositive == 0;
    mean_drop += r.after.quality.mean_sj < r.before.quality.mean_sj - 0.01;
    vol_bad += std::fabs(r.after.volume_ratio - 1) > 0.01;
    if (r.after.volume_ratio < r.before.volume_ratio - 1e-4) {
      ++vol_lower;
      vol_lower_files += " " + r.name;
    }
    hd_higher += r.after.hausdorff_relative > 1.01 * r.before.hausdorff_relative + 1e-12;
    checks += r.checks_pass;
    shares.push_back(r.stage_cpu / (r.pipeline_cpu + r.stage_cpu));
  }
  std::printf(
      "\nruns: %zu, meshes: %d; all hexes positive: before %d, after %d; mean SJ lower by "
      "> 0.01: %d; |hex/tet volume - 1| > 1%%: %d; hex/tet volume lower after: %d%s; "
      "Hausdorff higher after (> 1%%): %d; structural checks pass: %d; median stage share of "
      "CPU time %.1f%%\n\n",
      rows.size(), ran, pos_before, pos_after, mean_drop, vol_bad, vol_lower,
      vol_lower_files.c_str(), hd_higher, checks, 100 * median(shares));
}

Json row_json(const Row& r) {
  auto g = [](const GeometryStats& s) {
    return Json{{"nonpositive", s.quality.nonpositive},
                {"min_sj", s.quality.min_sj},
                {"mean_sj", s.quality.mean_sj},
                {"min_sj_centre", s.quality.min_sj_centre},
                {"certified", s.certified},
                {"volume_ratio", s.volume_ratio},
                {"hausdorff_relative", s.hausdorff_relative}};
  };
  Json j{{"file", r.name},
         {"walls", r.walls},
         {"ran", r.ran},
         {"failed", r.failed},
         {"hexes", r.hexes}};
  if (r.ran) {
    j["before"] = g(r.before);
    j["after"] = g(r.after);
    j["unfixed"] = r.unfixed;
    j["checks_pass"] = r.checks_pass;
    j["pipeline_cpu"] = r.pipeline_cpu;
    j["stage_cpu"] = r.stage_cpu;
    j["stage_wall"] = r.stage_wall;
  }
  return j;
}

void scaling(const Config& c) {
  const auto files = dataset(c);
  if (files.empty()) return;
  std::printf("stage cost vs hex count (%s)\n\n%8s %8s %10s %10s %12s %9s\n",
              short_name(files[0]).c_str(), "N", "hexes", "stage cpu", "stage wall", "us/hex (cpu)",
              "nonpos");
  std::vector<std::pair<double, double>> pts;
  for (double n : c.sizes) {
    const Row r = run_file(files[0], n, c.walls == "traced", c);
    if (!r.ran) {
      std::printf("%8.0f failed: %s\n", n, r.failed.c_str());
      continue;
    }
    std::printf("%8.0f %8d %10.3f %10.3f %12.1f %4d->%d\n", n, r.hexes, r.stage_cpu, r.stage_wall,
                1e6 * r.stage_cpu / r.hexes, r.before.quality.nonpositive,
                r.after.quality.nonpositive);
    pts.push_back({std::log(static_cast<double>(r.hexes)), std::log(r.stage_cpu)});
  }
  if (pts.size() >= 2) {
    const double k =
        (pts.back().second - pts.front().second) / (pts.back().first - pts.front().first);
    std::printf("\ngrowth exponent (log cpu / log hexes, first to last): %.2f\n", k);
  }
}

/// n^3 cubes of edge 1, VTK corner order.
HexMesh cube_grid(int n) {
  HexMesh m;
  auto id = [n](int i, int j, int k) { return i + (n + 1) * (j + (n + 1) * k); };
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) m.vertices.push_back({1.0 * i, 1.0 * j, 1.0 * k});
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        m.hexes.push_back({id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k), id(i, j + 1, k),
                           id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1),
                           id(i, j + 1, k + 1)});
  return m;
}

void synthetic(const Config& c) {
  std::printf(
      "stage cost vs hex count (synthetic: jittered cube grid, 1 in 1000 interior vertices "
      "pushed by 0.9 h)\n\n%8s %8s %10s %10s %12s %9s %9s\n",
      "n", "hexes", "stage cpu", "stage wall", "us/hex (cpu)", "nonpos", "min SJ");
  std::vector<std::pair<double, double>> pts;
  for (double size : c.sizes) {
    const int n = std::max(2, static_cast<int>(std::lround(std::cbrt(size))));
    const HexMesh grid = cube_grid(n);
    const SurfaceReference ref = surface_reference_of(grid);
    HexMesh m = grid;
    std::uint64_t state = 12345;  // fixed LCG: the same mesh every run
    auto unit = [&state] {
      state = state * 6364136223846793005ULL + 1442695040888963407ULL;
      return static_cast<double>(state >> 11) / 9007199254740992.0 * 2 - 1;  // [-1, 1)
    };
    int k = 0;
    for (Vec3d& p : m.vertices) {
      const bool interior = p[0] > 0 && p[0] < n && p[1] > 0 && p[1] < n && p[2] > 0 && p[2] < n;
      if (!interior) continue;
      const double amp = (++k % 1000 == 0) ? 0.9 : 0.3;
      p += Vec3d{amp * unit(), amp * unit(), amp * unit()};
    }
    OptimizeOptions oo;
    oo.hausdorff = false;
    if (c.verbose) oo.logger = Logger::stderr_logger(LogLevel::Verbose);
    Stopwatch sw;
    const double c0 = cpu_seconds();
    auto r = optimize_hex_mesh(m, ref, oo);
    const double cpu = cpu_seconds() - c0;
    if (!r) {
      std::printf("%8d failed: %s\n", n, r.error().message.c_str());
      continue;
    }
    std::printf("%8d %8d %10.3f %10.3f %12.1f %4d->%-4d %9.3f\n", n, m.n_hexes(), cpu, sw.seconds(),
                1e6 * cpu / m.n_hexes(), r->report.before.quality.nonpositive,
                r->report.after.quality.nonpositive, r->report.after.quality.min_sj);
    if (c.verbose) {
      std::string phases = "  phases (wall s):";
      for (const auto& [name, sec] : r->report.seconds)
        phases += " " + name + " " + std::to_string(sec);
      std::printf("%s\n", phases.c_str());
    }
    pts.push_back({std::log(static_cast<double>(m.n_hexes())), std::log(cpu)});
  }
  if (pts.size() >= 2) {
    std::printf("\ngrowth exponents (log cpu / log hexes):");
    for (std::size_t i = 1; i < pts.size(); ++i)
      std::printf(" %.2f", (pts[i].second - pts[i - 1].second) / (pts[i].first - pts[i - 1].first));
    std::printf("\n");
  }
}

}  // namespace

int main(int argc, char** argv) {
  Config c;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string { return i + 1 < argc ? argv[++i] : ""; };
    if (a == "--hexes")
      c.hexes = std::atof(next().c_str());
    else if (a == "--walls")
      c.walls = next();
    else if (a == "--files")
      c.files = split(next(), ',');
    else if (a == "--json")
      c.json = next();
    else if (a == "--coarsest")
      c.coarsest = true;
    else if (a == "--scale")
      c.scale = std::atof(next().c_str());
    else if (a == "--targets")
      c.targets = next();
    else if (a == "--scaling")
      c.scaling = true;
    else if (a == "--synthetic")
      c.synthetic = true;
    else if (a == "--sizes") {
      c.sizes.clear();
      for (const auto& s : split(next(), ',')) c.sizes.push_back(std::atof(s.c_str()));
    } else if (a == "-v")
      c.verbose = true;
    else {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      return 64;
    }
  }
  if (c.scaling) {
    scaling(c);
    return 0;
  }
  if (c.synthetic) {
    synthetic(c);
    return 0;
  }
  const auto files = dataset(c);
  std::map<std::string, double> targets;
  if (c.coarsest) targets = coarsest_targets(c.targets);
  std::vector<Row> rows;
  Json all = Json::array();
  for (const auto& rel : files) {
    double n = c.hexes;
    if (c.coarsest) {
      const auto it = targets.find(short_name(rel));
      if (it == targets.end()) {
        std::fprintf(stderr, "%s: no coarsest target in %s\n", rel.c_str(), c.targets.c_str());
        continue;
      }
      n = c.scale * it->second;
    }
    for (bool traced : {false, true}) {
      if ((traced && c.walls == "stored") || (!traced && c.walls == "traced")) continue;
      // RESULTS-pipeline.md predates the change of the map's energy target (commit 228874e):
      // where its coarsest N no longer gives a valid map, step up by 15 % (at most 6 times).
      double used = n;
      Row row = run_file(rel, used, traced, c);
      for (int k = 0; c.coarsest && !row.ran && k < 6; ++k) {
        used *= 1.15;
        row = run_file(rel, used, traced, c);
      }
      row.target = used;
      rows.push_back(row);
      all.push_back(row_json(rows.back()));
      all.back()["target"] = used;
      const Row& d = rows.back();  // streamed, so a run cut short still leaves its rows
      std::fprintf(stderr,
                   "%s %s done: N %.4g hexes %d nonpos %d->%d min SJ %.3f->%.3f mean SJ "
                   "%.4f->%.4f vol %.4f->%.4f H %.5f->%.5f checks %s pipe %.2f stage %.3f %s\n",
                   d.name.c_str(), d.walls.c_str(), d.target, d.hexes, d.before.quality.nonpositive,
                   d.after.quality.nonpositive, d.before.quality.min_sj, d.after.quality.min_sj,
                   d.before.quality.mean_sj, d.after.quality.mean_sj, d.before.volume_ratio,
                   d.after.volume_ratio, d.before.hausdorff_relative, d.after.hausdorff_relative,
                   d.checks_pass ? "pass" : "FAIL", d.pipeline_cpu, d.stage_cpu, d.failed.c_str());
    }
  }
  char title[256];
  std::snprintf(title, sizeof title, "hex geometry stage at %s, walls %s",
                c.coarsest ? (std::to_string(c.scale).substr(0, 4) +
                              " x the coarsest valid N (RESULTS-pipeline.md section 2)")
                                 .c_str()
                           : ("N = " + std::to_string(c.hexes)).c_str(),
                c.walls.c_str());
  print_rows(rows, title);
  if (!c.json.empty()) std::ofstream(c.json) << all.dump(1) << "\n";
  return 0;
}
