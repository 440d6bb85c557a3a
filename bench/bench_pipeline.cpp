// SPDX-License-Identifier: MIT
// Benchmark of the whole method (src/pipeline run_pipeline): our quantizer (qgp: quantization of
// the motorcycle complex) next to the rounding baseline, per dataset file.
//
//   bench_pipeline [--hexes N] [--files S1,S2,..] [--quick] [--range positive|nonnegative|integer]
//                  [--traced] [--stiffening K] [--barrier-iterations K] [--time-limit S]
//                  [--json FILE] [-v]
//     Default mode: every file at the same target N (default 1000), both quantizers: hexes,
//     valid (PipelineResult::ok()), failed stage, min/mean scaled Jacobian, negative-SJ hexes,
//     wall seconds per stage and total. Footer: medians, ratio, valid counts, ms per arc.
//   bench_pipeline --coarsest [--lo L] [--hi H] [--tolerance T] [--max-evals K]
//                  [--only qgp|rounding] [...]
//     Paper Table 2 columns: per file and quantizer the coarsest target N in [lo, hi] whose
//     integer-grid map is valid (extract = false; binary search in log N, find_coarsest_valid),
//     with the hex count obtained at that N, next to the paper's numbers. Failing evaluations
//     dominate the cost (the injectivity barrier runs to its limit): the full set took ~25 min
//     with --barrier-iterations 5 --max-evals 8 (bench/RESULTS-pipeline.md), > 1 h with defaults.
//
// Files: all *.hexex under ../shared/data/mc3d-samples; --files keeps those whose path relative
// to the data directory contains one of the comma-separated substrings; --quick keeps the 8
// smallest files (by file size). Walls: the MC is built from the walls stored in the file unless
// --traced (then it is traced from the seamless map).
//
// Paper anchors (../shared/data/paper_anchors.csv, columns path, table_model_name, ..., t2_SJr,
// t2_SJq, t2_round_hexes, t2_ours_hexes): a row belongs to a file when its `path` column equals
// the file's path relative to the data directory (the CSV names each model's file explicitly);
// if no path matches, a row whose path has the same file name is used. Files without a row
// show "-".
//
// Times are wall clock (the machine is shared: compare ratios, not absolute values); "cpu" is
// the process CPU time of the run. Nothing is asserted: this prints tables.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "pipeline/pipeline.h"
#include "seamless/seamless.h"

namespace fs = std::filesystem;
using namespace hexquant;
using Json = nlohmann::ordered_json;

namespace {

const char* const kStages[] = {"sanitize", "complex", "quantize", "path_constraints",
                               "igm",      "extract", "check"};

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double cpu_seconds() {
  return static_cast<double>(std::clock()) / CLOCKS_PER_SEC;
}

std::string short_name(const std::string& rel) {
  std::string s = fs::path(rel).stem().string();
  if (s.size() > 3 && s.substr(s.size() - 3) == "_MC") s.resize(s.size() - 3);
  // Keep the year of the metamesh-guided-hexalab names and the model name at their end.
  if (s.size() > 30) s = s.substr(0, 4) + ".." + s.substr(s.size() - 24);
  return s;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string cell;
  while (std::getline(ss, cell, sep)) {
    if (!cell.empty() && cell.back() == '\r') cell.pop_back();  // CRLF files
    if (!cell.empty()) out.push_back(cell);
  }
  return out;
}

struct Anchor {
  std::string model;
  std::string sj_round, sj_ours, round_hexes, ours_hexes;
};

// CSV columns are located by header name, not by position.
std::map<std::string, Anchor> read_anchors(const std::string& dir) {
  std::map<std::string, Anchor> out;
  std::ifstream in(dir + "/paper_anchors.csv");
  std::string line;
  if (!std::getline(in, line)) return out;
  const std::vector<std::string> header = split(line, ',');
  auto col = [&](const char* name) {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  };
  const int c_path = col("path"), c_model = col("table_model_name"), c_sjr = col("t2_SJr"),
            c_sjq = col("t2_SJq"), c_round = col("t2_round_hexes"), c_ours = col("t2_ours_hexes");
  if (c_path < 0) return out;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) f.push_back(cell);
    auto get = [&](int c) { return c >= 0 && c < static_cast<int>(f.size()) ? f[c] : "-"; };
    out[get(c_path)] = {get(c_model), get(c_sjr), get(c_sjq), get(c_round), get(c_ours)};
  }
  return out;
}

const Anchor* find_anchor(const std::map<std::string, Anchor>& anchors, const std::string& rel) {
  if (const auto it = anchors.find(rel); it != anchors.end()) return &it->second;
  const std::string name = fs::path(rel).filename().string();
  for (const auto& [path, a] : anchors)
    if (fs::path(path).filename().string() == name) return &a;
  return nullptr;
}

struct Config {
  std::string dir = HEXQUANT_DATA_DIR;
  double hexes = 1000;
  std::vector<std::string> files;
  bool quick = false, traced = false, coarsest = false;
  ArcRange range = ArcRange::Integer;
  int stiffening = -1, barrier_iterations = -1;
  double time_limit = 300;
  double lo = 1, hi = 20000, tolerance = 0.05;
  int max_evals = 10;
  std::string json;
  std::string only;  // --coarsest: search for this quantizer only ("qgp" or "rounding")
  bool verbose = false;
};

PipelineOptions pipeline_options(const Config& c, Quantizer q) {
  PipelineOptions o;
  o.quantizer = q;
  o.target_hexes = c.hexes;
  o.range = c.range;
  o.walls_from_input = !c.traced;
  o.quantize_time_limit = c.time_limit;
  if (c.stiffening >= 0) o.injectivity.stiffening_iterations = c.stiffening;
  if (c.barrier_iterations >= 0) o.injectivity.untangle_rounds = c.barrier_iterations;
  if (c.verbose) o.logger = Logger::stderr_logger(LogLevel::Info);
  return o;
}

// What one run_pipeline call gave (the meshes themselves are dropped).
struct Run {
  bool ran = false;  // run_pipeline returned a result (not an Error)
  std::string error, failed_stage, verdict;
  bool ok = false;
  std::int64_t hexes = -1;  // hex mesh size if extracted, else the quantized / rounded volume
  bool has_quality = false;
  double min_sj = 0, mean_sj = 0;
  int negative = 0, arcs = 0, tets = 0, inverted_before = 0, inverted = 0;
  std::map<std::string, double> stage;
  double seconds = 0, cpu = 0;
};

Run run_once(const ParamMesh& pm, const PipelineOptions& o) {
  Run r;
  const double c0 = cpu_seconds();
  Stopwatch sw;
  auto res = run_pipeline(pm, o);
  r.seconds = sw.seconds();
  r.cpu = cpu_seconds() - c0;
  if (!res) {
    r.error = res.error().message;
    r.failed_stage = "error";
    return r;
  }
  r.ran = true;
  r.ok = res->ok();
  r.failed_stage = res->failed_stage;
  r.verdict = res->verdict;
  r.hexes = res->mesh ? res->mesh->n_hexes() : res->quantized_hexes();
  if (res->mesh_report) {
    r.has_quality = true;
    r.min_sj = res->mesh_report->quality.min_sj;
    r.mean_sj = res->mesh_report->quality.mean_sj;
    r.negative = res->mesh_report->quality.negative;
  }
  if (res->igm) {
    r.inverted_before = res->igm->report.inverted_tets_before;
    r.inverted = res->igm->report.inverted_tets;
  }
  r.arcs = res->arcs;
  r.tets = res->tets;
  for (const PipelineStage& s : res->stages) r.stage[s.name] += s.seconds;
  r.seconds = res->seconds;
  return r;
}

Json run_json(const Run& r) {
  Json j;
  j["ok"] = r.ok;
  j["failed_stage"] = r.failed_stage;
  j["verdict"] = r.ran ? r.verdict : r.error;
  j["hexes"] = r.hexes;
  j["min_scaled_jacobian"] = r.has_quality ? Json(r.min_sj) : Json(nullptr);
  j["mean_scaled_jacobian"] = r.has_quality ? Json(r.mean_sj) : Json(nullptr);
  j["negative_jacobian_hexes"] = r.has_quality ? Json(r.negative) : Json(nullptr);
  j["tets"] = r.tets;
  j["arcs"] = r.arcs;
  j["inverted_tets_before_repair"] = r.inverted_before;
  j["inverted_tets"] = r.inverted;
  Json st = Json::object();
  for (const auto& [k, v] : r.stage) st[k] = v;
  j["stage_seconds"] = st;
  j["seconds"] = r.seconds;
  j["cpu_seconds"] = r.cpu;
  return j;
}

std::string valid_cell(const Run& r) {
  return r.ok ? "yes" : "NO";
}
std::string stage_cell(const Run& r) {
  return r.failed_stage.empty() ? "-" : r.failed_stage;
}
std::string hexes_cell(std::int64_t h) {
  return h >= 0 ? std::to_string(h) : "-";
}

// ---------------------------------------------------------------------------------------------
// Mode 1: both quantizers at the same N.

int run_same_n(const Config& c, const std::vector<std::string>& files, Json& json) {
  const Quantizer qs[2] = {Quantizer::Qgp, Quantizer::Rounding};
  struct FileRow {
    std::string rel;
    int input_tets = 0;
    Run run[2];
  };
  std::vector<FileRow> rows;
  for (const std::string& rel : files) {
    auto pm = load_param_mesh(c.dir + "/" + rel);
    FileRow row;
    row.rel = rel;
    if (!pm) {
      std::fprintf(stderr, "%s: %s\n", rel.c_str(), pm.error().message.c_str());
      row.run[0].error = row.run[1].error = pm.error().message;
      row.run[0].failed_stage = row.run[1].failed_stage = "read";
      rows.push_back(std::move(row));
      continue;
    }
    row.input_tets = pm->mesh.n_tets();
    for (int k = 0; k < 2; ++k) {
      std::fprintf(stderr, "[%zu/%zu] %s %s ...", rows.size() + 1, files.size(),
                   short_name(rel).c_str(), to_string(qs[k]));
      std::fflush(stderr);
      row.run[k] = run_once(*pm, pipeline_options(c, qs[k]));
      const Run& r = row.run[k];
      std::fprintf(stderr, " %s%s, %s hexes, %.1f s%s%s\n", r.ok ? "ok" : "FAILED at ",
                   r.ok ? "" : r.failed_stage.c_str(), hexes_cell(r.hexes).c_str(), r.seconds,
                   r.ok ? "" : ": ", r.ok ? "" : (r.ran ? r.verdict : r.error).c_str());
    }
    rows.push_back(std::move(row));
  }

  std::printf(
      "pipeline at N = %g, range %s, walls %s (wall seconds; sj = 8-corner scaled "
      "Jacobian of the extracted hex mesh)\n\n",
      c.hexes, to_string(c.range), c.traced ? "traced" : "from the input");
  // Table 1a: the two quantizers side by side.
  std::printf("%-30s %5s | %-47s | %-47s | %6s\n", "", "", "qgp (ours)", "rounding", "");
  std::printf("%-30s %5s | %6s %5s %-7s %6s %6s %4s %7s | %6s %5s %-7s %6s %6s %4s %7s | %6s\n",
              "file", "tets", "hexes", "valid", "failed", "minSJ", "meanSJ", "neg", "total",
              "hexes", "valid", "failed", "minSJ", "meanSJ", "neg", "total", "q/r");
  auto q_cells = [](const Run& r) {
    char buf[128];
    if (r.has_quality)
      std::snprintf(buf, sizeof buf, "%6s %5s %-7s %6.3f %6.3f %4d %7.2f",
                    hexes_cell(r.hexes).c_str(), valid_cell(r).c_str(), stage_cell(r).c_str(),
                    r.min_sj, r.mean_sj, r.negative, r.seconds);
    else
      std::snprintf(buf, sizeof buf, "%6s %5s %-7s %6s %6s %4s %7.2f", hexes_cell(r.hexes).c_str(),
                    valid_cell(r).c_str(), stage_cell(r).c_str(), "-", "-", "-", r.seconds);
    return std::string(buf);
  };
  for (const FileRow& row : rows) {
    const double ratio = row.run[1].seconds > 0 ? row.run[0].seconds / row.run[1].seconds : 0;
    std::printf("%-30s %5d | %s | %s | %6.2f\n", short_name(row.rel).c_str(), row.input_tets,
                q_cells(row.run[0]).c_str(), q_cells(row.run[1]).c_str(), ratio);
  }
  // Table 1b: seconds per stage.
  std::printf("\nseconds per stage\n%-30s %-8s", "file", "quant.");
  for (const char* s : kStages) std::printf(" %8.8s", s);
  std::printf(" %8s %8s\n", "total", "cpu");
  for (const FileRow& row : rows) {
    for (int k = 0; k < 2; ++k) {
      const Run& r = row.run[k];
      std::printf("%-30s %-8s", k == 0 ? short_name(row.rel).c_str() : "", to_string(qs[k]));
      for (const char* s : kStages) {
        const auto it = r.stage.find(s);
        if (it == r.stage.end())
          std::printf(" %8s", "-");
        else
          std::printf(" %8.3f", it->second);
      }
      std::printf(" %8.2f %8.2f\n", r.seconds, r.cpu);
    }
  }
  // Footer.
  std::vector<double> total[2], ratios, ms_per_arc;
  int valid[2] = {0, 0}, both_valid = 0;
  std::map<std::string, int> failures[2];
  for (const FileRow& row : rows) {
    for (int k = 0; k < 2; ++k) {
      const Run& r = row.run[k];
      if (r.ran) total[k].push_back(r.seconds);
      valid[k] += r.ok;
      if (!r.ok) ++failures[k][r.failed_stage];
    }
    both_valid += row.run[0].ok && row.run[1].ok;
    if (row.run[0].ran && row.run[1].ran && row.run[1].seconds > 0)
      ratios.push_back(row.run[0].seconds / row.run[1].seconds);
    const auto q = row.run[0].stage.find("quantize");
    if (q != row.run[0].stage.end() && row.run[0].arcs > 0)
      ms_per_arc.push_back(1000 * q->second / row.run[0].arcs);
  }
  auto failure_list = [](const std::map<std::string, int>& m) {
    std::string s;
    for (const auto& [k, v] : m) s += (s.empty() ? "" : ", ") + k + " " + std::to_string(v);
    return s.empty() ? std::string("none") : s;
  };
  std::printf("\nfiles: %zu; valid: qgp %d / %zu, rounding %d / %zu, both %d\n", rows.size(),
              valid[0], rows.size(), valid[1], rows.size(), both_valid);
  std::printf("failed stages: qgp: %s; rounding: %s\n", failure_list(failures[0]).c_str(),
              failure_list(failures[1]).c_str());
  std::printf("median total seconds: qgp %.2f, rounding %.2f; median ratio qgp/rounding %.2f\n",
              median(total[0]), median(total[1]), median(ratios));
  std::printf("median ms per arc in the quantize stage (qgp): %.2f\n", median(ms_per_arc));

  Json jf = Json::array();
  for (const FileRow& row : rows) {
    Json e;
    e["file"] = row.rel;
    e["input_tets"] = row.input_tets;
    e["qgp"] = run_json(row.run[0]);
    e["rounding"] = run_json(row.run[1]);
    jf.push_back(std::move(e));
  }
  json["files"] = std::move(jf);
  json["summary"] = {{"files", rows.size()},
                     {"valid_qgp", valid[0]},
                     {"valid_rounding", valid[1]},
                     {"median_seconds_qgp", median(total[0])},
                     {"median_seconds_rounding", median(total[1])},
                     {"median_ratio_qgp_over_rounding", median(ratios)},
                     {"median_quantize_ms_per_arc", median(ms_per_arc)}};
  return 0;
}

// ---------------------------------------------------------------------------------------------
// Mode 2: coarsest valid N per quantizer (paper Table 2).

struct Coarsest {
  double target = 0;        // smallest valid target found (0: none valid in [lo, hi])
  std::int64_t hexes = -1;  // hex count of the map at that target
  int evaluations = 0;
  double seconds = 0;
  Json probes = Json::array();
};

Coarsest coarsest_for(const ParamMesh& pm, const Config& c, Quantizer q, const std::string& name) {
  PipelineOptions o = pipeline_options(c, q);
  o.extract = false;  // a valid integer-grid map is the criterion
  // The input is sanitized once by the caller (the sanitizer's result does not depend on N).
  o.sanitize = false;
  std::map<double, std::int64_t> hexes_at;
  Coarsest out;
  Stopwatch sw;
  const CoarsestSearch s = find_coarsest_valid(
      [&](double n) -> Result<bool> {
        o.target_hexes = n;
        const Run r = run_once(pm, o);
        hexes_at[n] = r.hexes;
        out.probes.push_back({{"target", n},
                              {"valid", r.ok},
                              {"hexes", r.hexes},
                              {"failed_stage", r.failed_stage},
                              {"verdict", r.ran ? r.verdict : r.error},
                              {"seconds", r.seconds}});
        std::fprintf(stderr, "  %s %s N=%.4g: %s, %s hexes, %.1f s\n", name.c_str(), to_string(q),
                     n, r.ok ? "valid" : ("invalid (" + r.failed_stage + ")").c_str(),
                     hexes_cell(r.hexes).c_str(), r.seconds);
        return r.ok;
      },
      c.lo, c.hi, c.tolerance, c.max_evals);
  out.target = s.hexes;
  out.evaluations = s.evaluations;
  out.hexes = s.hexes > 0 ? hexes_at[s.hexes] : -1;
  out.seconds = sw.seconds();
  return out;
}

int run_coarsest(const Config& c, const std::vector<std::string>& files, Json& json) {
  const auto anchors = read_anchors(c.dir);
  struct FileRow {
    std::string rel;
    const Anchor* anchor = nullptr;
    std::string error;
    Coarsest round, ours;
  };
  std::vector<FileRow> rows;
  Stopwatch all;
  for (const std::string& rel : files) {
    FileRow row;
    row.rel = rel;
    row.anchor = find_anchor(anchors, rel);
    std::fprintf(stderr, "[%zu/%zu] %s (%.0f s so far)\n", rows.size() + 1, files.size(),
                 short_name(rel).c_str(), all.seconds());
    auto pm = load_param_mesh(c.dir + "/" + rel);
    if (!pm) row.error = pm.error().message;
    if (pm) {
      if (auto s = ensure_truly_seamless(*pm); !s) row.error = s.error().message;
    }
    if (!row.error.empty()) {
      std::fprintf(stderr, "%s: %s\n", rel.c_str(), row.error.c_str());
      rows.push_back(std::move(row));
      continue;
    }
    if (c.only != "qgp") row.round = coarsest_for(*pm, c, Quantizer::Rounding, short_name(rel));
    if (c.only != "rounding") row.ours = coarsest_for(*pm, c, Quantizer::Qgp, short_name(rel));
    rows.push_back(std::move(row));
  }

  std::printf(
      "coarsest valid integer-grid map per quantizer (paper Table 2), range %s, walls %s; "
      "binary search in log N over [%g, %g], tolerance %g, at most %d evaluations\n"
      "hexes = hex count of the map at the coarsest valid target N; paper = "
      "paper_anchors.csv t2_round_hexes / t2_ours_hexes\n\n",
      to_string(c.range), c.traced ? "traced" : "from the input", c.lo, c.hi, c.tolerance,
      c.max_evals);
  std::printf("%-30s | %6s %6s %8s %3s %6s | %6s %6s %8s %3s %6s | %s\n", "file", "paper", "round",
              "N", "ev", "sec", "paper", "ours", "N", "ev", "sec", "model (anchor row)");
  auto cells = [](const Coarsest& k, const std::string& paper) {
    char buf[96];
    if (k.target > 0)
      std::snprintf(buf, sizeof buf, "%6s %6lld %8.3g %3d %6.0f", paper.c_str(),
                    static_cast<long long>(k.hexes), k.target, k.evaluations, k.seconds);
    else
      std::snprintf(buf, sizeof buf, "%6s %6s %8s %3d %6.0f", paper.c_str(), "none", "-",
                    k.evaluations, k.seconds);
    return std::string(buf);
  };
  int found[2] = {0, 0}, lower_round = 0, lower_ours = 0, equal = 0, anchored = 0;
  int match[2] = {0, 0};
  std::vector<double> ratio;
  std::vector<std::string> surprises;
  for (const FileRow& row : rows) {
    if (!row.error.empty()) {
      std::printf("%-30s | error: %s\n", short_name(row.rel).c_str(), row.error.c_str());
      continue;
    }
    const std::string pr = row.anchor ? row.anchor->round_hexes : "-";
    const std::string po = row.anchor ? row.anchor->ours_hexes : "-";
    std::printf("%-30s | %s | %s | %s\n", short_name(row.rel).c_str(), cells(row.round, pr).c_str(),
                cells(row.ours, po).c_str(), row.anchor ? row.anchor->model.c_str() : "-");
    found[0] += row.round.target > 0;
    found[1] += row.ours.target > 0;
    if (row.anchor) {
      ++anchored;
      match[0] += row.round.target > 0 && std::to_string(row.round.hexes) == pr;
      match[1] += row.ours.target > 0 && std::to_string(row.ours.hexes) == po;
    }
    if (row.round.target > 0 && row.ours.target > 0) {
      ratio.push_back(static_cast<double>(row.round.hexes) /
                      std::max<std::int64_t>(1, row.ours.hexes));
      if (row.round.hexes < row.ours.hexes) {
        ++lower_round;
        surprises.push_back(short_name(row.rel) + ": rounding coarser (" +
                            std::to_string(row.round.hexes) + " < " +
                            std::to_string(row.ours.hexes) + ")");
      } else if (row.round.hexes > row.ours.hexes) {
        ++lower_ours;
      } else {
        ++equal;
      }
    }
    if (row.ours.evaluations > 0 && row.ours.target <= 0)
      surprises.push_back(short_name(row.rel) + ": ours never valid");
  }
  const std::size_t n = rows.size();
  std::printf("\nfiles: %zu; a valid map found: rounding %d, ours %d\n", n, found[0], found[1]);
  std::printf(
      "coarsest hex count: ours lower in %d files, rounding lower in %d, equal in %d; "
      "median ratio round/ours %.2f\n",
      lower_ours, lower_round, equal, median(ratio));
  std::printf("paper anchors: %d files with a row; exact matches: round %d, ours %d\n", anchored,
              match[0], match[1]);
  for (const std::string& s : surprises) std::printf("  note: %s\n", s.c_str());
  std::printf("total %.0f s\n", all.seconds());

  Json jf = Json::array();
  for (const FileRow& row : rows) {
    Json e;
    e["file"] = row.rel;
    if (!row.error.empty()) {
      e["error"] = row.error;
      jf.push_back(std::move(e));
      continue;
    }
    e["model"] = row.anchor ? Json(row.anchor->model) : Json(nullptr);
    for (int k = 0; k < 2; ++k) {
      const Coarsest& x = k == 0 ? row.round : row.ours;
      Json q;
      q["target"] = x.target > 0 ? Json(x.target) : Json(nullptr);
      q["hexes"] = x.target > 0 ? Json(x.hexes) : Json(nullptr);
      q["paper_hexes"] = row.anchor
                             ? Json(k == 0 ? row.anchor->round_hexes : row.anchor->ours_hexes)
                             : Json(nullptr);
      q["evaluations"] = x.evaluations;
      q["seconds"] = x.seconds;
      q["probes"] = x.probes;
      e[k == 0 ? "rounding" : "qgp"] = std::move(q);
    }
    jf.push_back(std::move(e));
  }
  json["files"] = std::move(jf);
  json["summary"] = {{"files", n},
                     {"found_rounding", found[0]},
                     {"found_qgp", found[1]},
                     {"ours_lower", lower_ours},
                     {"rounding_lower", lower_round},
                     {"equal", equal},
                     {"median_ratio_round_over_ours", median(ratio)},
                     {"seconds", all.seconds()}};
  return 0;
}

int usage() {
  std::fprintf(stderr,
               "usage: bench_pipeline [--hexes N] [--files S1,S2,..] [--quick] [--range "
               "positive|nonnegative|integer] [--traced] [--stiffening K] [--barrier-iterations K] "
               "[--time-limit S] [--coarsest [--lo L] [--hi H] [--tolerance T] [--max-evals K] "
               "[--only qgp|rounding]] "
               "[--json FILE] [-v] [--data DIR]\n");
  return 64;
}

}  // namespace

int main(int argc, char** argv) {
  Config c;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "bench_pipeline: %s needs a value\n", a.c_str());
        std::exit(usage());
      }
      return argv[++i];
    };
    if (a == "--hexes")
      c.hexes = std::atof(next().c_str());
    else if (a == "--files")
      c.files = split(next(), ',');
    else if (a == "--quick")
      c.quick = true;
    else if (a == "--traced")
      c.traced = true;
    else if (a == "--coarsest")
      c.coarsest = true;
    else if (a == "--stiffening")
      c.stiffening = std::atoi(next().c_str());
    else if (a == "--barrier-iterations")
      c.barrier_iterations = std::atoi(next().c_str());
    else if (a == "--time-limit")
      c.time_limit = std::atof(next().c_str());
    else if (a == "--lo")
      c.lo = std::atof(next().c_str());
    else if (a == "--hi")
      c.hi = std::atof(next().c_str());
    else if (a == "--tolerance")
      c.tolerance = std::atof(next().c_str());
    else if (a == "--max-evals")
      c.max_evals = std::atoi(next().c_str());
    else if (a == "--json")
      c.json = next();
    else if (a == "--only") {
      c.only = next();
      if (c.only != "qgp" && c.only != "rounding") return usage();
    } else if (a == "--data")
      c.dir = next();
    else if (a == "-v")
      c.verbose = true;
    else if (a == "--range") {
      const std::string r = next();
      if (r == "positive")
        c.range = ArcRange::Positive;
      else if (r == "nonnegative")
        c.range = ArcRange::NonNegative;
      else if (r == "integer")
        c.range = ArcRange::Integer;
      else
        return usage();
    } else {
      return usage();
    }
  }
  if (!(c.hexes > 0) || !(c.lo > 0) || !(c.hi >= c.lo) || !(c.tolerance > 0)) return usage();
  const fs::path root = fs::path(c.dir) / "mc3d-samples";
  if (!fs::is_directory(root)) {
    std::fprintf(stderr, "bench_pipeline: %s not found\n", root.c_str());
    return 6;
  }
  std::vector<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (e.path().extension() != ".hexex") continue;
    const std::string rel = fs::relative(e.path(), c.dir).string();
    bool keep = c.files.empty();
    for (const std::string& s : c.files) keep = keep || rel.find(s) != std::string::npos;
    if (keep) files.push_back(rel);
  }
  std::sort(files.begin(), files.end());
  if (c.quick && files.size() > 8) {
    // The 8 smallest files (file size tracks the tet count), listed in path order.
    std::vector<std::string> by_size = files;
    std::stable_sort(by_size.begin(), by_size.end(), [&](const auto& x, const auto& y) {
      return fs::file_size(c.dir + "/" + x) < fs::file_size(c.dir + "/" + y);
    });
    by_size.resize(8);
    std::sort(by_size.begin(), by_size.end());
    files = std::move(by_size);
  }
  if (files.empty()) {
    std::fprintf(stderr, "bench_pipeline: no input files selected\n");
    return 6;
  }

  Json json;
  json["mode"] = c.coarsest ? "coarsest" : "same_n";
  json["options"] = {{"hexes", c.hexes},
                     {"range", to_string(c.range)},
                     {"walls", c.traced ? "traced" : "input"},
                     {"stiffening", c.stiffening},
                     {"barrier_iterations", c.barrier_iterations},
                     {"lo", c.lo},
                     {"hi", c.hi},
                     {"tolerance", c.tolerance},
                     {"max_evaluations", c.max_evals}};
  const int rc = c.coarsest ? run_coarsest(c, files, json) : run_same_n(c, files, json);
  if (!c.json.empty()) {
    std::ofstream out(c.json);
    out << json.dump(2) << "\n";
    if (!out) {
      std::fprintf(stderr, "bench_pipeline: cannot write %s\n", c.json.c_str());
      return 6;
    }
  }
  return rc;
}
