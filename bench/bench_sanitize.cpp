// SPDX-License-Identifier: MIT
// Benchmark of sanitization: the exact check on exact inputs (the no-op path) and sanitizing
// perturbed floating-point versions of real and synthetic maps. Prints tables with medians.
// --walls: the automatic sanitization of `hexquant mc --walls-from-input` (walls aligned too) on
// every perturbed mc3d-samples file and noise level, then the motorcycle complex built from the
// file's walls and validated: success counts per noise level.
//
// --pipeline: every mc3d-samples file perturbed at each noise level (--levels, default 1e-9 ..
// 1e-6) through the whole pipeline (sanitize, trace, quantize, map, mesh) at --hexes N, one child
// process per run with a time limit (--limit seconds): valid meshes per level, failures named.
//
//   bench_sanitize [--reps N] [--quick] [--data DIR] [--walls]
//   bench_sanitize --pipeline [--levels 1e-9,1e-8,1e-7,1e-6] [--hexes 1000] [--limit 300]
//                  [--filter SUBSTR] [--log 1|2]
//   bench_sanitize --generated [--levels ..] [--hexes 200] [--limit 300]
//   bench_sanitize --refined [--filter SUBSTR] [--levels ..]
//
// --refined: sanitize alone on a dataset file (default the 2012 fandisk) refined 0, 1, 2 times
// with the same noise (relative to the parametric bbox), with and without the absolute floor
// of the snapping tolerances (SanitizeOptions::snap_absolute): CPU seconds and us per tet.
//
// --generated: the same end-to-end run on a corpus from the generators (prism-3/5/6 scrambled,
// random polycubes jittered, ring, box scrambled + jittered), every map written as doubles
// with noise at each level. --limit is CPU seconds of the child (RLIMIT_CPU; the wall limit is
// twenty times that, the machine may be shared). The noise of a tet it flips is drawn again
// (test::perturb_positive; column "redraw"): a solver hands over positive tets.
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "generate/generate.h"
#include "mc/mc.h"
#include "pipeline/pipeline.h"
#include "seamless/seamless.h"
#include "seamless/synthetic.h"
#include "trace/trace.h"

namespace {

using namespace hexquant;

// Process CPU time: the machine may be shared, and the stage is single-threaded.
class CpuTimer {
 public:
  CpuTimer() { reset(); }
  void reset() { start_ = now(); }
  double seconds() const { return now() - start_; }

 private:
  static double now() {
    timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  }
  double start_;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

std::string short_name(const std::string& path) {
  std::string s = std::filesystem::path(path).stem().string();
  return s.size() > 34 ? s.substr(0, 16) + ".." + s.substr(s.size() - 16) : s;
}

struct Options {
  int reps = 3;
  bool quick = false;
  bool walls = false;
  bool pipeline = false;
  bool generated = false, refined = false, diagnose = false;
  int log = 0;  // --log N: the child's stage log on stderr (1 info, 2 verbose), CPU-stamped
  std::vector<double> levels = {1e-9, 1e-8, 1e-7, 1e-6};
  double hexes = 1000, limit = 300;
  std::string filter;
  std::string data = HEXQUANT_DATA_DIR;
};

void bench_check(const Options& o, std::vector<std::string> files) {
  std::printf("\n== exact check + no-op sanitize on exact inputs (CPU seconds, median of %d) ==\n",
              o.reps);
  std::printf("%-36s %7s %9s %9s %10s %8s\n", "file", "tets", "load s", "check s", "us/tet",
              "no-op?");
  std::vector<double> per_tet;
  double total_check = 0, total_load = 0;
  for (const auto& f : files) {
    CpuTimer sw;
    auto pm = load_param_mesh(f);
    const double load = sw.seconds();
    if (!pm) {
      std::printf("%-36s error: %s\n", short_name(f).c_str(), pm.error().message.c_str());
      continue;
    }
    std::vector<double> t;
    bool noop = true;
    for (int r = 0; r < o.reps; ++r) {
      sw.reset();
      auto res = sanitize(*pm);
      t.push_back(sw.seconds());
      noop = noop && res.ok() && !res->report.ran && res->report.verification.ok();
    }
    const double m = median(t);
    const int n = pm->mesh.n_tets();
    per_tet.push_back(1e6 * m / n);
    total_check += m;
    total_load += load;
    std::printf("%-36s %7d %9.3f %9.3f %10.2f %8s\n", short_name(f).c_str(), n, load, m,
                1e6 * m / n, noop ? "yes" : "NO");
  }
  std::printf("%-36s %7s %9.2f %9.2f %10.2f   (median us/tet; check/load ratio %.2f)\n", "total",
              "", total_load, total_check, median(per_tet),
              total_load > 0 ? total_check / total_load : 0);
}

struct Case {
  std::string name;
  ParamMesh exact;
};

void bench_sanitize(const Options& o, const std::vector<Case>& cases) {
  std::printf(
      "\n== sanitize perturbed maps (CPU seconds, median of %d; noise relative to the parametric "
      "bbox; x check = time / time of the exact check) ==\n",
      o.reps);
  std::printf("%-24s %7s %7s %3s %8s %9s %9s %9s %6s %6s %6s %6s %6s %5s\n", "map", "tets", "noise",
              "rc", "sec", "us/tet", "x check", "max disp", "cutf", "sheets", "branch", "nodes",
              "eqs", "valid");
  for (const Case& c : cases) {
    // The cost of the check alone, for the ratio.
    std::vector<double> tc;
    for (int r = 0; r < o.reps; ++r) {
      CpuTimer sw;
      const ParamAnalysis pa = analyze(c.exact);
      (void)check_truly_seamless(c.exact, pa);
      tc.push_back(sw.seconds());
    }
    const double check_s = median(tc);
    for (double noise : {1e-9, 1e-7}) {
      for (bool recharts : {false, true}) {
        if (o.quick && recharts) continue;
        const ParamMesh noisy = test::perturb(c.exact, noise, 1234);
        SanitizeOptions so;
        so.recharts = recharts;
        std::vector<double> t;
        SanitizeReport rep;
        bool ok = true;
        std::string err;
        for (int r = 0; r < o.reps; ++r) {
          CpuTimer sw;
          auto res = sanitize(noisy, so);
          t.push_back(sw.seconds());
          ok = ok && res.ok();
          if (res.ok()) {
            rep = res->report;
          } else {
            err = res.error().message;
          }
        }
        const double m = median(t);
        const int n = c.exact.mesh.n_tets();
        if (!ok) {
          std::printf("%-24s %7d %7.0e %3d  error: %.90s\n", c.name.c_str(), n, noise, recharts,
                      err.c_str());
          continue;
        }
        std::printf("%-24s %7d %7.0e %3d %8.3f %9.2f %9.2f %9.2e %6d %6d %6d %6d %6d %5s\n",
                    c.name.c_str(), n, noise, recharts, m, 1e6 * m / n, m / check_s,
                    rep.max_displacement_relative, rep.cut_faces, rep.sheets(), rep.branches,
                    rep.nodes, rep.equations, rep.verification.ok() ? "yes" : "NO");
      }
    }
  }
}

void bench_scaling(const Options& o) {
  std::printf(
      "\n== scaling: scrambled box grids (40 chart regions), noise 1e-8 (CPU seconds, median of "
      "%d) ==\n",
      o.reps);
  std::printf("%-10s %8s %9s %9s %11s %7s %6s\n", "grid", "tets", "sec", "us/tet", "vs smallest",
              "sheets", "eqs");
  double base = 0;
  for (int n : o.quick ? std::vector<int>{6, 12} : std::vector<int>{8, 16, 24}) {
    const ParamMesh noisy =
        test::perturb(test::scramble(test::box_grid(n, n, n, 0.1), 40, 77), 1e-8, 5);
    std::vector<double> t;
    SanitizeReport rep;
    for (int r = 0; r < o.reps; ++r) {
      CpuTimer sw;
      auto res = sanitize(noisy);
      t.push_back(sw.seconds());
      if (res.ok()) rep = res->report;
    }
    const double us = 1e6 * median(t) / noisy.mesh.n_tets();
    if (base == 0) base = us;
    std::printf("%3d^3      %8d %9.3f %9.2f %11.2f %7d %6d\n", n, noisy.mesh.n_tets(), median(t),
                us, us / base, rep.sheets(), rep.equations);
  }
}

// Noisy copy of each file with walls -> ensure_truly_seamless(align_walls) -> MC -> validate.
void bench_walls(const Options& o, const std::vector<std::string>& files) {
  const std::vector<double> noises = {1e-9, 1e-8, 1e-7, 1e-6};
  std::printf(
      "\n== auto-sanitize (walls aligned) + MC from the file's walls on perturbed dataset "
      "files (CPU seconds; noise relative to the parametric bbox) ==\n");
  std::printf("%-36s %6s %7s %8s %9s %9s %6s  %s\n", "file", "tets", "noise", "sec", "us/tet",
              "max disp", "mc ok", "failure");
  std::vector<int> ok(noises.size(), 0), tried(noises.size(), 0);
  std::vector<std::vector<double>> seconds(noises.size());
  for (const auto& f : files) {
    auto pm = load_param_mesh(f);
    if (!pm || !pm->has_walls) continue;
    for (std::size_t i = 0; i < noises.size(); ++i) {
      ParamMesh noisy = test::perturb(*pm, noises[i], 99);
      SanitizeOptions so;
      so.align_walls = true;
      ParamAnalysis pa;
      CpuTimer sw;
      auto s = ensure_truly_seamless(noisy, so, &pa);
      const double sec = sw.seconds();
      ++tried[i];
      std::string failure;
      bool mc_ok = false;
      if (!s) {
        failure = s.error().message;
      } else {
        seconds[i].push_back(sec);
        auto mc = build_motorcycle_complex(noisy, pa);
        if (!mc) {
          failure = "mc: " + mc.error().message;
        } else {
          const McValidation v = validate(*mc, noisy, pa);
          mc_ok = v.ok();
          if (!mc_ok) failure = "validate: " + v.failures.front();
        }
      }
      ok[i] += mc_ok;
      std::printf("%-36s %6d %7.0e %8.3f %9.2f %9.2e %6s  %.90s\n", short_name(f).c_str(),
                  pm->mesh.n_tets(), noises[i], sec, 1e6 * sec / pm->mesh.n_tets(),
                  s ? s->max_displacement_relative : 0.0, mc_ok ? "yes" : "NO", failure.c_str());
    }
  }
  std::printf("\n%-8s %10s %14s\n", "noise", "success", "median sec");
  for (std::size_t i = 0; i < noises.size(); ++i)
    std::printf("%-8.0e %5d / %-4d %14.3f\n", noises[i], ok[i], tried[i], median(seconds[i]));
}

// --- Float-born dataset end to end -------------------------------------------------------------

// One run of the whole pipeline on a noisy copy, in a child process (a time limit, and a crash
// is a named failure, not the end of the benchmark).
struct PipelineRun {
  bool finished = false, valid = false;
  std::string stage, verdict;
  int tets_in = 0, tets = 0;
  long long hexes = 0;
  double ratio = 1, min_sj = 0, seconds = 0, cpu = 0, displacement = 0;
  int redrawn = 0;  // tets whose noise flipped them and was drawn again (test::perturb_positive)
};

double children_cpu() {
  rusage ru;
  getrusage(RUSAGE_CHILDREN, &ru);
  return ru.ru_utime.tv_sec + ru.ru_stime.tv_sec +
         1e-6 * (ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

// The wall-time limit of a child, in multiples of its CPU limit: only a safety net against a
// hung child (on a loaded machine wall time is 5-15x CPU time; the CPU limit is the verdict).
constexpr double kWallFactor = 20;

PipelineRun run_noisy(const ParamMesh& exact, double noise, double hexes, double limit, int log) {
  PipelineRun out;
  // A float-born map as a solver hands it over: positive tets (the noise of a tet it flips is
  // drawn again; a flipped chart is invalid input, never repaired, and says nothing about us).
  ParamMesh noisy = test::perturb_positive(exact, noise, 2024, &out.redrawn);
  int fd[2];
  if (pipe(fd) != 0) return out;
  const double cpu0 = children_cpu();
  Stopwatch sw;
  const pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    // The limit is CPU time (SIGXCPU ends the child): wall time on a shared machine is noise.
    const rlimit cpu{static_cast<rlim_t>(limit), static_cast<rlim_t>(limit) + 5};
    setrlimit(RLIMIT_CPU, &cpu);
    PipelineOptions po;
    po.target_hexes = hexes;
    if (log > 0) {
      // Each stage line stamped with the child's CPU seconds: which stage spends the limit.
      po.logger = Logger(
          [](LogLevel, const std::string& m) {
            timespec ts;
            clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
            std::fprintf(stderr, "[cpu %8.2f] %s\n", ts.tv_sec + 1e-9 * ts.tv_nsec, m.c_str());
          },
          log > 1 ? LogLevel::Verbose : LogLevel::Info);
    }
    std::string line;
    auto r = run_pipeline(std::move(noisy), po);
    char buf[512];
    if (!r) {
      line = "E\t" + r.error().message;
    } else {
      std::snprintf(buf, sizeof buf, "R\t%d\t%d\t%d\t%lld\t%.17g\t%.17g\t%.17g\t%s\t", r->ok(),
                    r->input_tets, r->tets,
                    static_cast<long long>(r->mesh_report ? r->mesh ? r->mesh->n_hexes() : 0 : 0),
                    r->min_tet_volume_ratio, r->mesh_report ? r->mesh_report->quality.min_sj : 0.0,
                    r->sanitize_max_displacement, r->failed_stage.c_str());
      line = buf + r->verdict;
    }
    for (char& ch : line)
      if (ch == '\n') ch = ' ';
    line += '\n';
    ssize_t unused = write(fd[1], line.data(), line.size());
    (void)unused;
    close(fd[1]);
    _exit(0);
  }
  close(fd[1]);
  std::string text;
  char buf[4096];
  pollfd p{fd[0], POLLIN, 0};
  for (;;) {
    const int left = static_cast<int>(1000 * (kWallFactor * limit - sw.seconds()));
    if (left <= 0 || poll(&p, 1, left) <= 0) {
      kill(pid, SIGKILL);
      out.stage = "timeout";
      out.verdict =
          "no result after " + std::to_string(static_cast<int>(kWallFactor * limit)) + " s wall";
      break;
    }
    const ssize_t n = read(fd[0], buf, sizeof buf);
    if (n <= 0) break;
    text.append(buf, static_cast<std::size_t>(n));
  }
  close(fd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  out.seconds = sw.seconds();
  out.cpu = children_cpu() - cpu0;
  if (out.stage == "timeout") return out;
  if (text.empty() && WIFSIGNALED(status) && WTERMSIG(status) == SIGXCPU) {
    out.stage = "timeout";
    out.verdict = "no result after " + std::to_string(static_cast<int>(limit)) + " CPU s";
    return out;
  }
  if (text.empty()) {
    out.stage = "crash";
    out.verdict = "child ended with status " + std::to_string(status);
    return out;
  }
  if (text[0] == 'E') {
    out.stage = "error";
    out.verdict = text.substr(2, text.size() - 3);
    return out;
  }
  std::vector<std::string> f;
  std::size_t a = 2;
  for (std::size_t b; (b = text.find('\t', a)) != std::string::npos; a = b + 1)
    f.push_back(text.substr(a, b - a));
  f.push_back(text.substr(a, text.size() - a - 1));
  out.finished = true;
  out.valid = f[0] == "1";
  out.tets_in = std::stoi(f[1]);
  out.tets = std::stoi(f[2]);
  out.hexes = std::stoll(f[3]);
  out.ratio = std::stod(f[4]);
  out.min_sj = std::stod(f[5]);
  out.displacement = std::stod(f[6]);
  out.stage = f[7];
  out.verdict = f[8];
  return out;
}

struct NamedMap {
  std::string name;
  ParamMesh exact;
};

void bench_pipeline(const Options& o, const std::vector<NamedMap>& maps);

// The exact maps of the dataset files, loaded once.
std::vector<NamedMap> load_maps(const std::vector<std::string>& files) {
  std::vector<NamedMap> maps;
  for (const auto& file : files) {
    auto pm = load_param_mesh(file);
    if (pm) maps.push_back({short_name(file), std::move(pm).value()});
  }
  return maps;
}

// Generated exact maps: every family, with the chart scrambling and the 3D jitter of
// `hexquant generate`, at resolution 2 (a few thousand tets each).
std::vector<NamedMap> generated_maps() {
  struct Spec {
    std::string name;
    ShapeKind kind;
    int valence, boxes;
    bool scramble;
    double jitter;
    std::uint64_t seed;
  };
  std::vector<Spec> specs = {{"box scrambled jitter", ShapeKind::Box, 0, 0, true, 0.3, 1},
                             {"ring", ShapeKind::Ring, 0, 0, false, 0.0, 1},
                             {"ring jitter", ShapeKind::Ring, 0, 0, false, 0.3, 2}};
  for (int k : {3, 5, 6})
    specs.push_back({"prism-" + std::to_string(k) + " scrambled", ShapeKind::Prism, k, 0, true, 0.0,
                     static_cast<std::uint64_t>(k)});
  for (std::uint64_t seed = 1; seed <= 6; ++seed)
    specs.push_back({"polycube " + std::to_string(seed) + (seed % 2 ? " jitter" : " scrambled"),
                     ShapeKind::Polycube, 0, 5, seed % 2 == 0, seed % 2 ? 0.3 : 0.0, seed});
  std::vector<NamedMap> maps;
  for (const Spec& sp : specs) {
    GenerateOptions g;
    g.shape = sp.kind;
    g.prism_valence = sp.valence;
    g.random_boxes = sp.boxes;
    g.resolution = 2;
    g.seed = sp.seed;
    g.scramble = sp.scramble;
    g.scramble_seed = sp.seed + 100;
    g.jitter = sp.jitter;
    auto s = generate(g);
    if (s) maps.push_back({sp.name, std::move(s->mesh)});
  }
  return maps;
}

void bench_pipeline(const Options& o, const std::vector<NamedMap>& maps) {
  std::printf(
      "\n== float-born dataset end to end: noisy copy (doubles, noise relative to the "
      "parametric bbox) -> sanitize -> trace -> quantize -> map -> mesh, N = %g ==\n",
      o.hexes);
  std::printf(
      "(wall and CPU seconds of the child process, limit %.0f CPU s; ratio = smallest traced "
      "tet volume / its input tet's)\n",
      o.limit);
  std::vector<std::vector<PipelineRun>> runs(o.levels.size());
  for (std::size_t i = 0; i < o.levels.size(); ++i) {
    std::printf("\n-- noise %.0e --\n", o.levels[i]);
    std::printf("%-36s %7s %7s %6s %9s %6s %6s %6s %7s %7s  %s\n", "file", "tets", "traced", "x",
                "ratio", "hexes", "minSJ", "redraw", "wall s", "cpu s", "result");
    for (const NamedMap& nm : maps) {
      const PipelineRun r = run_noisy(nm.exact, o.levels[i], o.hexes, o.limit, o.log);
      runs[i].push_back(r);
      std::printf("%-36s %7d %7d %6.2f %9.2e %6lld %6.3f %6d %7.2f %7.2f  %s%s%.100s\n",
                  nm.name.c_str(), nm.exact.mesh.n_tets(), r.tets,
                  r.tets_in > 0 ? static_cast<double>(r.tets) / r.tets_in : 0.0, r.ratio, r.hexes,
                  r.min_sj, r.redrawn, r.seconds, r.cpu,
                  r.valid ? "valid" : ("FAILED at " + r.stage).c_str(),
                  r.valid || r.verdict.empty() ? "" : ": ", r.valid ? "" : r.verdict.c_str());
      std::fflush(stdout);
    }
  }
  std::printf("\n%-8s %12s %10s %12s %12s %12s\n", "noise", "valid", "rate", "median x",
              "median cpu", "min ratio");
  for (std::size_t i = 0; i < o.levels.size(); ++i) {
    int valid = 0;
    std::vector<double> x, cpu;
    double mr = 1;
    for (const auto& r : runs[i]) {
      valid += r.valid;
      if (r.tets_in > 0) x.push_back(static_cast<double>(r.tets) / r.tets_in);
      cpu.push_back(r.cpu);
      if (r.finished) mr = std::min(mr, r.ratio);
    }
    const int n = static_cast<int>(runs[i].size());
    std::printf("%-8.0e %5d / %-4d %9.1f%% %12.2f %12.2f %12.2e\n", o.levels[i], valid, n,
                n ? 100.0 * valid / n : 0.0, median(x), median(cpu), mr);
  }
}

void bench_refined(const Options& o, const std::string& file) {
  auto pm = load_param_mesh(file);
  if (!pm) return;
  std::printf("\n== sanitize on %s refined (CPU seconds; noise relative to the bbox) ==\n",
              short_name(file).c_str());
  std::printf("%-6s %8s %7s %8s %9s %9s %9s  %s\n", "levels", "tets", "noise", "floor", "sec",
              "us/tet", "max disp", "result");
  for (int levels : {0, 1, 2}) {
    auto fine = refine(*pm, levels);
    if (!fine) continue;
    for (double noise : o.levels) {
      const ParamMesh noisy = test::perturb(*fine, noise, 2024);
      for (double floor : {SanitizeOptions{}.snap_absolute, 0.0}) {
        SanitizeOptions so;
        so.snap_absolute = floor;
        CpuTimer sw;
        auto r = sanitize(noisy, so);
        const double sec = sw.seconds();
        const int n = noisy.mesh.n_tets();
        std::printf("%-6d %8d %7.0e %8.0e %9.3f %9.2f %9.2e  %.100s\n", levels, n, noise, floor,
                    sec, 1e6 * sec / n, r ? r->report.max_displacement_relative : 0.0,
                    r ? (r->report.verification.ok() ? "truly seamless" : "NOT VERIFIED")
                      : r.error().message.c_str());
        std::fflush(stdout);
      }
    }
  }
}

// --diagnose: where the needles of one noisy file come from. Sanitizes (verbose), traces, and for
// every traced tet thinner than 1e-9 of its input tet reports the smallest gap between a traced
// coordinate and a coordinate of the input tet's vertices (over the input tet's longest edge):
// a wall passing that close to an input vertex without meeting it cuts the needle.
double param_volume(const ParamMesh& pm, int t) {
  const Vec3d a = pm.param_d(t, 0);
  return dot(cross(pm.param_d(t, 1) - a, pm.param_d(t, 2) - a), pm.param_d(t, 3) - a) / 6;
}

void bench_diagnose(const Options& o, const std::vector<NamedMap>& maps) {
  for (const NamedMap& nm : maps) {
    for (double noise : o.levels) {
      std::printf("\n== %s noise %.0e ==\n", nm.name.c_str(), noise);
      ParamMesh pm = test::perturb_positive(nm.exact, noise, 2024);
      SanitizeOptions so;
      so.align_walls = pm.has_walls;
      so.logger = Logger::stderr_logger(LogLevel::Verbose);
      CpuTimer sw;
      auto s = ensure_truly_seamless(pm, so);
      if (!s) {
        std::printf("sanitize failed: %s\n", s.error().message.c_str());
        continue;
      }
      const StructureReport& st = s->structure;
      std::printf(
          "sanitize %.2f s: tol %.2g, abs %.2g, noise %.2g, planes %d, ties %d, merges %d, near "
          "%d, released %d/%d, "
          "merges dropped %d, dropped %d\n",
          sw.seconds(), st.tolerance, st.tolerance_absolute, st.noise, st.planes, st.vertex_rows,
          st.merge_rows, st.near_misses, st.released_vertices, st.released_merges,
          st.merges_dropped, st.dropped);
      sw.reset();
      auto tr = trace_motorcycle_complex(pm, trace_options(ComplexSource{}));
      if (!tr) {
        std::printf("trace failed: %s\n", tr.error().message.c_str());
        continue;
      }
      std::printf("trace %.2f s: %d -> %d tets, min ratio %.3g\n", sw.seconds(), tr->stats.tets_in,
                  tr->stats.tets, tr->stats.min_volume_ratio);
      const ParamMesh& out = tr->mesh;
      int shown = 0;
      std::vector<int> decade(20, 0);
      for (int t = 0; t < out.mesh.n_tets(); ++t) {
        const int in = tr->input_tet[t];
        const double ratio = param_volume(out, t) / param_volume(pm, in);
        if (!(ratio < 1e-9)) continue;
        double l = 0;
        for (int i = 0; i < 4; ++i)
          for (int j = i + 1; j < 4; ++j)
            l = std::max(l, norm(pm.param_d(in, j) - pm.param_d(in, i)));
        double best = INFINITY;
        int bk = -1, bv = -1;
        for (int k = 0; k < 3; ++k)
          for (int i = 0; i < 4; ++i)
            for (int j = 0; j < 4; ++j) {
              const double g = std::fabs(out.param_d(t, i)[k] - pm.param_d(in, j)[k]);
              if (g > 0 && g < best) best = g, bk = k, bv = pm.mesh.tet(in)[j];
            }
        const int d = std::clamp(static_cast<int>(-std::floor(std::log10(best / l))), 0, 19);
        ++decade[d];
        if (shown++ < 12)
          std::printf("  tet %d (input %d) ratio %.2e: gap %.2e of L = %.3g, axis %d, vertex %d\n",
                      t, in, ratio, best / l, l, bk, bv);
      }
      std::printf("needles (ratio < 1e-9): %d; smallest gap / L by decade:", shown);
      for (int d = 0; d < 20; ++d)
        if (decade[d]) std::printf(" 1e-%d:%d", d, decade[d]);
      std::printf("\n");
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  bool hexes_given = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--reps") && i + 1 < argc) {
      o.reps = std::max(1, std::atoi(argv[++i]));
    } else if (!std::strcmp(argv[i], "--quick")) {
      o.quick = true;
      o.reps = 1;
    } else if (!std::strcmp(argv[i], "--walls")) {
      o.walls = true;
    } else if (!std::strcmp(argv[i], "--data") && i + 1 < argc) {
      o.data = argv[++i];
    } else if (!std::strcmp(argv[i], "--pipeline")) {
      o.pipeline = true;
    } else if (!std::strcmp(argv[i], "--diagnose")) {
      o.diagnose = true;
    } else if (!std::strcmp(argv[i], "--refined")) {
      o.refined = true;
    } else if (!std::strcmp(argv[i], "--generated")) {
      o.generated = true;
      if (!hexes_given) o.hexes = 200;
    } else if (!std::strcmp(argv[i], "--levels") && i + 1 < argc) {
      o.levels.clear();
      for (char* tok = std::strtok(argv[++i], ","); tok; tok = std::strtok(nullptr, ","))
        o.levels.push_back(std::atof(tok));
    } else if (!std::strcmp(argv[i], "--hexes") && i + 1 < argc) {
      o.hexes = std::atof(argv[++i]);
      hexes_given = true;
    } else if (!std::strcmp(argv[i], "--limit") && i + 1 < argc) {
      o.limit = std::atof(argv[++i]);
    } else if (!std::strcmp(argv[i], "--log") && i + 1 < argc) {
      o.log = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--filter") && i + 1 < argc) {
      o.filter = argv[++i];
    } else {
      std::fprintf(stderr,
                   "usage: bench_sanitize [--reps N] [--quick] [--data DIR] [--walls] [--pipeline "
                   "[--levels a,b,..] [--hexes N] [--limit S] [--filter SUBSTR]] [--generated]\n");
      return 64;
    }
  }
  namespace fs = std::filesystem;
  std::vector<std::string> files;
  const fs::path samples = fs::path(o.data) / "mc3d-samples";
  if (fs::is_directory(samples)) {
    for (const auto& e : fs::recursive_directory_iterator(samples))
      if (e.path().extension() == ".hexex") files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
  }
  for (const char* f : {"mc3d-tests/hand.hexex", "mc3d-tests/fancy_ring.hexex"})
    if (fs::exists(fs::path(o.data) / f)) files.push_back((fs::path(o.data) / f).string());
  if (o.walls) {
    bench_walls(o, files);
    return 0;
  }
  if (o.pipeline || o.diagnose) {
    std::vector<std::string> chosen;
    for (const auto& f : files)
      if (f.find("mc3d-samples") != std::string::npos && f.find(o.filter) != std::string::npos)
        chosen.push_back(f);
    if (o.diagnose) {
      bench_diagnose(o, load_maps(chosen));
    } else {
      bench_pipeline(o, load_maps(chosen));
    }
    return 0;
  }
  if (o.refined) {
    const std::string want = o.filter.empty() ? "Singularity-Restricted_Field_fandisk" : o.filter;
    for (const auto& f : files)
      if (f.find(want) != std::string::npos) {
        bench_refined(o, f);
        break;
      }
    return 0;
  }
  if (o.generated) {
    std::vector<NamedMap> maps;
    for (NamedMap& nm : generated_maps())
      if (nm.name.find(o.filter) != std::string::npos) maps.push_back(std::move(nm));
    bench_pipeline(o, maps);
    return 0;
  }
  if (o.quick && files.size() > 4) files.erase(files.begin() + 2, files.end() - 2);
  bench_check(o, files);

  std::vector<Case> cases;
  for (const char* f : {"mc3d-tests/hand.hexex", "mc3d-tests/fancy_ring.hexex",
                        "mc3d-samples/hex-me/s01b_cube_MC.hexex",
                        "mc3d-samples/hex-me/s13u_cube_rounded_2_MC.hexex",
                        "mc3d-samples/singularity-constrained-fields/broken_bullet_MC.hexex"}) {
    if (o.quick && cases.size() == 2) break;
    auto pm = load_param_mesh((fs::path(o.data) / f).string());
    if (pm) cases.push_back({short_name(f), std::move(pm).value()});
  }
  cases.push_back({"prism5 scrambled/tet", test::scramble(test::wedge_prism(5, 4, 4), 0, 3)});
  bench_sanitize(o, cases);
  bench_scaling(o);
  return 0;
}
