// SPDX-License-Identifier: MIT
// Blockwise vs global integer-grid map at maximal coarseness (s = 0, range Z>=0 by default): per
// input (dataset files with stored and traced walls, and a generated stress corpus) the rate of
// valid maps (exact Def. 3 checker) per method, the reason of every failure, stage times (CPU
// seconds of this process; the machine is shared) and the output sizes.
//   bench_blockwise [--dataset] [--corpus] [--zero-polycubes] [--walls stored|traced|both] [--only
//   REGEX]
//                   [--methods global,blockwise] [--scale S] [--range pos|nonneg]
//                   [--barrier-iterations K] [--json FILE] [DATA_DIR]
//   bench_blockwise --pipeline [--hexes N] [--dataset] [--corpus] [--walls stored|traced]
//                   [--only REGEX] [--json FILE] [DATA_DIR]
//     The whole pipeline (run_pipeline, as `hexquant mesh --hexes N`, range Z) per input with
//     igm_method auto and blockwise: valid = every check passed (exact Def. 3 verdict on the map,
//     then extraction and the independent hex-mesh checks, hex count = quantized volume). The
//     global method's outcome is read off the auto run (auto takes the global map iff its Def. 3
//     verdict is valid).
#include <algorithm>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "blockwise/blockwise.h"
#include "generate/generate.h"
#include "igm/igm.h"
#include "mc/mc.h"
#include "pipeline/pipeline.h"
#include "quantize/quantize.h"
#include "seamless/seamless.h"
#include "trace/trace.h"

using namespace hexquant;
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

double cpu_seconds() {
  return static_cast<double>(std::clock()) / CLOCKS_PER_SEC;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

struct Options {
  bool dataset = false, corpus = false;
  bool zero_polycubes = false;  // --zero-polycubes: the random polycubes that have zero arcs
  bool stored = true, traced = true;
  bool global = true, blockwise = true;
  std::string only;
  double scale = 0;
  ArcRange range = ArcRange::NonNegative;
  int barrier_iterations = 60;
  std::string json_path;
  std::string dir = HEXQUANT_DATA_DIR;
  bool pipeline = false;
  double hexes = 1000;
  bool walls_given = false;
};

struct MethodRun {
  bool ran = false, valid = false;
  std::string reason;
  double seconds = 0;
  int tets = 0;
  json extra;
};

struct Row {
  std::string family, name, walls;
  int tets_in = 0, blocks = 0, arcs = 0, zero_arcs = 0;
  std::int64_t hexes = -1;
  std::string skipped;  // why no method ran (complex / quantization)
  double seconds_front = 0;
  MethodRun global, blockwise;
};

std::string short_name(std::string n, std::size_t w = 30) {
  if (n.size() <= w) return n;
  return n.substr(0, 12) + ".." + n.substr(n.size() - (w - 14));
}

MethodRun run_global(const TracedComplex& c, const Quantization& q, const Options& o) {
  MethodRun m;
  m.ran = true;
  const double c0 = cpu_seconds();
  auto pcs = extract_path_constraints(c.mc, c.mesh, c.analysis, q);
  if (!pcs) {
    m.reason = "path constraints: " + pcs.error().message;
    m.seconds = cpu_seconds() - c0;
    return m;
  }
  IgmOptions io;
  io.scale = scale_for_hex_count(static_cast<double>(q.hexes), c.analysis.parametric_volume);
  io.injectivity.untangle_rounds = o.barrier_iterations;  // the untangler's eps rounds
  auto igm = compute_integer_grid_map(c.mesh, c.analysis, *pcs, io);
  m.seconds = cpu_seconds() - c0;
  if (!igm) {
    m.reason = igm.error().message;
    return m;
  }
  m.valid = igm->report.valid_igm && igm->report.hexes == q.hexes;
  m.reason = igm->report.valid_igm ? (m.valid ? "" : "volume differs from the quantization")
                                   : igm->report.check.reason;
  m.tets = igm->map.mesh.n_tets();
  m.extra = {{"inverted", igm->report.inverted_tets},
             {"inverted_before", igm->report.inverted_tets_before},
             {"method", igm->report.method},
             {"tets_added", igm->report.tets_added}};
  return m;
}

MethodRun run_blockwise(const TracedComplex& c, const Quantization& q) {
  MethodRun m;
  m.ran = true;
  const double c0 = cpu_seconds();
  auto b = compute_blockwise_igm(c.mesh, c.analysis, c.mc, q.length);
  m.seconds = cpu_seconds() - c0;
  if (!b) {
    m.reason = b.error().message;
    return m;
  }
  const IgmReport& ir = b->igm.report;
  m.valid = ir.valid_igm && ir.hexes == q.hexes;
  m.reason =
      ir.valid_igm ? (m.valid ? "" : "volume differs from the quantization") : ir.check.reason;
  m.tets = b->igm.map.mesh.n_tets();
  const BlockwiseReport& r = b->report;
  m.extra = {{"zero_patches", r.plan.zero_patches},
             {"zero_blocks", r.plan.zero_blocks},
             {"sheets", r.plan.sheets},
             {"pinned_sheets", r.plan.pinned_sheets},
             {"moved_sheets", r.plan.moved_sheets},
             {"cone_cells", r.cone_cells},
             {"kernel_centres", r.kernel_centres},
             {"kernel_apexes", r.kernel_apexes},
             {"clipped_tets", r.clipped_tets},
             {"affine", r.plan.affine},
             {"folded", r.plan.folded}};
  for (const StageTime& s : r.stages) m.extra["seconds_" + s.name] = s.seconds;
  return m;
}

/// Complex + quantization + both methods on one input.
Row run_input(const ParamMesh& input_raw, const std::string& family, const std::string& name,
              bool walls_from_input, const Options& o) {
  Row row;
  row.family = family;
  row.name = name;
  row.walls = walls_from_input ? "stored" : "traced";
  ParamMesh input = input_raw;
  row.tets_in = input.mesh.n_tets();
  const double c0 = cpu_seconds();
  SanitizeOptions so;
  so.align_walls = input.has_walls;
  auto s = ensure_truly_seamless(input, so);
  if (!s) {
    row.skipped = "sanitize: " + s.error().message;
    return row;
  }
  ComplexSource source;
  source.walls_from_input = walls_from_input;
  auto c = motorcycle_complex_for(input, source);
  if (!c) {
    row.skipped = "complex: " + c.error().message;
    return row;
  }
  const McValidation v = validate(c->mc, c->mesh, c->analysis);
  if (!v.ok()) {
    row.skipped = "complex invalid: " + v.failures.front();
    return row;
  }
  row.blocks = c->mc.n_blocks();
  row.arcs = c->mc.n_arcs();
  QuantizeOptions qo;
  qo.scale = o.scale;
  qo.range = o.range;
  qo.time_limit = 120;
  auto q = quantize(c->mc, qo);
  if (!q) {
    row.skipped = "quantize: " + q.error().message;
    return row;
  }
  if (!check_quantization(c->mc, q->length).valid) {
    row.skipped = "quantization invalid";
    return row;
  }
  row.hexes = q->hexes;
  row.zero_arcs = q->zero_arcs;
  row.seconds_front = cpu_seconds() - c0;
  if (o.global) row.global = run_global(*c, *q, o);
  if (o.blockwise) row.blockwise = run_blockwise(*c, *q);
  return row;
}

std::vector<std::pair<std::string, std::string>> dataset_files(const Options& o) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& e : fs::recursive_directory_iterator(o.dir + "/mc3d-samples")) {
    if (e.path().extension() != ".hexex") continue;
    out.emplace_back(e.path().parent_path().filename().string(), e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// The stress corpus: random polycubes (plain and jittered), prism-k, and refined variants.
std::vector<std::pair<std::string, GenerateOptions>> corpus() {
  std::vector<std::pair<std::string, GenerateOptions>> out;
  for (int seed = 1; seed <= 12; ++seed) {
    GenerateOptions g;
    g.shape = ShapeKind::Polycube;
    g.random_boxes = 3 + seed % 5;
    g.seed = static_cast<std::uint64_t>(seed);
    g.resolution = 1 + seed % 2;
    out.emplace_back("polycube-" + std::to_string(seed), g);
    g.jitter = 0.3;
    g.scramble = seed % 2 == 0;
    g.scramble_seed = static_cast<std::uint64_t>(seed);
    out.emplace_back("polycube-" + std::to_string(seed) + "-jitter", g);
  }
  for (int k : {3, 5, 6}) {
    for (int res : {1, 2, 3}) {
      GenerateOptions g;
      g.shape = ShapeKind::Prism;
      g.prism_valence = k;
      g.resolution = res;
      out.emplace_back("prism-" + std::to_string(k) + "-r" + std::to_string(res), g);
      g.jitter = 0.3;
      out.emplace_back("prism-" + std::to_string(k) + "-r" + std::to_string(res) + "-jitter", g);
    }
  }
  return out;
}

json row_json(const Row& r) {
  auto mj = [](const MethodRun& m) {
    if (!m.ran) return json();
    json j = {{"valid", m.valid}, {"reason", m.reason}, {"seconds", m.seconds}, {"tets", m.tets}};
    if (m.extra.is_object()) j.update(m.extra);
    return j;
  };
  return {{"family", r.family},       {"name", r.name},
          {"walls", r.walls},         {"tets_in", r.tets_in},
          {"blocks", r.blocks},       {"arcs", r.arcs},
          {"zero_arcs", r.zero_arcs}, {"hexes", r.hexes},
          {"skipped", r.skipped},     {"seconds_front", r.seconds_front},
          {"global", mj(r.global)},   {"blockwise", mj(r.blockwise)}};
}

void print_row(const Row& r) {
  auto cell = [](const MethodRun& m) {
    char buf[64];
    if (!m.ran) return std::string("      -          ");
    std::snprintf(buf, sizeof buf, "%5s %7.2f %7d", m.valid ? "yes" : "NO", m.seconds, m.tets);
    return std::string(buf);
  };
  std::printf("%-30s %-6s %6d %5d %5d %5d %7lld | %s | %s\n", short_name(r.name).c_str(),
              r.walls.c_str(), r.tets_in, r.blocks, r.arcs, r.zero_arcs,
              static_cast<long long>(r.hexes), cell(r.global).c_str(), cell(r.blockwise).c_str());
  if (!r.skipped.empty()) std::printf("    skipped: %s\n", r.skipped.c_str());
  if (r.global.ran && !r.global.valid) std::printf("    global: %s\n", r.global.reason.c_str());
  if (r.blockwise.ran && !r.blockwise.valid)
    std::printf("    blockwise: %s\n", r.blockwise.reason.c_str());
  std::fflush(stdout);
}

void summarize(const std::vector<Row>& rows) {
  std::map<std::string, std::array<int, 5>> fam;  // inputs, global ok, blockwise ok, ran g, ran b
  std::vector<double> tg, tb;
  for (const Row& r : rows) {
    auto& f = fam[r.family + " (" + r.walls + ")"];
    ++f[0];
    f[1] += r.global.valid;
    f[2] += r.blockwise.valid;
    f[3] += r.global.ran;
    f[4] += r.blockwise.ran;
    if (r.global.ran) tg.push_back(r.global.seconds);
    if (r.blockwise.ran) tb.push_back(r.blockwise.seconds);
  }
  std::printf("\nvalid maps per family (inputs; global; blockwise)\n");
  for (const auto& [name, f] : fam) {
    std::printf("  %-40s %4d   global %4d / %-4d  blockwise %4d / %-4d\n", name.c_str(), f[0], f[1],
                f[3], f[2], f[4]);
  }
  std::printf("median CPU seconds: global %.2f, blockwise %.2f\n", median(tg), median(tb));
}

bool parse(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() { return i + 1 < argc ? std::string(argv[++i]) : std::string(); };
    if (a == "--dataset") {
      o.dataset = true;
    } else if (a == "--corpus") {
      o.corpus = true;
    } else if (a == "--zero-polycubes") {
      o.zero_polycubes = true;
    } else if (a == "--walls") {
      const std::string w = next();
      o.stored = w != "traced";
      o.traced = w != "stored";
      o.walls_given = true;
    } else if (a == "--only") {
      o.only = next();
    } else if (a == "--methods") {
      const std::string m = next();
      o.global = m.find("global") != std::string::npos;
      o.blockwise = m.find("blockwise") != std::string::npos;
    } else if (a == "--scale") {
      o.scale = std::atof(next().c_str());
    } else if (a == "--range") {
      o.range = next() == "pos" ? ArcRange::Positive : ArcRange::NonNegative;
    } else if (a == "--barrier-iterations") {
      o.barrier_iterations = std::atoi(next().c_str());
    } else if (a == "--pipeline") {
      o.pipeline = true;
    } else if (a == "--hexes") {
      o.hexes = std::atof(next().c_str());
    } else if (a == "--json") {
      o.json_path = next();
    } else if (!a.empty() && a[0] != '-') {
      o.dir = a;
    } else {
      std::fprintf(stderr, "unknown option %s\n", a.c_str());
      return false;
    }
  }
  if (!o.dataset && !o.corpus && !o.zero_polycubes) o.dataset = o.corpus = true;
  return true;
}

// ---------------------------------------------------------------------------------------------
// --pipeline: run_pipeline with igm_method auto and blockwise.

struct PipeRun {
  bool ok = false;
  std::string method, failed_stage, verdict, global_verdict;
  std::int64_t first_hexes = -1, hexes = -1;
  std::string requantized;  // "", "nonnegative" or "positive"
  int tets_added = 0, negative = 0;
  double min_sj = 0, seconds = 0;
};

PipeRun run_one(const ParamMesh& input, IgmMethod method, bool stored, const Options& o) {
  PipeRun p;
  PipelineOptions po;
  po.target_hexes = o.hexes;
  po.walls_from_input = stored;
  po.igm_method = method;
  po.quantize_time_limit = 120;
  const double c0 = cpu_seconds();
  auto r = run_pipeline(input, po);
  p.seconds = cpu_seconds() - c0;
  if (!r) {
    p.failed_stage = "error";
    p.verdict = r.error().message;
    return p;
  }
  p.ok = r->ok();
  p.method = r->igm_method;
  p.failed_stage = r->failed_stage;
  p.verdict = r->verdict;
  p.global_verdict = r->global_verdict;
  p.first_hexes = r->first_quantized_hexes;
  p.hexes = r->mesh ? r->mesh->n_hexes() : r->quantized_hexes();
  for (const std::string& w : r->warnings) {
    if (w.find("re-quantized with range positive") != std::string::npos)
      p.requantized = "positive";
    else if (w.find("re-quantized with range nonnegative") != std::string::npos &&
             p.requantized.empty())
      p.requantized = "nonnegative";
  }
  if (r->blockwise) p.tets_added = r->blockwise->tets - r->blockwise->tets_in;
  if (r->mesh_report) {
    p.negative = r->mesh_report->quality.negative;
    p.min_sj = r->mesh_report->quality.min_sj;
  }
  return p;
}

struct PipeRow {
  std::string family, name, walls;
  int tets_in = 0;
  PipeRun autom, block;
  bool global_ok() const { return autom.ok && autom.method == "global"; }
};

std::string run_cell(const PipeRun& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%-3s %-9s %6lld %6lld %-4s %7.2f", p.ok ? "yes" : "NO",
                p.method.empty() ? "-" : p.method.c_str(), static_cast<long long>(p.first_hexes),
                static_cast<long long>(p.hexes),
                p.requantized.empty() ? "-" : (p.requantized == "positive" ? "Z>0" : "Z>=0"),
                p.seconds);
  return buf;
}

void print_pipe_row(const PipeRow& r) {
  std::printf("%-30s %-22s %6d | %-3s | %s | %s\n", short_name(r.name).c_str(),
              short_name(r.family, 22).c_str(), r.tets_in, r.global_ok() ? "yes" : "NO",
              run_cell(r.autom).c_str(), run_cell(r.block).c_str());
  if (!r.global_ok())
    std::printf("    global: %s\n",
                (r.autom.global_verdict.empty() ? r.autom.failed_stage + ": " + r.autom.verdict
                                                : r.autom.global_verdict)
                    .c_str());
  if (!r.autom.ok)
    std::printf("    auto: %s: %s\n", r.autom.failed_stage.c_str(), r.autom.verdict.c_str());
  if (!r.block.ok)
    std::printf("    blockwise: %s: %s\n", r.block.failed_stage.c_str(), r.block.verdict.c_str());
  std::fflush(stdout);
}

json pipe_json(const PipeRow& r) {
  auto pj = [](const PipeRun& p) {
    return json{{"ok", p.ok},
                {"method", p.method},
                {"failed_stage", p.failed_stage},
                {"verdict", p.verdict},
                {"global_verdict", p.global_verdict},
                {"first_quantized_hexes", p.first_hexes},
                {"hexes", p.hexes},
                {"requantized", p.requantized},
                {"tets_added", p.tets_added},
                {"negative_sj_hexes", p.negative},
                {"min_sj", p.min_sj},
                {"cpu_seconds", p.seconds}};
  };
  return {{"family", r.family},         {"name", r.name},
          {"walls", r.walls},           {"tets_in", r.tets_in},
          {"global_ok", r.global_ok()}, {"auto", pj(r.autom)},
          {"blockwise", pj(r.block)}};
}

void summarize_pipe(const std::vector<PipeRow>& rows) {
  struct Fam {
    int n = 0, global = 0, autom = 0, auto_by_block = 0, block = 0, block_same_q = 0;
  };
  std::map<std::string, Fam> fam;
  std::vector<double> ta, tb;
  for (const PipeRow& r : rows) {
    for (const std::string& key : {r.family, std::string("all")}) {
      Fam& f = fam[key];
      ++f.n;
      f.global += r.global_ok();
      f.autom += r.autom.ok;
      f.auto_by_block += r.autom.ok && r.autom.method == "blockwise";
      f.block += r.block.ok;
      f.block_same_q += r.block.ok && r.block.requantized.empty();
    }
    ta.push_back(r.autom.seconds);
    tb.push_back(r.block.seconds);
  }
  std::printf("\nvalid hex meshes per family (every pipeline check passed)\n");
  std::printf("  %-34s %5s %8s %8s %12s %10s %14s\n", "family", "n", "global", "auto",
              "auto via bw", "blockwise", "bw same quant");
  for (const auto& [name, f] : fam)
    std::printf("  %-34s %5d %8d %8d %12d %10d %14d\n", name.c_str(), f.n, f.global, f.autom,
                f.auto_by_block, f.block, f.block_same_q);
  std::sort(ta.begin(), ta.end());
  std::sort(tb.begin(), tb.end());
  if (!ta.empty())
    std::printf(
        "CPU seconds of run_pipeline: auto median %.2f max %.2f; blockwise median %.2f max %.2f\n",
        median(ta), ta.back(), median(tb), tb.back());
}

int pipeline_mode(const Options& o) {
  const std::regex only(o.only.empty() ? ".*" : o.only);
  const bool stored = o.walls_given && o.stored && !o.traced;
  std::printf(
      "run_pipeline at N = %g, range Z, walls %s: valid = every check passed; per method: "
      "ok, method used, first quantization hexes, hexes, re-quantization, CPU s\n",
      o.hexes, stored ? "stored" : "traced");
  std::printf("%-30s %-22s %6s | %-3s | %-36s | %-36s\n", "input", "family", "tets", "glb", "auto",
              "blockwise");
  std::vector<PipeRow> rows;
  auto run_input_both = [&](const ParamMesh& pm, const std::string& family, const std::string& name,
                            bool walls) {
    PipeRow row;
    row.family = family;
    row.name = name;
    row.walls = walls ? "stored" : "traced";
    row.tets_in = pm.mesh.n_tets();
    row.autom = run_one(pm, IgmMethod::Auto, walls, o);
    row.block = run_one(pm, IgmMethod::Blockwise, walls, o);
    rows.push_back(row);
    print_pipe_row(rows.back());
  };
  if (o.dataset) {
    for (const auto& [family, path] : dataset_files(o)) {
      const std::string name = fs::path(path).stem().string();
      if (!std::regex_search(name, only)) continue;
      auto pm = load_param_mesh(path);
      if (!pm) {
        std::printf("%s: %s\n", name.c_str(), pm.error().message.c_str());
        continue;
      }
      run_input_both(*pm, family, name, stored);
    }
  }
  if (o.corpus) {
    for (auto& [name, g] : corpus()) {
      if (!std::regex_search(name, only)) continue;
      auto shape = generate(g);
      if (!shape) {
        std::printf("%s: %s\n", name.c_str(), shape.error().message.c_str());
        continue;
      }
      const std::string family = "gen:" + name.substr(0, name.find('-')) +
                                 (name.find("jitter") != std::string::npos ? "-jitter" : "");
      run_input_both(shape->mesh, family, name, false);
    }
  }
  summarize_pipe(rows);
  if (!o.json_path.empty()) {
    json j = json::array();
    for (const PipeRow& r : rows) j.push_back(pipe_json(r));
    std::ofstream(o.json_path) << j.dump(1) << "\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (!parse(argc, argv, o)) return 64;
  if (o.pipeline) return pipeline_mode(o);
  const std::regex only(o.only.empty() ? ".*" : o.only);
  std::printf(
      "integer-grid map at s = %g, range %s: global (path constraints + barrier) vs "
      "blockwise; CPU seconds of the igm step\n",
      o.scale, to_string(o.range));
  std::printf("%-30s %-6s %6s %5s %5s %5s %7s | %-21s | %-21s\n", "input", "walls", "tets", "blks",
              "arcs", "zero", "hexes", "global  ok   sec   tets", "blockwise ok sec tets");
  std::vector<Row> rows;
  if (o.dataset) {
    for (const auto& [family, path] : dataset_files(o)) {
      const std::string name = fs::path(path).stem().string();
      if (!std::regex_search(name, only)) continue;
      auto pm = load_param_mesh(path);
      if (!pm) {
        std::printf("%s: %s\n", name.c_str(), pm.error().message.c_str());
        continue;
      }
      for (int w = 0; w < 2; ++w) {
        if ((w == 0 && !o.stored) || (w == 1 && !o.traced)) continue;
        rows.push_back(run_input(*pm, family, name, w == 0, o));
        print_row(rows.back());
      }
    }
  }
  if (o.corpus) {
    for (auto& [name, g] : corpus()) {
      if (!std::regex_search(name, only)) continue;
      auto shape = generate(g);
      if (!shape) {
        std::printf("%s: %s\n", name.c_str(), shape.error().message.c_str());
        continue;
      }
      const std::string family = name.substr(0, name.find('-')) +
                                 (name.find("jitter") != std::string::npos ? "-jitter" : "");
      rows.push_back(run_input(shape->mesh, family, name, false, o));
      print_row(rows.back());
    }
  }
  if (o.zero_polycubes) {
    // Collapse at maximal coarseness on generated shapes: `generate polycube --random B --seed S`
    // for B = 3..7, S = 1..71, traced walls, at the bench's scale and range (s = 0, Z>=0 by
    // default); only the inputs whose quantization has zero arcs are kept (the others say nothing
    // about collapse).
    for (int boxes = 3; boxes <= 7; ++boxes) {
      for (int seed = 1; seed <= 71; ++seed) {
        GenerateOptions g;
        g.shape = ShapeKind::Polycube;
        g.random_boxes = boxes;
        g.seed = static_cast<std::uint64_t>(seed);
        const std::string name = "polycube-b" + std::to_string(boxes) + "-s" + std::to_string(seed);
        if (!std::regex_search(name, only)) continue;
        auto shape = generate(g);
        if (!shape) continue;
        Row r = run_input(shape->mesh, "zero-polycube", name, false, o);
        if (!r.skipped.empty() || r.zero_arcs == 0) continue;
        rows.push_back(std::move(r));
        print_row(rows.back());
      }
    }
  }
  summarize(rows);
  if (!o.json_path.empty()) {
    json j = json::array();
    for (const Row& r : rows) j.push_back(row_json(r));
    std::ofstream(o.json_path) << j.dump(1) << "\n";
  }
  return 0;
}
