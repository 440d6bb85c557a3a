// SPDX-License-Identifier: MIT
// Quantization benchmark: every dataset file at the coarsest setting (s = 0) for the three value
// ranges, next to the paper's Table 1 where ../shared/data/paper_anchors.csv has a row, with the
// time per arc (median over --runs runs, process CPU time; wall time in parentheses).
//   bench_quantize [--runs N] [--scale S] [DATA_DIR]
#include <algorithm>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core/log.h"
#include "mc/mc.h"
#include "param/param.h"
#include "quantize/quantize.h"

using namespace hexquant;
namespace fs = std::filesystem;

namespace {

double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// path -> {t1_Zpos, t1_Znonneg, t1_Z}
std::map<std::string, std::array<std::string, 3>> read_anchors(const std::string& dir) {
  std::map<std::string, std::array<std::string, 3>> out;
  std::ifstream in(dir + "/paper_anchors.csv");
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) f.push_back(cell);
    if (f.size() >= 5) out[f[0]] = {f[2], f[3], f[4]};
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 3;
  double scale = 0;
  std::string dir = HEXQUANT_DATA_DIR;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--runs" && i + 1 < argc) {
      runs = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--scale" && i + 1 < argc) {
      scale = std::atof(argv[++i]);
    } else {
      dir = a;
    }
  }
  std::vector<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir + "/mc3d-samples"))
    if (e.path().extension() == ".hexex") files.push_back(fs::relative(e.path(), dir).string());
  std::sort(files.begin(), files.end());
  const auto anchors = read_anchors(dir);
  const ArcRange ranges[3] = {ArcRange::Positive, ArcRange::NonNegative, ArcRange::Integer};

  std::printf("quantization at s = %g, median of %d runs (CPU ms per arc; wall in parentheses)\n",
              scale, runs);
  std::printf("%-44s %5s | %17s | %17s | %17s | %6s %6s %6s | %5s %5s\n", "file", "arcs",
              "Z>0 ours/paper", "Z>=0 ours/paper", "Z ours/paper", "ms/a+", "ms/a0", "ms/aZ",
              "itZ", "sepZ");
  std::vector<double> all_ms[3];
  int matches[3] = {0, 0, 0}, rows[3] = {0, 0, 0}, invalid = 0;
  for (const auto& rel : files) {
    auto pm = load_param_mesh(dir + "/" + rel);
    if (!pm) {
      std::printf("%s: %s\n", rel.c_str(), pm.error().message.c_str());
      continue;
    }
    const ParamAnalysis pa = analyze(*pm);
    auto mc = build_motorcycle_complex(*pm, pa);
    if (!mc) {
      std::printf("%s: %s\n", rel.c_str(), mc.error().message.c_str());
      continue;
    }
    std::string cells[3];
    double ms[3] = {0, 0, 0}, wall[3] = {0, 0, 0};
    int iterations = 0, separation = 0;
    for (int r = 0; r < 3; ++r) {
      std::vector<double> cpu, wl;
      std::int64_t hexes = -1;
      for (int k = 0; k < runs; ++k) {
        QuantizeOptions qo;
        qo.scale = scale;
        qo.range = ranges[r];
        const double c0 = cpu_seconds();
        Stopwatch sw;
        auto q = quantize(*mc, qo);
        cpu.push_back(cpu_seconds() - c0);
        wl.push_back(sw.seconds());
        if (!q) {
          hexes = -1;
          break;
        }
        hexes = q->hexes;
        iterations = q->iterations;
        separation = q->constraints.separation;
        if (k == 0 && !check_quantization(*mc, q->length).valid) ++invalid;
      }
      ms[r] = 1000 * median(cpu) / std::max(1, mc->n_arcs());
      wall[r] = 1000 * median(wl) / std::max(1, mc->n_arcs());
      all_ms[r].push_back(ms[r]);
      const auto it = anchors.find(rel);
      const std::string paper = it != anchors.end() ? it->second[r] : "-";
      if (it != anchors.end()) {
        ++rows[r];
        matches[r] += paper == std::to_string(hexes);
      }
      char buf[64];
      std::snprintf(buf, sizeof(buf), "%7lld / %-7s", static_cast<long long>(hexes), paper.c_str());
      cells[r] = buf;
    }
    std::string name = fs::path(rel).filename().string();
    if (name.size() > 44) name = name.substr(0, 20) + "..." + name.substr(name.size() - 21);
    std::printf("%-44s %5d | %17s | %17s | %17s | %6.2f %6.2f %6.2f | %5d %5d   (%.2f %.2f %.2f)\n",
                name.c_str(), mc->n_arcs(), cells[0].c_str(), cells[1].c_str(), cells[2].c_str(),
                ms[0], ms[1], ms[2], iterations, separation, wall[0], wall[1], wall[2]);
  }
  std::printf("\nmedian CPU ms per arc: Z>0 %.3f, Z>=0 %.3f, Z %.3f (paper, Gurobi: ~15; goal <= 1)\n",
              median(all_ms[0]), median(all_ms[1]), median(all_ms[2]));
  std::printf("paper Table 1 rows matched exactly: Z>0 %d/%d, Z>=0 %d/%d, Z %d/%d\n", matches[0],
              rows[0], matches[1], rows[1], matches[2], rows[2]);
  std::printf("quantizations rejected by the independent check: %d\n", invalid);
  return 0;
}
