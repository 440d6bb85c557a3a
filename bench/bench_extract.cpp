// SPDX-License-Identifier: MIT
// Benchmark of hex extraction and the quality/validity report.
//   bench_extract [--runs N] [FILE.hexex ...]
// Without files: the integer-grid maps ../shared/data/mc3d-tests/*_q.hexex, then synthetic boxes
// of growing size (the cost per tet should stay flat: extraction is linear in the tet count).
#include <algorithm>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "extract/extract.h"

using namespace hexquant;

namespace {

double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

struct Row {
  std::string name;
  int tets = 0, hexes = 0;
  double extract_s = 0, extract_cpu = 0, quality_s = 0, check_s = 0;
  double min_sj = 0, mean_sj = 0;
  bool valid = false;
};

Row measure(const std::string& name, const ParamMesh& pm, int runs) {
  const ParamAnalysis pa = analyze(pm);
  Row r;
  r.name = name;
  r.tets = pm.mesh.n_tets();
  std::vector<double> ex, excpu, q, ch;
  const MapReference ref = map_reference(pm, pa);
  for (int i = 0; i < runs; ++i) {
    Stopwatch sw;
    const double c0 = cpu_seconds();
    auto res = extract_hex_mesh(pm, pa);
    excpu.push_back(cpu_seconds() - c0);
    ex.push_back(sw.seconds());
    if (!res) {
      std::fprintf(stderr, "%s: %s\n", name.c_str(), res.error().message.c_str());
      std::exit(1);
    }
    sw.reset();
    const QualityStats qs = hex_quality(res->mesh);
    q.push_back(sw.seconds());
    sw.reset();
    const HexMeshReport rep = check_hex_mesh(res->mesh, ref);
    ch.push_back(sw.seconds());
    r.hexes = res->mesh.n_hexes();
    r.min_sj = qs.min_sj;
    r.mean_sj = qs.mean_sj;
    r.valid = rep.valid_mesh;
  }
  r.extract_s = median(ex);
  r.extract_cpu = median(excpu);
  r.quality_s = median(q);
  r.check_s = median(ch);
  return r;
}

// The box [0,n]^3 with 2x2x2 Kuhn cubes per unit (48 tets per hex), identity map.
ParamMesh box(int n) {
  const int m = 2 * n;
  auto id = [&](int i, int j, int k) { return (i * (m + 1) + j) * (m + 1) + k; };
  std::vector<Vec3d> p;
  for (int i = 0; i <= m; ++i)
    for (int j = 0; j <= m; ++j)
      for (int k = 0; k <= m; ++k) p.push_back({0.5 * i, 0.5 * j, 0.5 * k});
  std::vector<Tet> tets;
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  const bool odd[6] = {false, true, true, false, false, true};
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j)
      for (int k = 0; k < m; ++k)
        for (int q = 0; q < 6; ++q) {
          int c[3] = {0, 0, 0};
          Tet t;
          t[0] = id(i, j, k);
          for (int s = 0; s < 3; ++s) {
            c[perms[q][s]] = 1;
            t[s + 1] = id(i + c[0], j + c[1], k + c[2]);
          }
          if (odd[q]) std::swap(t[1], t[2]);
          tets.push_back(t);
        }
  std::vector<Vec3Q> chart;
  for (const Tet& t : tets)
    for (int v : t) {
      Vec3Q u(Rational(2 * p[v][0], 2), Rational(2 * p[v][1], 2), Rational(2 * p[v][2], 2));
      for (int c = 0; c < 3; ++c) u[c].canonicalize();
      chart.push_back(u);
    }
  auto pm = make_param_mesh(std::move(p), std::move(tets), std::move(chart));
  if (!pm) std::exit(1);
  return std::move(pm).value();
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 5;
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--runs" && i + 1 < argc) {
      runs = std::max(1, std::atoi(argv[++i]));
    } else {
      files.push_back(a);
    }
  }
  const bool defaults = files.empty();
  if (defaults) {
    for (const char* f : {"hand_q", "fancy_ring_q", "rockerarm_q"}) {
      const std::string path = std::string(HEXQUANT_DATA_DIR) + "/mc3d-tests/" + f + ".hexex";
      if (std::filesystem::exists(path)) files.push_back(path);
    }
  }
  std::vector<Row> rows;
  for (const auto& f : files) {
    auto pm = load_param_mesh(f);
    if (!pm) {
      std::fprintf(stderr, "%s\n", pm.error().message.c_str());
      return 1;
    }
    rows.push_back(measure(std::filesystem::path(f).stem().string(), *pm, runs));
  }
  if (defaults) {
    for (int n : {4, 8, 12}) rows.push_back(measure("box" + std::to_string(n), box(n), runs));
  }
  std::printf("hex extraction, median of %d runs (seconds; extract = wall clock, cpu = process "
              "CPU time, us/tet from cpu; quality = SJ stats, checks = full report)\n",
              runs);
  std::printf("%-14s %8s %7s %9s %9s %9s %9s %8s %7s %7s %5s\n", "input", "tets", "hexes",
              "extract", "cpu", "quality", "checks", "us/tet", "minSJ", "meanSJ", "valid");
  for (const Row& r : rows) {
    std::printf("%-14s %8d %7d %9.4f %9.4f %9.4f %9.4f %8.2f %7.3f %7.3f %5s\n", r.name.c_str(),
                r.tets, r.hexes, r.extract_s, r.extract_cpu, r.quality_s, r.check_s,
                1e6 * r.extract_cpu / r.tets, r.min_sj, r.mean_sj, r.valid ? "yes" : "no");
  }
  return 0;
}
