// SPDX-License-Identifier: MIT
// Foundation benchmark: reading and exact analysis per dataset file, and the growth of their cost
// with mesh size on refine levels 0..3 of one file (expected: linear, constant us per tet).
//
//   bench_foundation [DATA_DIR] [--runs N]
//
// Times are medians of N runs (default 3), in milliseconds of process CPU time (the stages are
// single-threaded; CPU time is robust against other jobs on a shared machine, wall time is not).
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <unistd.h>

#include "core/log.h"
#include "generate/generate.h"
#include "io/hexex.h"
#include "param/param.h"

namespace fs = std::filesystem;
using namespace hexquant;

namespace {

/// Process CPU time in seconds since construction.
class CpuTimer {
 public:
  CpuTimer() { reset(); }
  void reset() { start_ = now(); }
  double seconds() const { return now() - start_; }

 private:
  static double now() {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  }
  double start_ = 0;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Timing {
  int tets = 0;
  double parse_ms = 0, build_ms = 0, analysis_ms = 0;
  double read_ms() const { return parse_ms + build_ms; }
  double us_per_tet() const { return 1000.0 * (read_ms() + analysis_ms) / std::max(1, tets); }
  bool ok = false;
  std::string error;
};

// read = parse the text (read_hexex) + build topology and charts (make_param_mesh).
Timing measure(const std::string& path, int runs) {
  Timing t;
  std::vector<double> parse, build, analysis;
  for (int r = 0; r < runs; ++r) {
    CpuTimer sw;
    auto file = read_hexex(path);
    parse.push_back(1000 * sw.seconds());
    if (!file) {
      t.error = file.error().message;
      return t;
    }
    sw.reset();
    auto pm = make_param_mesh(std::move(file).value());
    build.push_back(1000 * sw.seconds());
    if (!pm) {
      t.error = pm.error().message;
      return t;
    }
    sw.reset();
    const ParamAnalysis pa = analyze(*pm);
    analysis.push_back(1000 * sw.seconds());
    t.tets = pm->mesh.n_tets();
    if (pa.singular_edges.size() > static_cast<std::size_t>(pm->mesh.n_edges())) std::abort();
  }
  t.parse_ms = median(parse);
  t.build_ms = median(build);
  t.analysis_ms = median(analysis);
  t.ok = true;
  return t;
}

std::string short_name(const fs::path& p) {
  std::string s = p.parent_path().filename().string() + "/" + p.stem().string();
  if (s.size() > 58) s = s.substr(0, 26) + "..." + s.substr(s.size() - 29);
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  std::string data = HEXQUANT_DATA_DIR;
  int runs = 3;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--runs" && i + 1 < argc) {
      runs = std::max(1, std::atoi(argv[++i]));
    } else {
      data = a;
    }
  }
  if (!fs::is_directory(data)) {
    std::fprintf(stderr, "bench_foundation: data directory %s not found\n", data.c_str());
    return 1;
  }
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(fs::path(data) / "mc3d-samples"))
    if (e.path().extension() == ".hexex") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const char* f : {"hand.hexex", "fancy_ring.hexex", "rockerarm_q.hexex"})
    files.push_back(fs::path(data) / "mc3d-tests" / f);

  std::printf("Reading and exact analysis (median of %d runs, CPU ms)\n", runs);
  std::printf("%-58s %7s %7s %8s %8s %8s %8s %7s\n", "file", "tets", "MB", "parse", "build",
              "read", "analyze", "us/tet");
  double total_tets = 0, total_ms = 0;
  for (const fs::path& p : files) {
    const Timing t = measure(p.string(), runs);
    const double mb = static_cast<double>(fs::file_size(p)) / (1 << 20);
    if (!t.ok) {
      std::printf("%-58s  error: %s\n", short_name(p).c_str(), t.error.c_str());
      continue;
    }
    std::printf("%-58s %7d %7.2f %8.1f %8.1f %8.1f %8.1f %7.2f\n", short_name(p).c_str(), t.tets, mb,
                t.parse_ms, t.build_ms, t.read_ms(), t.analysis_ms, t.us_per_tet());
    total_tets += t.tets;
    total_ms += t.read_ms() + t.analysis_ms;
  }
  std::printf("%-58s %7.0f %7s %8s %8s %8s %8s %7.2f\n\n", "all files", total_tets, "", "", "", "",
              "", 1000 * total_ms / total_tets);

  const fs::path cylinder = fs::path(data) / "mc3d-samples/metamesh-guided-hexalab" /
                            "2017_-_Explicit_Cylindrical_Maps_for_General_Tubular_Shapes_cylinder_"
                            "grid_MC.hexex";
  auto base = load_param_mesh(cylinder.string());
  if (!base) {
    std::fprintf(stderr, "bench_foundation: %s\n", base.error().message.c_str());
    return 1;
  }
  const fs::path tmp = fs::temp_directory_path() / ("bench_foundation_" + std::to_string(::getpid()));
  fs::create_directories(tmp);
  std::printf("Scaling: refine levels of %s (read+analysis median of %d runs, CPU ms)\n",
              short_name(cylinder).c_str(), runs);
  std::printf("%5s %9s %8s %9s %9s %9s %9s %9s %7s %7s\n", "level", "tets", "MB", "refine",
              "write", "parse", "build", "analyze", "us/tet", "ratio");
  double us0 = 0;
  for (int level = 0; level <= 3; ++level) {
    CpuTimer sw;
    auto refined = refine(*base, level);
    const double refine_ms = 1000 * sw.seconds();
    if (!refined) {
      std::fprintf(stderr, "bench_foundation: %s\n", refined.error().message.c_str());
      return 1;
    }
    const fs::path file = tmp / ("level" + std::to_string(level) + ".hexex");
    sw.reset();
    if (!write_hexex(file.string(), to_hexex(std::move(*refined)))) return 1;
    const double write_ms = 1000 * sw.seconds();
    refined = Error{};  // free the in-memory copy before measuring
    const Timing t = measure(file.string(), runs);
    if (!t.ok) {
      std::fprintf(stderr, "bench_foundation: %s\n", t.error.c_str());
      return 1;
    }
    if (level == 0) us0 = t.us_per_tet();
    std::printf("%5d %9d %8.1f %9.1f %9.1f %9.1f %9.1f %9.1f %7.2f %7.2f\n", level, t.tets,
                static_cast<double>(fs::file_size(file)) / (1 << 20), refine_ms, write_ms,
                t.parse_ms, t.build_ms, t.analysis_ms, t.us_per_tet(), t.us_per_tet() / us0);
    fs::remove(file);
  }
  fs::remove_all(tmp);
  return 0;
}
