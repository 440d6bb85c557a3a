// SPDX-License-Identifier: MIT
// bench_mc [--reps N] [FILE|DIR ...]: motorcycle complex construction and validation per dataset
// file (default: every .hexex under ../shared/data/mc3d-samples). Prints per file the counts and
// the median build / validate times over N repetitions, and the time per tet, whose spread over
// files of different sizes shows whether the cost grows linearly.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "core/log.h"
#include "mc/mc.h"

namespace fs = std::filesystem;
using namespace hexquant;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

void collect(const fs::path& p, std::vector<std::string>& out) {
  if (fs::is_directory(p)) {
    for (const auto& e : fs::recursive_directory_iterator(p))
      if (e.path().extension() == ".hexex") out.push_back(e.path().string());
  } else {
    out.push_back(p.string());
  }
}

}  // namespace

int main(int argc, char** argv) {
  int reps = 3;
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--reps" && i + 1 < argc) {
      reps = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--help" || a == "-h") {
      std::printf("usage: bench_mc [--reps N] [FILE|DIR ...]\n");
      return 0;
    } else {
      collect(a, files);
    }
  }
  if (files.empty()) collect(fs::path(HEXQUANT_DATA_DIR) / "mc3d-samples", files);
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    std::fprintf(stderr, "bench_mc: no input files\n");
    return 1;
  }

  std::printf("%-44s %6s %5s %6s %5s %5s %9s %9s %8s %8s %s\n", "file", "tets", "blks", "patch",
              "arcs", "nodes", "build_ms", "valid_ms", "us/tet_b", "us/tet_v", "ok");
  std::vector<double> per_tet_build, per_tet_validate;
  double total_build = 0, total_validate = 0;
  int failures = 0;
  for (const auto& path : files) {
    auto pm = load_param_mesh(path);
    std::string name = fs::path(path).filename().string();
    if (name.size() > 44) name = "..." + name.substr(name.size() - 41);
    if (!pm) {
      std::printf("%-44s error: %s\n", name.c_str(), pm.error().message.c_str());
      ++failures;
      continue;
    }
    const ParamAnalysis pa = analyze(*pm);
    std::vector<double> tb, tv;
    MotorcycleComplex mc;
    bool ok = true;
    for (int r = 0; r < reps && ok; ++r) {
      Stopwatch sw;
      auto built = build_motorcycle_complex(*pm, pa);
      tb.push_back(sw.seconds());
      if (!built) {
        std::printf("%-44s build error: %s\n", name.c_str(), built.error().message.c_str());
        ok = false;
        break;
      }
      mc = std::move(built).value();
      sw.reset();
      const McValidation v = validate(mc, *pm, pa);
      tv.push_back(sw.seconds());
      ok = v.ok();
    }
    if (tv.empty()) {
      ++failures;
      continue;
    }
    const int nt = pm->mesh.n_tets();
    const double b = median(tb), v = median(tv);
    total_build += b;
    total_validate += v;
    per_tet_build.push_back(1e6 * b / nt);
    per_tet_validate.push_back(1e6 * v / nt);
    failures += !ok;
    std::printf("%-44s %6d %5d %6d %5d %5d %9.1f %9.1f %8.1f %8.1f %s\n", name.c_str(), nt,
                mc.n_blocks(), mc.n_patches(), mc.n_arcs(), mc.n_nodes(), 1e3 * b, 1e3 * v,
                1e6 * b / nt, 1e6 * v / nt, ok ? "yes" : "NO");
  }
  if (!per_tet_build.empty()) {
    auto spread = [](const std::vector<double>& x) {
      return *std::max_element(x.begin(), x.end()) / *std::min_element(x.begin(), x.end());
    };
    std::printf("\n%zu files, %d repetitions (medians): build %.2f s, validate %.2f s total\n",
                per_tet_build.size(), reps, total_build, total_validate);
    std::printf("us per tet: build median %.1f (max/min ratio %.2f), validate median %.1f "
                "(max/min ratio %.2f)\n",
                median(per_tet_build), spread(per_tet_build), median(per_tet_validate),
                spread(per_tet_validate));
  }
  return failures ? 1 : 0;
}
