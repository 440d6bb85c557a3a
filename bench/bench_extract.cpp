// SPDX-License-Identifier: MIT
// Benchmark of hex extraction and the quality/validity report.
//   bench_extract [--runs N] [--threads T] [--method auto|raster|pieces] [--verify]
//                 [--scale S] [--dir DIR] [FILE.hexex ...]
// Without files: the integer-grid maps ../shared/data/mc3d-tests/*_q.hexex, then synthetic boxes
// of growing size (the cost per tet should stay flat: extraction is linear in the tet count).
// --dir adds every .hexex in DIR. --scale S multiplies every chart by the integer S (an
// integer-grid map with S^3 times the hexes, HexHex's IGM scaling). --threads T caps TBB's
// parallelism (default: all cores). --verify also runs the piece extractor and compares the
// meshes (tests/extract/mesh_compare: vertex positions bit for bit, hexes with orientation).
// Times are CPU seconds of the process (std::clock: all threads), so the load of a shared
// machine inflates them less than wall clock; "wall" is the wall clock of the extraction.
#include <tbb/global_control.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "extract/extract.h"
#include "extract/mesh_compare.h"

using namespace hexquant;

namespace {

double cpu_seconds() {
  return static_cast<double>(std::clock()) / CLOCKS_PER_SEC;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

struct Row {
  std::string name, method, same = "-";
  int tets = 0, hexes = 0;
  double extract_s = 0, extract_cpu = 0, check_cpu = 0, pieces_cpu = 0, igm_check_cpu = 0;
  double min_sj = 0;
  bool valid = false;
};

Row measure(const std::string& name, const ParamMesh& pm, int runs, ExtractMethod method,
            bool verify) {
  const ParamAnalysis pa = analyze(pm);
  Row r;
  r.name = name;
  r.tets = pm.mesh.n_tets();
  std::vector<double> ex, excpu, ch;
  const MapReference ref = map_reference(pm, pa);
  ExtractOptions o;
  o.method = method;
  HexMesh mesh;
  for (int i = 0; i < runs; ++i) {
    Stopwatch sw;
    double c0 = cpu_seconds();
    auto res = extract_hex_mesh(pm, pa, o);
    excpu.push_back(cpu_seconds() - c0);
    ex.push_back(sw.seconds());
    if (!res) {
      std::fprintf(stderr, "%s: %s\n", name.c_str(), res.error().message.c_str());
      std::exit(1);
    }
    c0 = cpu_seconds();
    const HexMeshReport rep = check_hex_mesh(res->mesh, ref);
    ch.push_back(cpu_seconds() - c0);
    r.hexes = res->mesh.n_hexes();
    r.min_sj = rep.quality.min_sj;
    r.valid = rep.valid_mesh;
    r.method = res->stats.method;
    if (!res->stats.raster_fallback.empty()) r.method += "!";
    mesh = std::move(res->mesh);
  }
  {
    // The Def. 3 check that extract_hex_mesh() runs first (igm/igm.h), for the breakdown.
    IgmCheckOptions co;
    co.check_features = false;
    const double c0 = cpu_seconds();
    (void)check_integer_grid_map(pm, pa, co);
    r.igm_check_cpu = cpu_seconds() - c0;
  }
  r.extract_s = median(ex);
  r.extract_cpu = median(excpu);
  r.check_cpu = median(ch);
  if (verify) {
    ExtractOptions po;
    po.method = ExtractMethod::Pieces;
    const double c0 = cpu_seconds();
    auto p = extract_hex_mesh(pm, pa, po);
    r.pieces_cpu = cpu_seconds() - c0;
    const std::string d = p ? test::mesh_difference(mesh, p->mesh) : p.error().message;
    r.same = d.empty() ? "yes" : "NO: " + d;
  }
  return r;
}

/// The map S u: an integer-grid map with S^3 times the hexes (transitions stay integral).
ParamMesh scaled(const ParamMesh& pm, int s) {
  std::vector<Vec3Q> chart = pm.chart;
  for (auto& u : chart)
    for (int c = 0; c < 3; ++c) u[c] *= s;
  auto out = make_param_mesh(pm.mesh.positions(), pm.mesh.tets(), std::move(chart));
  if (!out) std::exit(1);
  return std::move(out).value();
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
  int runs = 5, threads = 0, scale = 1;
  bool verify = false;
  ExtractMethod method = ExtractMethod::Auto;
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--runs" && i + 1 < argc) {
      runs = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--threads" && i + 1 < argc) {
      threads = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--scale" && i + 1 < argc) {
      scale = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--verify") {
      verify = true;
    } else if (a == "--method" && i + 1 < argc) {
      const std::string m = argv[++i];
      method = m == "raster"   ? ExtractMethod::Raster
               : m == "pieces" ? ExtractMethod::Pieces
                               : ExtractMethod::Auto;
    } else if (a == "--dir" && i + 1 < argc) {
      std::vector<std::string> in_dir;
      for (const auto& e : std::filesystem::directory_iterator(argv[++i]))
        if (e.path().extension() == ".hexex") in_dir.push_back(e.path().string());
      std::sort(in_dir.begin(), in_dir.end());
      files.insert(files.end(), in_dir.begin(), in_dir.end());
    } else {
      files.push_back(a);
    }
  }
  std::unique_ptr<tbb::global_control> limit;
  if (threads > 0)
    limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                  threads);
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
    std::string name = std::filesystem::path(f).stem().string();
    if (name.size() > 30) name = name.substr(name.size() - 30);
    if (scale > 1) {
      rows.push_back(
          measure(name + "*" + std::to_string(scale), scaled(*pm, scale), runs, method, verify));
    } else {
      rows.push_back(measure(name, *pm, runs, method, verify));
    }
  }
  if (defaults) {
    for (int n : {4, 8, 12})
      rows.push_back(measure("box" + std::to_string(n), box(n), runs, method, verify));
  }
  std::printf(
      "hex extraction, median of %d runs, %s threads (CPU seconds of the process; wall = "
      "wall clock of the extraction; us/tet and us/hex from CPU; check = full report; "
      "pieces = the piece extractor's CPU time with --verify; method ! = raster fell back; "
              "igmchk = the Def. 3 check included in cpu)\n",
      runs, threads > 0 ? std::to_string(threads).c_str() : "all");
  std::printf("%-32s %8s %9s %-7s %9s %9s %8s %8s %8s %9s %9s %6s %5s %s\n", "input", "tets",
              "hexes", "method", "wall", "cpu", "igmchk", "us/tet", "us/hex", "check", "pieces",
              "minSJ", "valid", "same");
  int same = 0, differ = 0;
  for (const Row& r : rows) {
    std::printf("%-32s %8d %9d %-7s %9.4f %9.4f %8.4f %8.2f %8.3f %9.4f %9.4f %6.3f %5s %s\n",
                r.name.c_str(), r.tets, r.hexes, r.method.c_str(), r.extract_s, r.extract_cpu,
                r.igm_check_cpu,
                1e6 * r.extract_cpu / r.tets, 1e6 * r.extract_cpu / std::max(1, r.hexes),
                r.check_cpu, r.pieces_cpu, r.min_sj, r.valid ? "yes" : "no", r.same.c_str());
    if (r.same == "yes") ++same;
    if (r.same.rfind("NO", 0) == 0) ++differ;
  }
  if (verify) std::printf("identical meshes: %d of %d (%d differ)\n", same, same + differ, differ);
  return differ == 0 ? 0 : 1;
}
