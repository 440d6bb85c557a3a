// SPDX-License-Identifier: MIT
// Scaling benchmark (issue 17): how every stage's cost grows with the input and the output.
//
//   bench_scale [--levels L] [--hexes N] [--files S1,S2,..] [--scales s1,s2,..] [--threads T]
//               [--skip-refine] [--skip-hexes]
//   Part 1 (refine levels): each file (default: three dataset files) refined 0..L times
//     (hexquant refine: exact 1 -> 8 split, same map) is written as a .hexex (double-exact
//     decimals), read back and run through the whole pipeline (run_pipeline: sanitize, traced
//     complex, quantize, path constraints, IGM, extraction, check) at N hexes (default 1000).
//   Part 2 (hex counts): the IGM of the first file at N is scaled by integers s (the map s u has
//     s^3 times the hexes) and extracted and checked: 10^3 ... 10^7 hexes at the default scales.
// Every configuration runs in a child process (fork), so peak RSS is its own; CPU use =
// (user + sys) / wall of the child. Stage times are CPU seconds of the process between the
// pipeline's stage lines (std::clock, all threads), robust against the load of a shared machine.
// Printed per stage: CPU seconds, us per tet (part 1) or per hex (part 2), and the log-log
// growth exponent (least squares over the levels/scales; 1 = linear). Nothing is asserted.
#include <sys/resource.h>
#include <sys/wait.h>
#include <tbb/global_control.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "generate/generate.h"
#include "io/hexex.h"
#include "pipeline/pipeline.h"

using namespace hexquant;
namespace fs = std::filesystem;

namespace {

double cpu_now() {
  return static_cast<double>(std::clock()) / CLOCKS_PER_SEC;
}

const std::vector<std::string> kStages = {
    "read", "sanitize", "complex", "quantize", "path_constraints", "igm", "extract", "check"};

/// One measured configuration (serialized through a pipe from the child).
struct Sample {
  std::string label;
  double size = 0;  // tets (part 1) or hexes (part 2)
  std::int64_t tets = 0, hexes = 0;
  std::map<std::string, double> cpu;
  std::string status = "ok";
  double wall = 0, user = 0, sys = 0, rss_mb = 0;
};

std::string serialize(const Sample& s) {
  std::ostringstream o;
  o << s.tets << ' ' << s.hexes << ' ' << (s.status.empty() ? "ok" : s.status) << ' '
    << s.cpu.size();
  for (const auto& [k, v] : s.cpu) o << ' ' << k << ' ' << v;
  return o.str();
}

void deserialize(const std::string& text, Sample& s) {
  std::istringstream in(text);
  std::size_t n = 0;
  in >> s.tets >> s.hexes >> s.status >> n;
  for (std::size_t i = 0; i < n; ++i) {
    std::string k;
    double v = 0;
    in >> k >> v;
    s.cpu[k] = v;
  }
}

/// Runs body() in a child process; fills wall, CPU and peak RSS from the child's rusage.
template <class Body>
void in_child(Sample& s, Body&& body) {
  int fd[2];
  if (pipe(fd) != 0) std::exit(1);
  std::fflush(stdout);
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    Sample out;
    body(out);
    const std::string text = serialize(out);
    if (write(fd[1], text.data(), text.size()) < 0) _exit(2);
    close(fd[1]);
    _exit(0);
  }
  close(fd[1]);
  std::string text;
  char buf[4096];
  ssize_t n;
  while ((n = read(fd[0], buf, sizeof buf)) > 0) text.append(buf, static_cast<std::size_t>(n));
  close(fd[0]);
  int status = 0;
  rusage ru{};
  wait4(pid, &status, 0, &ru);
  s.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  s.user =
      static_cast<double>(ru.ru_utime.tv_sec) + 1e-6 * static_cast<double>(ru.ru_utime.tv_usec);
  s.sys = static_cast<double>(ru.ru_stime.tv_sec) + 1e-6 * static_cast<double>(ru.ru_stime.tv_usec);
  s.rss_mb = static_cast<double>(ru.ru_maxrss) / 1024.0;
  if (text.empty()) {
    s.status = "crashed";
  } else {
    deserialize(text, s);
  }
}

/// A logger that books the CPU time since the previous stage line to the stage it names (the
/// pipeline ends every stage with "<stage>: ... (x.xxx s)").
Logger stage_logger(std::map<std::string, double>& cpu, double& last) {
  return Logger(
      [&cpu, &last](LogLevel, const std::string& msg) {
        const std::size_t colon = msg.find(':');
        if (colon == std::string::npos || msg.size() < 3 || msg.compare(msg.size() - 3, 3, " s)"))
          return;
        const std::string stage = msg.substr(0, colon);
        if (std::find(kStages.begin(), kStages.end(), stage) == kStages.end() && stage != "analyze")
          return;
        const double now = cpu_now();
        cpu[stage == "analyze" ? "sanitize" : stage] += now - last;
        last = now;
      },
      LogLevel::Info);
}

void run_refined(const std::string& path, int level, double hexes, Sample& out) {
  auto base = load_param_mesh(path);
  if (!base) {
    out.status = "unreadable";
    return;
  }
  ParamMesh pm = std::move(base).value();
  if (level > 0) {
    auto r = refine(pm, level);
    if (!r) {
      out.status = "refine_failed";
      return;
    }
    pm = std::move(r).value();
  }
  const std::string tmp =
      (fs::temp_directory_path() / ("bench_scale_" + std::to_string(getpid()) + ".hexex")).string();
  HexexWriteOptions wo;
  wo.exact = false;  // double-exact decimals, as users' files
  if (!write_hexex(tmp, to_hexex(std::move(pm)), wo)) {
    out.status = "write_failed";
    return;
  }
  double last = cpu_now();
  auto in = load_param_mesh(tmp);
  fs::remove(tmp);
  if (!in) {
    out.status = "read_failed";
    return;
  }
  out.cpu["read"] = cpu_now() - last;
  last = cpu_now();
  out.tets = in->mesh.n_tets();
  PipelineOptions po;
  po.target_hexes = hexes;
  po.logger = stage_logger(out.cpu, last);
  auto r = run_pipeline(std::move(in).value(), po);
  if (!r) {
    out.status = "error";
    return;
  }
  out.hexes = r->mesh ? r->mesh->n_hexes() : 0;
  if (!r->ok()) out.status = "failed:" + r->failed_stage;
}

void run_scaled(const std::string& path, double hexes, int s, Sample& out) {
  auto in = load_param_mesh(path);
  if (!in) {
    out.status = "unreadable";
    return;
  }
  PipelineOptions po;
  po.target_hexes = hexes;
  po.extract = false;
  auto r = run_pipeline(std::move(in).value(), po);
  if (!r || !r->ok() || !r->igm) {
    out.status = "igm_failed";
    return;
  }
  std::vector<Vec3Q> chart = r->igm->map.chart;
  for (auto& u : chart)
    for (int c = 0; c < 3; ++c) u[c] *= s;
  const TetMesh& m = r->igm->map.mesh;
  auto pm = make_param_mesh(m.positions(), m.tets(), std::move(chart));
  if (!pm) {
    out.status = "scale_failed";
    return;
  }
  out.tets = pm->mesh.n_tets();
  const ParamAnalysis pa = analyze(*pm);
  double t0 = cpu_now();
  auto ex = extract_hex_mesh(*pm, pa);
  out.cpu["extract"] = cpu_now() - t0;
  if (!ex) {
    out.status = "extract_failed";
    return;
  }
  out.hexes = ex->mesh.n_hexes();
  t0 = cpu_now();
  const HexMeshReport rep = check_hex_mesh(ex->mesh, map_reference(*pm, pa));
  out.cpu["check"] = cpu_now() - t0;
  if (!rep.valid_mesh) out.status = "invalid";
  if (ex->stats.method != "raster") out.status += "(pieces)";
}

/// Least-squares slope of log(y) over log(x) for the positive entries.
double exponent(const std::vector<double>& x, const std::vector<double>& y) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!(x[i] > 0) || !(y[i] > 1e-4)) continue;
    const double a = std::log(x[i]), b = std::log(y[i]);
    sx += a;
    sy += b;
    sxx += a * a;
    sxy += a * b;
    ++n;
  }
  if (n < 2) return NAN;
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

void print_table(const std::string& title, const std::vector<Sample>& rows,
                 const std::vector<std::string>& stages, const char* per) {
  std::printf("\n%s\n", title.c_str());
  std::printf("%-34s %9s %9s", "input", "tets", "hexes");
  for (const auto& st : stages) std::printf(" %10.10s", st.c_str());
  std::printf(" %9s %7s %8s %7s %s\n", "total", "cpu%", "wall", "RSS_MB", "status");
  for (const Sample& r : rows) {
    double total = 0;
    for (const auto& [k, v] : r.cpu) total += v;
    std::printf("%-34s %9lld %9lld", r.label.c_str(), static_cast<long long>(r.tets),
                static_cast<long long>(r.hexes));
    for (const auto& st : stages) {
      const auto it = r.cpu.find(st);
      if (it == r.cpu.end()) {
        std::printf(" %10s", "-");
      } else {
        std::printf(" %10.3f", it->second);
      }
    }
    std::printf(" %9.2f %6.0f%% %8.2f %7.0f %s\n", total,
                r.wall > 0 ? 100 * (r.user + r.sys) / r.wall : 0, r.wall, r.rss_mb,
                r.status.c_str());
  }
  std::printf("%-34s %9s %9s", (std::string("us per ") + per + " (last row)").c_str(), "", "");
  if (!rows.empty()) {
    const Sample& r = rows.back();
    for (const auto& st : stages) {
      const auto it = r.cpu.find(st);
      std::printf(" %10.3f", it == r.cpu.end() ? 0.0 : 1e6 * it->second / std::max(1.0, r.size));
    }
  }
  std::printf("\n");
}

void print_exponents(const std::vector<Sample>& rows, const std::vector<std::string>& stages) {
  // Rows of one input are consecutive and share the label prefix before '@'.
  std::map<std::string, std::vector<const Sample*>> groups;
  std::vector<std::string> order;
  for (const Sample& r : rows) {
    const std::string key = r.label.substr(0, r.label.find('@'));
    if (!groups.count(key)) order.push_back(key);
    groups[key].push_back(&r);
  }
  std::printf("%-34s", "growth exponent (log-log LSQ)");
  for (const auto& st : stages) std::printf(" %10.10s", st.c_str());
  std::printf(" %9s\n", "total");
  for (const auto& key : order) {
    std::printf("%-34s", key.c_str());
    for (const auto& st : stages) {
      std::vector<double> x, y;
      for (const Sample* r : groups[key]) {
        const auto it = r->cpu.find(st);
        x.push_back(r->size);
        y.push_back(it == r->cpu.end() ? 0 : it->second);
      }
      std::printf(" %10.2f", exponent(x, y));
    }
    std::vector<double> x, y;
    for (const Sample* r : groups[key]) {
      double total = 0;
      for (const auto& [k, v] : r->cpu) total += v;
      x.push_back(r->size);
      y.push_back(total);
    }
    std::printf(" %9.2f\n", exponent(x, y));
  }
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) out.push_back(item);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  int levels = 2, threads = 0;
  double hexes = 1000;
  bool do_refine = true, do_hexes = true;
  std::vector<std::string> names = {
      "s01c_cube_MC",
      "Dual_Sheet_Meshing_-_An_Interactive_Approach_to_Robust_Hexahedralization_fandisk",
      "Chamfer_L4"};
  std::vector<int> scales = {1, 2, 5, 10, 21};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--levels" && i + 1 < argc) {
      levels = std::atoi(argv[++i]);
    } else if (a == "--hexes" && i + 1 < argc) {
      hexes = std::atof(argv[++i]);
    } else if (a == "--threads" && i + 1 < argc) {
      threads = std::atoi(argv[++i]);
    } else if (a == "--files" && i + 1 < argc) {
      names = split(argv[++i]);
    } else if (a == "--scales" && i + 1 < argc) {
      scales.clear();
      for (const auto& s : split(argv[++i])) scales.push_back(std::atoi(s.c_str()));
    } else if (a == "--skip-refine") {
      do_refine = false;
    } else if (a == "--skip-hexes") {
      do_hexes = false;
    }
  }
  std::unique_ptr<tbb::global_control> limit;
  if (threads > 0)
    limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                  threads);
  std::vector<std::string> files;
  for (const auto& name : names) {
    std::vector<std::string> hits;
    for (const auto& e :
         fs::recursive_directory_iterator(fs::path(HEXQUANT_DATA_DIR) / "mc3d-samples"))
      if (e.path().extension() == ".hexex" && e.path().string().find(name) != std::string::npos)
        hits.push_back(e.path().string());
    std::sort(hits.begin(), hits.end());
    if (!hits.empty()) files.push_back(hits.front());
  }
  std::printf("bench_scale: N = %.0f, refine levels 0..%d, %s threads; CPU seconds per stage\n",
              hexes, levels, threads > 0 ? std::to_string(threads).c_str() : "all");
  if (do_refine) {
    std::vector<Sample> rows;
    for (const auto& f : files) {
      std::string stem = fs::path(f).stem().string();
      if (stem.size() > 26) stem = stem.substr(stem.size() - 26);
      for (int l = 0; l <= levels; ++l) {
        Sample s;
        s.label = stem + "@L" + std::to_string(l);
        in_child(s, [&](Sample& out) { run_refined(f, l, hexes, out); });
        s.size = static_cast<double>(s.tets);
        rows.push_back(s);
        std::fprintf(stderr, "%s: %lld tets, %.1f s\n", s.label.c_str(),
                     static_cast<long long>(s.tets), s.wall);
      }
    }
    print_table("Part 1: whole pipeline at N over refine levels (us per tet)", rows, kStages,
                "tet");
    print_exponents(rows, kStages);
  }
  if (do_hexes && !files.empty()) {
    std::vector<Sample> rows;
    const std::string f = files.size() > 1 ? files[1] : files[0];
    std::string stem = fs::path(f).stem().string();
    if (stem.size() > 22) stem = stem.substr(stem.size() - 22);
    for (int s : scales) {
      Sample row;
      row.label = stem + "@s" + std::to_string(s);
      in_child(row, [&](Sample& out) { run_scaled(f, hexes, s, out); });
      row.size = static_cast<double>(row.hexes);
      rows.push_back(row);
      std::fprintf(stderr, "%s: %lld hexes, %.1f s\n", row.label.c_str(),
                   static_cast<long long>(row.hexes), row.wall);
    }
    print_table("Part 2: extraction and check of the IGM scaled by s (us per hex)", rows,
                {"extract", "check"}, "hex");
    print_exponents(rows, {"extract", "check"});
  }
  return 0;
}
