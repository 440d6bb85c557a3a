// SPDX-License-Identifier: MIT
// Benchmark of the integer-grid-map stage.
//
//   bench_igm [--corpus] [--families S] [--files S] [--walls stored|traced|both] [...]
//     The stress corpus (bench/igm_corpus.cpp): success rate per family, the map stage's CPU
//     and wall seconds (median, max), and why each failure fails.
//   bench_igm --rounding [--hexes N] [--repeat R] [--filter SUBSTRING] [--stiffening K]
//             [--coarsest]
//     Per dataset file, the rounding baseline at N hexes (valid or not, inverted tets
//     before/after repair, time per stage, medians over repetitions), and optionally the coarsest
//     N where rounding yields a valid map (binary search, paper Table 2 column "round").
//   bench_igm --scaling [--repeat R]     cost per tet of the quantized map on growing boxes
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "igm/igm.h"

namespace fs = std::filesystem;
using namespace hexquant;

namespace hexquant::bench {
int run_corpus(int argc, char** argv);
}

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string short_name(const fs::path& p) {
  std::string s = p.stem().string();
  if (s.size() > 34) s = s.substr(0, 15) + ".." + s.substr(s.size() - 17);
  return s;
}

struct Row {
  std::string name;
  int tets = 0, ints = 0, inv_before = 0, inv_after = 0, hexes = 0;
  bool valid = false;
  std::map<std::string, std::vector<double>> stage;
  std::vector<double> total, cpu;
  double coarsest = -1, coarsest_target = -1;  // hexes of the coarsest valid map, and its target N
  int coarsest_evals = 0;
};

// The unit-lattice box of n^3 cubes (6 Kuhn tets each) with the map u = 1.3 x, and path
// constraints from the corner (0,0,0) to its three neighbours along the box edges.
struct ScalingCase {
  ParamMesh pm;
  PathConstraintSet pcs;
};

ScalingCase scaling_case(int n) {
  auto id = [n](int i, int j, int k) { return i + (n + 1) * (j + (n + 1) * k); };
  std::vector<Vec3d> pos((n + 1) * (n + 1) * (n + 1));
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) pos[id(i, j, k)] = Vec3d(i, j, k);
  const int perm[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  std::vector<Tet> tets;
  std::vector<Vec3Q> chart;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        for (const auto& p : perm) {
          std::array<int, 3> c{i, j, k};
          std::array<int, 4> v{};
          v[0] = id(c[0], c[1], c[2]);
          for (int s = 0; s < 3; ++s) {
            ++c[p[s]];
            v[s + 1] = id(c[0], c[1], c[2]);
          }
          const Vec3d a = pos[v[0]], b = pos[v[1]], cc = pos[v[2]], d = pos[v[3]];
          if (det3(b - a, cc - a, d - a) < 0) std::swap(v[2], v[3]);
          tets.push_back({v[0], v[1], v[2], v[3]});
          for (int q : v)
            chart.emplace_back(Rational(13 * static_cast<long>(pos[q][0]), 10),
                               Rational(13 * static_cast<long>(pos[q][1]), 10),
                               Rational(13 * static_cast<long>(pos[q][2]), 10));
        }
  for (auto& x : chart)
    for (int k = 0; k < 3; ++k) x[k].canonicalize();
  ScalingCase sc{std::move(make_param_mesh(pos, tets, chart)).value(), {}};
  const TetMesh& m = sc.pm.mesh;
  auto path = [&](int from, int to) {
    std::vector<int> parent(m.n_tets(), -1), out;
    std::vector<char> seen(m.n_tets(), 0);
    std::vector<int> queue{from};
    seen[from] = 1;
    for (std::size_t q = 0; q < queue.size(); ++q)
      for (int i = 0; i < 4; ++i) {
        const int h = m.tet_halfface(queue[q], i), nb = m.halfface_tet(h ^ 1);
        if (nb < 0 || seen[nb]) continue;
        seen[nb] = 1;
        parent[nb] = h;
        queue.push_back(nb);
      }
    for (int t = to; t != from; t = m.halfface_tet(parent[t])) out.push_back(parent[t]);
    std::reverse(out.begin(), out.end());
    return out;
  };
  sc.pcs.root_vertex = 0;
  sc.pcs.root_tet = m.vertex_tets(0)[0];
  sc.pcs.scale = 1;
  const int len = static_cast<int>(std::lround(1.3 * n));
  const int corners[3] = {id(n, 0, 0), id(0, n, 0), id(0, 0, n)};
  for (int a = 0; a < 3; ++a) {
    PathConstraint c;
    c.vertex_from = 0;
    c.tet_from = sc.pcs.root_tet;
    c.vertex_to = corners[a];
    c.tet_to = m.vertex_tets(corners[a])[0];
    c.halffaces = path(c.tet_from, c.tet_to);
    c.offset = Vec3i(a == 0 ? len : 0, a == 1 ? len : 0, a == 2 ? len : 0);
    sc.pcs.constraints.push_back(std::move(c));
  }
  return sc;
}

// Cost per tet of the quantized map on growing boxes (linear growth expected).
int run_scaling(int repeat) {
  std::printf("quantized map on lattice boxes (%d repetition%s; medians)\n", repeat,
              repeat > 1 ? "s" : "");
  std::printf("%6s %8s %9s %9s %9s %9s %12s\n", "n", "tets", "constr", "solve", "recover", "cpu",
              "us cpu/tet");
  for (int n : {6, 12, 18, 24}) {
    const ScalingCase sc = scaling_case(n);
    const ParamAnalysis pa = analyze(sc.pm);
    std::vector<double> constr, solve, rec, cpu;
    for (int r = 0; r < repeat; ++r) {
      IgmOptions o;
      const std::clock_t c0 = std::clock();
      auto res = compute_integer_grid_map(sc.pm, pa, sc.pcs, o);
      cpu.push_back(double(std::clock() - c0) / CLOCKS_PER_SEC);
      if (!res || !res->report.valid_igm) {
        std::printf("n = %d: %s\n", n, res ? "not valid" : res.error().message.c_str());
        return 5;
      }
      for (const StageTime& s : res->report.stages) {
        if (s.name == "constraints") constr.push_back(s.seconds);
        if (s.name == "solve" || s.name == "untangle") solve.push_back(s.seconds);
        if (s.name == "recovery+check") rec.push_back(s.seconds);
      }
    }
    const int nt = sc.pm.mesh.n_tets();
    std::printf("%6d %8d %9.3f %9.3f %9.3f %9.3f %12.1f\n", n, nt, median(constr), median(solve),
                median(rec), median(cpu), 1e6 * median(cpu) / nt);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  bool rounding = false;
  for (int i = 1; i < argc; ++i) {
    rounding = rounding || std::string(argv[i]) == "--rounding";
    if (std::string(argv[i]) == "--scaling") rounding = true;  // parsed below
  }
  if (!rounding) return hexquant::bench::run_corpus(argc, argv);
  double hexes = 1000;
  int repeat = 1, stiffening = -1;
  bool coarsest = false, scaling = false;
  std::string filter;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() { return i + 1 < argc ? std::string(argv[++i]) : std::string(); };
    if (a == "--hexes")
      hexes = std::atof(next().c_str());
    else if (a == "--repeat")
      repeat = std::max(1, std::atoi(next().c_str()));
    else if (a == "--filter")
      filter = next();
    else if (a == "--stiffening")
      stiffening = std::atoi(next().c_str());
    else if (a == "--coarsest")
      coarsest = true;
    else if (a == "--scaling")
      scaling = true;
    else if (a == "--rounding")
      continue;
    else {
      std::fprintf(
          stderr,
          "usage: bench_igm --rounding [--hexes N] [--repeat R] [--filter S] [--stiffening K] "
          "[--coarsest] | --scaling [--repeat R] | [--corpus ...]\n");
      return 64;
    }
  }
  if (scaling) return run_scaling(repeat);
  const fs::path root = fs::path(HEXQUANT_DATA_DIR) / "mc3d-samples";
  if (!fs::is_directory(root)) {
    std::fprintf(stderr, "bench_igm: %s not found\n", root.c_str());
    return 6;
  }
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.path().extension() == ".hexex" && e.path().string().find(filter) != std::string::npos)
      files.push_back(e.path());
  std::sort(files.begin(), files.end());

  std::printf("rounding baseline at N = %g (%d repetition%s; times are medians in seconds)\n",
              hexes, repeat, repeat > 1 ? "s" : "");
  std::printf("%-34s %6s %4s %6s %5s %5s %5s %7s %7s %7s %7s %7s %7s%s\n", "file", "tets", "ints",
              "hexes", "inv0", "inv", "valid", "constr", "round", "stiff", "untangle", "total",
              "cpu", coarsest ? "  coarsest valid: hexes (target, evaluations)" : "");
  std::vector<Row> rows;
  for (const fs::path& f : files) {
    auto pm = load_param_mesh(f.string());
    if (!pm) {
      std::printf("%-34s error: %s\n", short_name(f).c_str(), pm.error().message.c_str());
      continue;
    }
    const ParamAnalysis pa = analyze(*pm);
    Row row;
    row.name = short_name(f);
    row.tets = pm->mesh.n_tets();
    RoundingOptions o;
    if (stiffening >= 0) o.injectivity.stiffening_iterations = stiffening;
    o.scale = scale_for_hex_count(hexes, pa.parametric_volume);
    bool failed = false;
    for (int r = 0; r < repeat; ++r) {
      const std::clock_t c0 = std::clock();
      auto res = compute_rounding_igm(*pm, pa, o);
      row.cpu.push_back(double(std::clock() - c0) / CLOCKS_PER_SEC);
      if (!res) {
        std::printf("%-34s error: %s\n", row.name.c_str(), res.error().message.c_str());
        failed = true;
        break;
      }
      const IgmReport& rep = res->report;
      row.ints = rep.integer_unknowns;
      row.inv_before = rep.inverted_tets_before;
      row.inv_after = rep.inverted_tets;
      row.hexes = static_cast<int>(rep.hexes);
      row.valid = rep.valid_igm;
      for (const StageTime& s : rep.stages) row.stage[s.name].push_back(s.seconds);
      row.total.push_back(rep.seconds);
    }
    if (failed) continue;
    if (coarsest) {
      RoundingOptions c = o;
      std::map<double, std::int64_t> hexes_at;
      const CoarsestSearch s = find_coarsest_valid(
          [&](double n) -> Result<bool> {
            c.scale = scale_for_hex_count(n, pa.parametric_volume);
            auto r = compute_rounding_igm(*pm, pa, c);
            if (!r) return r.error();
            hexes_at[n] = r->report.hexes;
            return r->report.valid_igm;
          },
          1, 1e5, 0.05);
      row.coarsest = s.hexes > 0 ? static_cast<double>(hexes_at[s.hexes]) : 0;
      row.coarsest_target = s.hexes;
      row.coarsest_evals = s.evaluations;
    }
    auto st = [&](const char* k) { return row.stage.count(k) ? median(row.stage[k]) : 0.0; };
    std::printf("%-34s %6d %4d %6d %5d %5d %5s %7.2f %7.2f %7.2f %7.2f %7.2f %7.2f",
                row.name.c_str(), row.tets, row.ints, row.hexes, row.inv_before, row.inv_after,
                row.valid ? "yes" : "NO", st("constraints"), st("rounding"), st("stiffening"),
                st("untangle"), median(row.total), median(row.cpu));
    if (coarsest)
      std::printf("  %8.0f (N=%.0f, %d evals)", row.coarsest, row.coarsest_target,
                  row.coarsest_evals);
    std::printf("\n");
    std::fflush(stdout);
    rows.push_back(std::move(row));
  }
  int valid = 0, repaired = 0, before = 0;
  std::vector<double> totals, cpus, per_tet;
  for (const Row& r : rows) {
    valid += r.valid;
    before += r.inv_before > 0;
    repaired += r.inv_before > 0 && r.valid;
    totals.push_back(median(r.total));
    cpus.push_back(median(r.cpu));
    per_tet.push_back(1e6 * median(r.cpu) / r.tets);
  }
  std::printf(
      "\nvalid integer-grid maps: %d / %zu (%.0f%%); inverted tets after rounding in %d files, "
      "repaired in %d\n",
      valid, rows.size(), rows.empty() ? 0.0 : 100.0 * valid / rows.size(), before, repaired);
  std::printf(
      "median wall %.2f s, median cpu %.2f s, median %.0f us cpu per tet (wall clock is inflated "
      "on a "
      "loaded machine; times in the table are wall clock)\n",
      median(totals), median(cpus), median(per_tet));
  return 0;
}
