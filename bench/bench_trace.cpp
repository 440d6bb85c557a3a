// SPDX-License-Identifier: MIT
// Benchmark of the MC as every command obtains it (motorcycle_complex_for: trace, check the trace,
// build the MC) plus the MC validator: per file input tets, refined tets, walls, blocks
// before/after reduction, the stored walls' block count for reference, splits, whether the MC is
// valid (validator, Euler characteristic, block count == the tracer's), median time per stage over
// R runs and peak memory (each file runs in a child process so that its peak resident set is its
// own).
//
// Usage: bench_trace [--runs R] [--no-reduce] [--no-keep-singular-walls] [--no-split-self-adjacent]
//                    [FILE...]   (default: every mc3d-samples file and the mc3d-tests maps hand,
//                    hand_q, fancy_ring, fancy_ring_q, rockerarm_q)
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "core/log.h"
#include "param/param.h"
#include "mc/mc.h"
#include "trace/trace.h"

namespace {

using namespace hexquant;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

struct BenchConfig {
  int runs = 3;
  ComplexSource source;  // QGP3D's defaults (trace.h), adjustable by flags
};

// Runs in the child: traces, builds and validates the MC `runs` times and prints one result line
// to `fd`.
int bench_file(const std::string& path, const BenchConfig& cfg, int fd) {
  auto pm = load_param_mesh(path);
  if (!pm) {
    dprintf(fd, "ERROR %s\n", pm.error().message.c_str());
    return 1;
  }
  int stored = -1;
  if (pm->has_walls) {
    auto c = count_complex(*pm);
    if (c) stored = c->blocks;
  }
  std::vector<double> total, trace, check, build, valid_s;
  TraceStats st;
  int mc_blocks = 0, failures = 0;
  bool euler = false;
  for (int r = 0; r < cfg.runs; ++r) {
    Stopwatch sw;
    auto res = motorcycle_complex_for(*pm, cfg.source);
    if (!res) {
      dprintf(fd, "ERROR %s\n", res.error().message.c_str());
      return 1;
    }
    Stopwatch vsw;
    const McValidation v = validate(res->mc, res->mesh, res->analysis);
    valid_s.push_back(vsw.seconds());
    total.push_back(sw.seconds());
    double tr = 0, ch = 0, bu = 0;
    for (const auto& [name, sec] : res->seconds) {
      if (name == "trace") {
        tr += sec;
      } else if (name == "trace_check") {
        ch += sec;
      } else {
        bu += sec;  // analyze + build_*
      }
    }
    trace.push_back(tr);
    check.push_back(ch);
    build.push_back(bu);
    st = res->trace;
    mc_blocks = res->mc.n_blocks();
    failures = v.n_failures;
    euler = euler_characteristic(res->mc) == euler_characteristic(res->mesh.mesh);
  }
  dprintf(fd, "OK %d %d %d %d %d %d %d %d %d %d %d %.4f %.4f %.4f %.4f %.4f\n", st.tets_in, st.tets,
          st.walls, st.before_reduction.blocks, st.after_reduction.blocks, mc_blocks,
          st.toroidal_found, st.self_adjacent_splits, stored, failures, euler ? 1 : 0, median(trace),
          median(check), median(build), median(valid_s), median(total));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  BenchConfig cfg;
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--runs" && i + 1 < argc) {
      cfg.runs = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--no-reduce") {
      cfg.source.reduce = false;
    } else if (a == "--no-keep-singular-walls") {
      cfg.source.keep_singular_walls = false;
    } else if (a == "--no-split-self-adjacent") {
      cfg.source.split_self_adjacent = false;
    } else {
      files.push_back(a);
    }
  }
  const std::string data = HEXQUANT_DATA_DIR;
  if (files.empty()) {
    if (std::filesystem::exists(data + "/mc3d-samples")) {
      for (const auto& e : std::filesystem::recursive_directory_iterator(data + "/mc3d-samples"))
        if (e.path().extension() == ".hexex") files.push_back(e.path().string());
      std::sort(files.begin(), files.end());
    }
    for (const char* f : {"hand", "hand_q", "fancy_ring", "fancy_ring_q", "rockerarm_q"}) {
      const std::string p = data + "/mc3d-tests/" + f + ".hexex";
      if (std::filesystem::exists(p)) files.push_back(p);
    }
  }
  if (files.empty()) {
    std::fprintf(stderr, "no input files (../shared/data absent?)\n");
    return 1;
  }
  std::printf("motorcycle tracing + MC build + MC validation, median of %d runs (seconds), peak RSS "
              "per file; reduce %s, keep singular walls %s, split self-adjacent %s\n",
              cfg.runs, cfg.source.reduce ? "on" : "off", cfg.source.keep_singular_walls ? "on" : "off",
              cfg.source.split_self_adjacent ? "on" : "off");
  std::printf("%-40s %7s %7s %5s %6s %5s %5s %6s %4s %4s %5s %7s %7s %7s %7s %7s %6s %7s\n", "file",
              "tets_in", "tets", "ratio", "walls", "blk0", "blk", "stored", "tor", "sadj", "valid",
              "trace", "tcheck", "build", "valid", "total", "us/tet", "peak_MB");
  std::vector<double> per_tet;
  int n_valid = 0, n_ok = 0, n_le_stored = 0, n_stored = 0;
  for (const std::string& f : files) {
    int pipefd[2];
    if (pipe(pipefd) != 0) return 1;
    std::fflush(stdout);
    const pid_t pid = fork();
    if (pid == 0) {
      close(pipefd[0]);
      _exit(bench_file(f, cfg, pipefd[1]));
    }
    close(pipefd[1]);
    std::string line;
    char buf[512];
    ssize_t n;
    while ((n = read(pipefd[0], buf, sizeof buf)) > 0) line.append(buf, static_cast<std::size_t>(n));
    close(pipefd[0]);
    int status = 0;
    rusage ru{};
    wait4(pid, &status, 0, &ru);
    std::string name = std::filesystem::path(f).filename().string();
    if (name.size() > 40) name = name.substr(name.size() - 40);
    int tin, tout, walls, b0, b1, bmc, tor, sadj, stored, failures, euler;
    double tr, ch, bu, va, tot;
    if (std::sscanf(line.c_str(), "OK %d %d %d %d %d %d %d %d %d %d %d %lf %lf %lf %lf %lf", &tin, &tout,
                    &walls, &b0, &b1, &bmc, &tor, &sadj, &stored, &failures, &euler, &tr, &ch, &bu, &va,
                    &tot) == 16) {
      ++n_ok;
      const bool valid = failures == 0 && euler == 1 && bmc == b1;
      n_valid += valid;
      if (stored >= 0) {
        ++n_stored;
        n_le_stored += b1 <= stored;
      }
      per_tet.push_back(1e6 * tot / tin);
      std::printf("%-40s %7d %7d %5.2f %6d %5d %5d %6s %4d %4d %5s %7.3f %7.3f %7.3f %7.3f %7.3f %6.1f %7.1f\n",
                  name.c_str(), tin, tout, double(tout) / tin, walls, b0, b1,
                  stored >= 0 ? std::to_string(stored).c_str() : "-", tor, sadj, valid ? "yes" : "NO", tr,
                  ch, bu, va, tot, 1e6 * tot / tin, ru.ru_maxrss / 1024.0);
    } else {
      std::printf("%-40s %s", name.c_str(), line.empty() ? "crashed\n" : line.c_str());
    }
    std::fflush(stdout);
  }
  std::printf("%d of %zu files traced, %d valid MCs; blocks after reduction <= stored on %d of %d files "
              "with stored walls\n",
              n_ok, files.size(), n_valid, n_le_stored, n_stored);
  std::printf("median total time per input tet: %.1f us over %zu files\n", median(per_tet), per_tet.size());
  return 0;
}
