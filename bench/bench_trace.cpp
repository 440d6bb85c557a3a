// SPDX-License-Identifier: MIT
// Benchmark of motorcycle tracing: per file input tets, refined tets, walls, blocks before/after
// reduction, median time per stage over R runs, peak memory (each file runs in a child process
// so that its peak resident set is its own), and the stored complex's block count for reference.
//
// Usage: bench_trace [--runs R] [FILE...]   (default: every mc3d-samples file and the
// mc3d-tests maps hand, hand_q, fancy_ring, fancy_ring_q, rockerarm_q)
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
#include "trace/trace.h"

namespace {

using namespace hexquant;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

// Runs in the child: prints one result line to `fd`.
int bench_file(const std::string& path, int runs, int fd) {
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
  std::vector<double> total, trace, blocks, reduce, check;
  TraceStats st;
  for (int r = 0; r < runs; ++r) {
    Stopwatch sw;
    auto res = trace_motorcycle_complex(*pm);
    const double t = sw.seconds();
    if (!res) {
      dprintf(fd, "ERROR %s\n", res.error().message.c_str());
      return 1;
    }
    Stopwatch csw;
    auto ok = validate_trace(*pm, *res);
    if (!ok) {
      dprintf(fd, "ERROR %s\n", ok.error().message.c_str());
      return 1;
    }
    check.push_back(csw.seconds());
    st = res->stats;
    total.push_back(t);
    trace.push_back(st.seconds_spawn + st.seconds_trace);
    blocks.push_back(st.seconds_blocks + st.seconds_split);
    reduce.push_back(st.seconds_reduce);
  }
  dprintf(fd, "OK %d %d %d %d %d %d %d %.4f %.4f %.4f %.4f %.4f\n", st.tets_in, st.tets, st.walls,
          st.before_reduction.blocks, st.after_reduction.blocks, st.toroidal_found, stored,
          median(trace), median(blocks), median(reduce), median(total), median(check));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 3;
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--runs" && i + 1 < argc) {
      runs = std::max(1, std::atoi(argv[++i]));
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
  std::printf("motorcycle tracing, median of %d runs (seconds), peak RSS per file\n", runs);
  std::printf("%-44s %7s %7s %6s %6s %5s %5s %4s %6s %7s %7s %7s %7s %7s %7s %8s\n", "file", "tets_in",
              "tets", "ratio", "walls", "blk0", "blk", "tor", "stored", "trace", "blocks", "reduce",
              "total", "check", "us/tet", "peak_MB");
  std::vector<double> per_tet;
  for (const std::string& f : files) {
    int pipefd[2];
    if (pipe(pipefd) != 0) return 1;
    const pid_t pid = fork();
    if (pid == 0) {
      close(pipefd[0]);
      _exit(bench_file(f, runs, pipefd[1]));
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
    if (name.size() > 44) name = name.substr(name.size() - 44);
    int tin, tout, walls, b0, b1, tor, stored;
    double tr, bl, re, tot, chk;
    if (std::sscanf(line.c_str(), "OK %d %d %d %d %d %d %d %lf %lf %lf %lf %lf", &tin, &tout, &walls, &b0,
                    &b1, &tor, &stored, &tr, &bl, &re, &tot, &chk) == 12) {
      per_tet.push_back(1e6 * tot / tin);
      std::printf("%-44s %7d %7d %6.2f %6d %5d %5d %4d %6s %7.3f %7.3f %7.3f %7.3f %7.3f %7.1f %8.1f\n",
                  name.c_str(), tin, tout, double(tout) / tin, walls, b0, b1, tor,
                  stored >= 0 ? std::to_string(stored).c_str() : "-", tr, bl, re, tot, chk,
                  1e6 * tot / tin, ru.ru_maxrss / 1024.0);
    } else {
      std::printf("%-44s %s", name.c_str(), line.empty() ? "crashed\n" : line.c_str());
    }
    std::fflush(stdout);
  }
  std::printf("median total time per input tet: %.1f us over %zu files\n", median(per_tet), per_tet.size());
  return 0;
}
