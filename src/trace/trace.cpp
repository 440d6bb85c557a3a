// SPDX-License-Identifier: MIT
// The trace pipeline: validate input, spawn, trace, discover blocks, split toroidal and
// self-adjacent blocks, count, reduce, and rebuild the refined ParamMesh.
#include "trace/trace.h"

#include <algorithm>
#include <memory>
#include <string>
#include <unordered_map>

#include "core/predicates.h"
#include "trace/blocks.h"
#include "trace/split.h"
#include "trace/tracer.h"

namespace hexquant {
namespace {

using trace::Blocks;
using trace::Complex;
using trace::RefineMesh;
using trace::Snapshot;
using trace::Tracer;

Result<bool> check_input(const ParamMesh& pm, const ParamAnalysis& pa) {
  auto bad = [&](const std::string& what, std::vector<int> ids) -> Result<bool> {
    return make_error(ErrorCode::InvalidInput, pm.source + ": " + what, std::move(ids));
  };
  if (!pa.non_seamless_faces.empty())
    return bad(std::to_string(pa.non_seamless_faces.size()) + " faces are not exactly seamless (first: face " +
                   std::to_string(pa.non_seamless_faces[0]) + "); sanitize the map first",
               pa.non_seamless_faces);
  if (pa.inverted_tets + pa.degenerate_tets > 0) {
    std::vector<int> ids;
    for (int t = 0; t < pm.mesh.n_tets(); ++t)
      if (pa.param_sign[t] <= 0) ids.push_back(t);
    return bad(std::to_string(pa.inverted_tets) + " inverted and " +
                   std::to_string(pa.degenerate_tets) + " degenerate tets in parameter space (first: tet " +
                   std::to_string(ids[0]) + ")",
               ids);
  }
  if (!pa.unaligned_boundary_faces.empty())
    return bad("boundary face " + std::to_string(pa.unaligned_boundary_faces[0]) +
                   " is not on an iso-plane of its chart",
               pa.unaligned_boundary_faces);
  if (!pa.unaligned_singular_edges.empty())
    return bad("singular edge " + std::to_string(pa.unaligned_singular_edges[0]) + " is not axis-aligned",
               pa.unaligned_singular_edges);
  if (!pa.undecided_edges.empty())
    return bad("the dihedral angle around edge " + std::to_string(pa.undecided_edges[0]) +
                   " is not a multiple of a quarter turn",
               pa.undecided_edges);
  return true;
}

double volume6(const ParamMesh& pm, int t) {
  const Vec3d a = pm.param_d(t, 0);
  return dot(pm.param_d(t, 1) - a, cross(pm.param_d(t, 2) - a, pm.param_d(t, 3) - a));
}

double min_volume_ratio(const ParamMesh& input, const ParamMesh& refined,
                        const std::vector<int>& input_tet) {
  double r = 1;
  for (int t = 0; t < refined.mesh.n_tets(); ++t) {
    const double v = volume6(input, input_tet[t]);
    if (v > 0) r = std::min(r, volume6(refined, t) / v);
  }
  return r;
}

std::vector<int> all_axes_after(std::vector<int> axes) {
  for (int a = 0; a < 3; ++a)
    if (std::find(axes.begin(), axes.end(), a) == axes.end()) axes.push_back(a);
  return axes;
}

}  // namespace

Result<TraceResult> trace_motorcycle_complex(const ParamMesh& input, const TraceOptions& options) {
  const Logger& log = options.logger;
  TraceResult result;
  TraceStats& st = result.stats;
  st.tets_in = input.mesh.n_tets();
  Stopwatch sw;
  const ParamAnalysis pa = analyze(input);
  if (auto ok = check_input(input, pa); !ok) return ok.error();
  auto rm_owner = std::make_unique<RefineMesh>(input, pa);
  auto tracer_owner = std::make_unique<Tracer>(*rm_owner);
  RefineMesh& rm = *rm_owner;
  Tracer& tracer = *tracer_owner;
  if (auto r = tracer.spawn_sources(input, pa); !r) return r.error();
  st.seconds_spawn = sw.seconds();
  sw.reset();
  if (auto r = tracer.trace_all(); !r) return r.error();
  st.seconds_trace = sw.seconds();
  log.info("trace: " + std::to_string(tracer.traced()) + " fronts, " +
              std::to_string(tracer.edge_splits()) + " edge splits, " +
              std::to_string(rm.n_alive_tets()) + " tets");

  // Block discovery and the splitting loop (mc.md §5.4).
  sw.reset();
  Snapshot snap;
  Blocks bl;
  bool first_round = true;
  for (int round = 0;; ++round) {
    auto s = trace::make_snapshot(rm, input);
    if (!s) return s.error();
    snap = std::move(s).value();
    bl = trace::discover_blocks(snap.pm, snap.pm.wall_face, snap.transitions);
    if (first_round) {
      st.toroidal_found = bl.toroidal();
      st.self_adjacent_found = bl.self_adjacent();
      first_round = false;
    }
    if (round >= options.max_split_rounds) {
      return make_error(ErrorCode::StageFailed, "trace: block splitting did not finish after " +
                                                    std::to_string(round) + " rounds");
    }
    // One seed per toroidal block (then per self-adjacent block) per round: the new walls stay
    // inside their block, so the blocks of one round do not disturb each other (a candidate tet
    // that a neighbour's split replaced is skipped and retried in the next round).
    std::vector<int> targets;
    bool torus = false;
    for (int b = 0; b < static_cast<int>(bl.blocks.size()); ++b)
      if (options.split_tori && bl.blocks[b].toroidal) targets.push_back(b);
    torus = !targets.empty();
    if (!torus && options.split_self_adjacent) {
      for (int b = 0; b < static_cast<int>(bl.blocks.size()); ++b)
        if (!bl.blocks[b].toroidal && bl.blocks[b].self_adjacent) targets.push_back(b);
    }
    if (targets.empty()) break;
    trace::restore_charts(rm, snap);
    Stopwatch split_sw;
    for (std::size_t q = 0; q < targets.size(); ++q) {
      const int target = targets[q];
      const trace::BlockInfo& info = bl.blocks[target];
      std::vector<int> axes;
      if (torus && info.torus_axis >= 0) axes.push_back(info.torus_axis);
      if (!torus) axes = info.self_axes;
      axes = all_axes_after(axes);
      auto r = trace::split_block(rm, tracer, snap, bl, target, axes, !torus, options.split_clearance);
      if (!r) return r.error();
      if (!r.value()) {
        if (q > 0) continue;
        return make_error(ErrorCode::StageFailed,
                          std::string("trace: SPLITTING_FAILED: no wall could be seeded to split ") +
                              (torus ? "toroidal" : "self-adjacent") + " block " + std::to_string(target),
                          {target});
      }
      (torus ? st.torus_splits : st.self_adjacent_splits)++;
      log.verbose(std::string("trace: split ") + (torus ? "toroidal" : "self-adjacent") + " block " +
                  std::to_string(target));
    }
    st.seconds_split += split_sw.seconds();
  }
  st.seconds_blocks = sw.seconds() - st.seconds_split;
  // The refinement is done: keep the maps back to the input and release the mutable mesh.
  result.input_tet.resize(snap.refine_tet.size());
  for (std::size_t t = 0; t < snap.refine_tet.size(); ++t) result.input_tet[t] = rm.origin(snap.refine_tet[t]);
  result.input_vertex.resize(snap.refine_vertex.size());
  for (std::size_t v = 0; v < snap.refine_vertex.size(); ++v)
    result.input_vertex[v] = snap.refine_vertex[v] < input.mesh.n_vertices() ? snap.refine_vertex[v] : -1;
  st.motorcycles = tracer.traced();
  st.edge_splits = tracer.edge_splits();
  st.face_splits = tracer.face_splits();
  tracer_owner.reset();
  rm_owner.reset();
  for (const auto& info : bl.blocks) {
    if (info.toroidal) {
      return make_error(ErrorCode::StageFailed,
                        "trace: a toroidal block remains (enable torus splitting)");
    }
    if (!info.cuboid) {
      return make_error(ErrorCode::StageFailed,
                        "trace: INVALID_WALLS: a block is not a cuboid: " + info.problem,
                        {info.tets.empty() ? -1 : info.tets[0]});
    }
  }

  log.info("trace: " + std::to_string(bl.blocks.size()) + " blocks (" + std::to_string(st.torus_splits) +
           " torus and " + std::to_string(st.self_adjacent_splits) + " self-adjacency cuts)");

  // Counts before reduction, then the reduction.
  sw.reset();
  Complex cx(snap.pm, snap.transitions, snap.pm.wall_face, snap.special, bl);
  {
    auto& c = st.before_reduction;
    if (auto r = cx.count(c.patches, c.arcs, c.nodes); !r) return r.error();
    c.blocks = cx.n_blocks();
    c.toroidal_blocks = bl.toroidal();
    c.self_adjacent_blocks = bl.self_adjacent();
  }
  if (options.reduce) {
    trace::ReduceOptions ro;
    ro.keep_singular_walls = options.keep_singular_walls;
    ro.avoid_self_adjacency = options.split_self_adjacent;
    st.removed_patches = cx.reduce(ro);
    st.removable_left = cx.count_removable(ro);
    log.info("trace: reduction removed " + std::to_string(st.removed_patches) + " patches, " +
             std::to_string(cx.n_blocks()) + " blocks left");
  }
  {
    auto& c = st.after_reduction;
    if (auto r = cx.count(c.patches, c.arcs, c.nodes); !r) return r.error();
    c.blocks = cx.n_blocks();
  }
  st.seconds_reduce = sw.seconds();

  sw.reset();
  result.mesh = std::move(snap.pm);
  result.mesh.wall_face = cx.wall();
  for (int f = 0; f < result.mesh.mesh.n_faces(); ++f)
    if (!result.mesh.wall_face[f]) result.mesh.wall_distance[f] = 0;
  result.block = cx.block_ids();
  if (options.reduce) {
    // Self-adjacency after reduction, from a fresh discovery on the final walls (counts only:
    // the cuboids are checked by validate_trace and the MC validator).
    const Blocks fin = trace::discover_blocks(result.mesh, result.mesh.wall_face, snap.transitions,
                                              /*check_cuboids=*/false);
    st.after_reduction.self_adjacent_blocks = fin.self_adjacent();
    st.after_reduction.toroidal_blocks = fin.toroidal();
  } else {
    st.after_reduction.self_adjacent_blocks = st.before_reduction.self_adjacent_blocks;
  }
  st.tets = result.mesh.mesh.n_tets();
  st.min_volume_ratio = min_volume_ratio(input, result.mesh, result.input_tet);
  st.walls = result.mesh.n_walls();
  st.interior_walls = st.walls - result.mesh.mesh.n_boundary_faces();
  st.seconds_output = sw.seconds();
  return result;
}

Result<ComplexCounts> count_complex(const ParamMesh& pm) {
  if (!pm.has_walls) return make_error(ErrorCode::InvalidInput, pm.source + ": the file has no walls");
  const ParamAnalysis pa = analyze(pm);
  if (!pa.seamless()) return make_error(ErrorCode::InvalidInput, pm.source + ": not exactly seamless");
  const trace::FaceTransitions ft = trace::FaceTransitions::from_analysis(pm, pa);
  std::vector<char> wall = pm.wall_face;
  for (int f = 0; f < pm.mesh.n_faces(); ++f)
    if (pm.mesh.is_boundary_face(f)) wall[f] = 1;
  const Blocks bl = trace::discover_blocks(pm, wall, ft);
  std::vector<std::int8_t> special(pm.mesh.n_edges(), 0);
  for (int e = 0; e < pm.mesh.n_edges(); ++e)
    if (pa.edges[e].singular) special[e] = pa.edges[e].quarter_turns;
  ComplexCounts c;
  c.blocks = static_cast<int>(bl.blocks.size());
  c.toroidal_blocks = bl.toroidal();
  c.self_adjacent_blocks = bl.self_adjacent();
  Complex cx(pm, ft, wall, special, bl);
  if (auto r = cx.count(c.patches, c.arcs, c.nodes); !r) return r.error();
  return c;
}

Result<bool> validate_trace(const ParamMesh& input, const TraceResult& result, bool allow_self_adjacent) {
  const ParamMesh& pm = result.mesh;
  const TetMesh& m = pm.mesh;
  auto fail = [](const std::string& what, std::vector<int> ids = {}) -> Result<bool> {
    return make_error(ErrorCode::CheckFailed, "trace check: " + what, std::move(ids));
  };
  if (static_cast<int>(result.input_tet.size()) != m.n_tets()) return fail("input tet map has the wrong size");
  const ParamAnalysis pa = analyze(pm);
  if (!pa.seamless()) return fail("refined map is not seamless", pa.non_seamless_faces);
  if (pa.inverted_tets + pa.degenerate_tets > 0) return fail("refined map has non-positive tets");
  // Exact volume conservation and containment per input tet. An input tet with one refined tet
  // whose four corner parameters are its own, in the same order, conserves its volume trivially
  // (same determinant); every other one sums the exact volumes of its refined tets.
  std::vector<int> children(input.mesh.n_tets(), 0);
  for (int t = 0; t < m.n_tets(); ++t) {
    const int o = result.input_tet[t];
    if (o < 0 || o >= input.mesh.n_tets()) return fail("tet " + std::to_string(t) + " maps to no input tet", {t});
    ++children[o];
  }
  std::vector<char> unchanged(input.mesh.n_tets(), 0);
  std::vector<Rational> vol(input.mesh.n_tets(), Rational(0));
  std::unordered_map<std::uint64_t, int> first_corner;
  for (int t = 0; t < m.n_tets(); ++t) {
    const int o = result.input_tet[t];
    bool same = children[o] == 1;
    for (int i = 0; i < 4 && same; ++i) same = pm.param(t, i) == input.param(o, i);
    if (same) {
      unchanged[o] = 1;
    } else {
      vol[o] += det3(pm.param(t, 0), pm.param(t, 1), pm.param(t, 2), pm.param(t, 3));
    }
    for (int i = 0; i < 4; ++i) {
      const Vec3Q& p = pm.param(t, i);
      // Each (input tet, vertex) pair is tested once; later corners must repeat its parameter.
      const std::uint64_t key = (static_cast<std::uint64_t>(o) << 32) | static_cast<std::uint32_t>(m.tet(t)[i]);
      const auto [it, fresh] = first_corner.emplace(key, 4 * t + i);
      if (!fresh) {
        if (pm.param(it->second / 4, it->second % 4) != p)
          return fail("vertex " + std::to_string(m.tet(t)[i]) + " has two parameters in input tet " + std::to_string(o), {t});
        continue;
      }
      const int iv = result.input_vertex.size() == static_cast<std::size_t>(m.n_vertices()) ? result.input_vertex[m.tet(t)[i]] : -1;
      const int li = iv >= 0 ? input.mesh.local_vertex(o, iv) : -1;
      if (li >= 0 && input.param(o, li) == p) continue;  // a corner of the input tet itself
      for (int f = 0; f < 4; ++f) {
        Vec3Q q[4];
        for (int j = 0; j < 4; ++j) q[j] = j == f ? p : input.param(o, j);
        if (orient3d(q[0], q[1], q[2], q[3]) == Sign::Negative)
          return fail("tet " + std::to_string(t) + " is not inside its input tet " + std::to_string(o), {t});
      }
    }
  }
  for (int o = 0; o < input.mesh.n_tets(); ++o) {
    if (unchanged[o]) continue;
    if (vol[o] != det3(input.param(o, 0), input.param(o, 1), input.param(o, 2), input.param(o, 3)))
      return fail("volume of input tet " + std::to_string(o) + " is not conserved", {o});
  }
  // Walls: on iso-planes, boundary faces included, no edge with exactly one wall face.
  for (int f = 0; f < m.n_faces(); ++f) {
    if (m.is_boundary_face(f) && !pm.wall_face[f]) return fail("boundary face " + std::to_string(f) + " is not a wall", {f});
    if (!pm.wall_face[f]) continue;
    for (int s = 0; s < 2; ++s) {
      const int t = m.halfface_tet(2 * f + s);
      if (t < 0) continue;
      if (trace::normal_dir(pm, t, m.halfface_local(2 * f + s)) < 0)
        return fail("wall face " + std::to_string(f) + " is not on an iso-plane", {f});
    }
  }
  for (int e = 0; e < m.n_edges(); ++e) {
    int n = 0;
    for (int f : m.edge_faces(e)) n += pm.wall_face[f];
    if (n == 1) return fail("edge " + std::to_string(e) + " has exactly one wall face", {e});
  }
  // Blocks: transition-free cuboids, matching the reported partition.
  const trace::FaceTransitions ft = trace::FaceTransitions::from_analysis(pm, pa);
  const Blocks bl = trace::discover_blocks(pm, pm.wall_face, ft);
  for (int b = 0; b < static_cast<int>(bl.blocks.size()); ++b) {
    const auto& info = bl.blocks[b];
    if (info.toroidal) return fail("block " + std::to_string(b) + " is toroidal", {info.tets[0]});
    if (!info.cuboid) return fail("block " + std::to_string(b) + " is not a cuboid: " + info.problem, {info.tets[0]});
    if (!allow_self_adjacent && info.self_adjacent)
      return fail("block " + std::to_string(b) + " is self-adjacent", {info.tets[0]});
  }
  // Patches as a builder derives them from the walls: every one a rectangle.
  std::vector<std::int8_t> special(m.n_edges(), 0);
  for (int e = 0; e < m.n_edges(); ++e)
    if (pa.edges[e].singular) special[e] = pa.edges[e].quarter_turns;
  const Complex cx(pm, ft, pm.wall_face, special, bl);
  int patches = 0, arcs = 0, nodes = 0;
  if (auto r = cx.count(patches, arcs, nodes); !r) return fail(r.error().message);
  if (const int f = cx.non_rectangular_patch(); f >= 0)
    return fail("the patch of wall face " + std::to_string(f) + " is not a rectangle", {f});
  if (static_cast<int>(result.block.size()) != m.n_tets()) return fail("block map has the wrong size");
  std::vector<int> to_ours(bl.blocks.size(), -1);
  std::vector<int> to_flood(bl.blocks.size() + 1, -1);
  for (int t = 0; t < m.n_tets(); ++t) {
    int& x = to_ours[bl.block_of[t]];
    if (x < 0) x = result.block[t];
    const int rb = result.block[t];
    if (rb < 0 || rb >= static_cast<int>(bl.blocks.size()))
      return fail("reported block ids differ from the flood fill", {t});
    int& y = to_flood[rb];
    if (y < 0) y = bl.block_of[t];
    if (x != rb || y != bl.block_of[t]) return fail("reported blocks differ from the flood fill", {t});
  }
  return true;
}

}  // namespace hexquant
