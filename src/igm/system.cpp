// SPDX-License-Identifier: MIT
#include "igm/system.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_set>

#include "igm/igm.h"

namespace hexquant::igm {
namespace {

const char* kAxisName[3] = {"u", "v", "w"};

using Terms = std::vector<std::pair<int, std::int64_t>>;

// Where a row came from, for messages about inconsistent constraints.
struct RowOrigin {
  enum Kind { Pin, Transition, Boundary, FeatureFace, SingularEdge, FeatureEdge, Path } kind;
  int id = -1;
  int component = -1;
};

std::string describe(const RowOrigin& o) {
  const std::string c = o.component >= 0 ? std::string(" (") + kAxisName[o.component] + ")" : "";
  switch (o.kind) {
    case RowOrigin::Pin:
      return "the root pin" + c;
    case RowOrigin::Transition:
      return "the transition of face " + std::to_string(o.id) + c;
    case RowOrigin::Boundary:
      return "the alignment of boundary face " + std::to_string(o.id);
    case RowOrigin::FeatureFace:
      return "the alignment of feature face " + std::to_string(o.id);
    case RowOrigin::SingularEdge:
      return "the alignment of singular edge " + std::to_string(o.id);
    case RowOrigin::FeatureEdge:
      return "the alignment of feature edge " + std::to_string(o.id);
    case RowOrigin::Path:
      return "path constraint " + std::to_string(o.id) + c;
  }
  return "?";
}

// Index of the single coordinate in which a and b differ, -1 if not exactly one.
int differing_axis(const Vec3Q& a, const Vec3Q& b) {
  int n = 0, which = -1;
  for (int c = 0; c < 3; ++c) {
    if (a[c] != b[c]) {
      ++n;
      which = c;
    }
  }
  return n == 1 ? which : -1;
}

// Index of the single coordinate constant over a, b, c, -1 if not exactly one.
int constant_axis(const Vec3Q& a, const Vec3Q& b, const Vec3Q& c) {
  int n = 0, which = -1;
  for (int k = 0; k < 3; ++k) {
    if (a[k] == b[k] && b[k] == c[k]) {
      ++n;
      which = k;
    }
  }
  return n == 1 ? which : -1;
}

int working_axis(Rotation r, int input_axis) {
  int sign = 0;
  return r.image_of_axis(input_axis, sign);
}

Error invalid(const ParamMesh& pm, const std::string& what, std::vector<int> ids = {}) {
  return make_error(ErrorCode::InvalidInput, pm.source + ": " + what, std::move(ids));
}

}  // namespace

std::string IgmSystem::describe(const ParamMesh& pm, int var) const {
  if (var < n_region_vars) {
    const int r = var / 3;
    return "coordinate " + std::string(kAxisName[var % 3]) + " of vertex " +
           std::to_string(cut.region_vertex[r]) + " (copy " + std::to_string(r) + ")";
  }
  const int p = (var - n_region_vars) / 3;
  int face = -1;
  for (int f = 0; f < pm.mesh.n_faces() && face < 0; ++f)
    if (cut.face_piece[f] == p) face = f;
  return "translation component " + std::string(kAxisName[(var - n_region_vars) % 3]) +
         " of the cut piece at face " + std::to_string(face);
}

Result<IgmSystem> build_system(const ParamMesh& pm, const ParamAnalysis& pa, Mode mode,
                               const PathConstraintSet* constraints, double scale,
                               const Logger& log) {
  const TetMesh& m = pm.mesh;
  // Input requirements.
  if (!pa.seamless()) {
    return invalid(pm,
                   "the map is not exactly seamless (" +
                       std::to_string(pa.non_seamless_faces.size()) +
                       " faces without an Oct transition, e.g. face " +
                       std::to_string(pa.non_seamless_faces[0]) + "); run sanitize first",
                   pa.non_seamless_faces);
  }
  if (pa.inverted_tets + pa.degenerate_tets > 0) {
    std::vector<int> bad;
    for (int t = 0; t < m.n_tets(); ++t)
      if (pa.param_sign[t] <= 0) bad.push_back(t);
    return invalid(pm,
                   std::to_string(bad.size()) +
                       " tets are inverted or degenerate in the input "
                       "map, e.g. tet " +
                       std::to_string(bad[0]),
                   bad);
  }
  if (!pa.unaligned_boundary_faces.empty()) {
    return invalid(pm,
                   std::to_string(pa.unaligned_boundary_faces.size()) +
                       " boundary faces are not aligned, e.g. face " +
                       std::to_string(pa.unaligned_boundary_faces[0]),
                   pa.unaligned_boundary_faces);
  }
  if (!pa.unaligned_singular_edges.empty() || !pa.undecided_edges.empty()) {
    const auto& ids =
        pa.unaligned_singular_edges.empty() ? pa.undecided_edges : pa.unaligned_singular_edges;
    return invalid(pm,
                   std::to_string(ids.size()) +
                       " edges are singular but not axis-aligned or "
                       "could not be classified, e.g. edge " +
                       std::to_string(ids[0]),
                   ids);
  }
  if (mode == Mode::Quantized) {
    if (!constraints) return make_error(ErrorCode::Usage, "igm: path constraints are required");
    auto ok = validate_path_constraints(pm, *constraints);
    if (!ok) return ok.error();
  }
  if (!(scale > 0) || !std::isfinite(scale)) {
    return make_error(ErrorCode::Usage,
                      "igm: the scale must be positive (got " + std::to_string(scale) + ")");
  }

  IgmSystem sys;
  sys.mode = mode;
  sys.scale = scale;
  sys.cut = build_cut_mesh(pm, pa);
  const CutMesh& cut = sys.cut;
  sys.n_region_vars = 3 * cut.n_regions();
  sys.n_vars = sys.n_region_vars + 3 * cut.n_pieces();
  sys.elim = Eliminator(sys.n_vars);
  sys.integer_var.assign(sys.n_vars, 0);
  sys.reference.assign(sys.n_vars, 0.0);
  log.verbose("igm: " + std::to_string(cut.n_regions()) + " vertex copies, " +
              std::to_string(cut.cut_transition.size()) + " cut faces in " +
              std::to_string(cut.n_pieces()) + " pieces");

  // Reference values: the scaled input in the working charts.
  std::vector<char> region_seen(cut.n_regions(), 0);
  for (int t = 0; t < m.n_tets(); ++t) {
    for (int i = 0; i < 4; ++i) {
      const int r = cut.region(t, i);
      if (region_seen[r]) continue;
      region_seen[r] = 1;
      const Vec3Q x = cut.working_param(pm, t, i);
      for (int k = 0; k < 3; ++k) sys.reference[sys.region_var(r, k)] = scale * x[k].get_d();
    }
  }
  for (int p = 0; p < cut.n_pieces(); ++p) {
    for (int k = 0; k < 3; ++k) {
      sys.reference[sys.piece_var(p, k)] = scale * cut.piece_transition[p].translation[k].get_d();
      sys.integer_var[sys.piece_var(p, k)] = 1;
    }
  }

  auto var_of = [&](int t, int v, int k) {
    return sys.region_var(cut.region(t, m.local_vertex(t, v)), k);
  };

  // Integer marks (reparam.md §7.1) and alignment rows (§4.2, §4.3) are collected first so that
  // pivot classes are known before any row is eliminated.
  struct PendingRow {
    Terms terms;
    Rational rhs;
    RowOrigin origin;
  };
  std::vector<PendingRow> pending;
  auto equal_coords = [&](int t, int a, int b, int k, RowOrigin o) {
    pending.push_back({{{var_of(t, a, k), 1}, {var_of(t, b, k), -1}}, Rational(0), o});
  };
  auto align_face = [&](int f, int t, int input_axis, RowOrigin::Kind kind) {
    const int k = working_axis(cut.rotation(t), input_axis);
    const auto& fv = m.face_vertices(f);
    for (int x : fv) sys.integer_var[var_of(t, x, k)] = 1;
    equal_coords(t, fv[0], fv[1], k, {kind, f});
    equal_coords(t, fv[0], fv[2], k, {kind, f});
  };
  for (int f = 0; f < m.n_faces(); ++f) {
    if (m.is_boundary_face(f)) {
      align_face(f, m.halfface_tet(2 * f), pa.boundary_face_axis[f], RowOrigin::Boundary);
    } else if (pm.has_features && pm.feature_face[f]) {
      const int t = m.halfface_tet(2 * f);
      const auto& fv = m.face_vertices(f);
      const int axis =
          constant_axis(pm.param_of(t, fv[0]), pm.param_of(t, fv[1]), pm.param_of(t, fv[2]));
      if (axis < 0)
        return invalid(pm, "feature face " + std::to_string(f) + " is not aligned", {f});
      align_face(f, t, axis, RowOrigin::FeatureFace);
    }
  }
  for (int e = 0; e < m.n_edges(); ++e) {
    const bool singular = !pa.edges.empty() && pa.edges[e].singular;
    const bool feature = pm.has_features && pm.feature_edge[e];
    if (!singular && !feature) continue;
    const int a = m.edge_vertices(e)[0], b = m.edge_vertices(e)[1];
    const auto tets = m.edge_tets(e);
    for (std::size_t i = 0; i < tets.size(); ++i) {
      const int t = tets[i];
      const int axis = differing_axis(pm.param_of(t, a), pm.param_of(t, b));
      if (axis < 0) {
        return invalid(pm,
                       std::string(singular ? "singular" : "feature") + " edge " +
                           std::to_string(e) + " is not axis-aligned",
                       {e});
      }
      const int k = working_axis(cut.rotation(t), axis);
      for (int j = 0; j < 3; ++j) {
        if (j == k) continue;
        sys.integer_var[var_of(t, a, j)] = 1;
        sys.integer_var[var_of(t, b, j)] = 1;
        // Implied by the transitions around a singular edge; explicit for features (§4.2).
        if (i == 0)
          equal_coords(t, a, b, j,
                       {singular ? RowOrigin::SingularEdge : RowOrigin::FeatureEdge, e});
      }
    }
  }
  if (pm.has_features) {
    for (int v = 0; v < m.n_vertices(); ++v) {
      if (!pm.feature_vertex[v]) continue;
      for (int t : m.vertex_tets(v))
        for (int k = 0; k < 3; ++k) sys.integer_var[var_of(t, v, k)] = 1;
    }
  }
  // Pivot classes: continuous coordinates first, then translations, integer coordinates last, so
  // the free integer unknowns are coordinates and every dependent integer depends on integers
  // only ("never pivot on an integer variable if avoidable", §7.2).
  for (int v = 0; v < sys.n_vars; ++v)
    sys.elim.set_pivot_class(v, sys.is_piece_var(v) ? 1 : (sys.integer_var[v] ? 2 : 0));

  std::vector<RowOrigin> inconsistent;
  auto add = [&](const Terms& terms, const Rational& rhs, const RowOrigin& o) {
    ++sys.rows;
    switch (sys.elim.add_row(terms, rhs)) {
      case Eliminator::RowStatus::Independent:
        break;
      case Eliminator::RowStatus::Redundant:
        ++sys.redundant_rows;
        break;
      case Eliminator::RowStatus::Inconsistent:
        inconsistent.push_back(o);
        break;
    }
  };

  // Root pin (§4.5): only for the quantized map; the baseline's gauge stays free.
  if (mode == Mode::Quantized) {
    for (int k = 0; k < 3; ++k)
      add({{var_of(constraints->root_tet, constraints->root_vertex, k), 1}}, Rational(0),
          {RowOrigin::Pin, -1, k});
  }

  // Transition rows, encoding (b): X_dst(x) = R_P X_src(x) + tau_P for each vertex x of a cut face.
  {
    std::unordered_set<std::uint64_t> seen;
    std::vector<int> faces;
    for (const auto& kv : cut.cut_transition) faces.push_back(kv.first);
    std::sort(faces.begin(), faces.end());
    for (int f : faces) {
      const int p = cut.face_piece[f];
      const int hs = 2 * f + cut.face_source[f];
      const int ts = m.halfface_tet(hs), td = m.halfface_tet(hs ^ 1);
      const Rotation r = cut.piece_transition[p].rotation;
      for (int x : m.face_vertices(f)) {
        const int rs = cut.region(ts, m.local_vertex(ts, x));
        const int rd = cut.region(td, m.local_vertex(td, x));
        const std::uint64_t key = (static_cast<std::uint64_t>(p) * 0x9E3779B97F4A7C15ull) ^
                                  (static_cast<std::uint64_t>(rs) << 32) ^
                                  static_cast<std::uint64_t>(rd);
        if (!seen.insert(key).second) continue;
        for (int k = 0; k < 3; ++k) {
          add({{sys.region_var(rd, k), 1},
               {sys.region_var(rs, r.axis(k)), -r.sign(k)},
               {sys.piece_var(p, k), -1}},
              Rational(0), {RowOrigin::Transition, f, k});
        }
      }
    }
  }
  for (const PendingRow& row : pending) add(row.terms, row.rhs, row.origin);

  // Path constraints (13): X_to - tau(X_from) = R_{G(tet_to)} offset, tau composed in working
  // charts where only cut faces carry a transition (identity elsewhere).
  if (mode == Mode::Quantized) {
    for (std::size_t ci = 0; ci < constraints->constraints.size(); ++ci) {
      const PathConstraint& pc = constraints->constraints[ci];
      std::array<Terms, 3> form;
      for (int k = 0; k < 3; ++k) form[k] = {{var_of(pc.tet_from, pc.vertex_from, k), 1}};
      for (int h : pc.halffaces) {
        const int f = h >> 1;
        const int p = cut.face_piece[f];
        if (p < 0) continue;
        const Rotation r = cut.piece_transition[p].rotation;
        auto rotate = [](const std::array<Terms, 3>& in, Rotation rot) {
          std::array<Terms, 3> out;
          for (int i = 0; i < 3; ++i) {
            out[i] = in[rot.axis(i)];
            if (rot.sign(i) < 0)
              for (auto& t : out[i]) t.second = -t.second;
          }
          return out;
        };
        if ((h & 1) == cut.face_source[f]) {
          form = rotate(form, r);
          for (int k = 0; k < 3; ++k) form[k].push_back({sys.piece_var(p, k), 1});
        } else {
          for (int k = 0; k < 3; ++k) form[k].push_back({sys.piece_var(p, k), -1});
          form = rotate(form, r.inverse());
        }
      }
      const Rotation g = cut.rotation(pc.tet_to);
      const Vec3i offset = g.apply(pc.offset);
      for (int k = 0; k < 3; ++k) {
        if (!pc.constrained[g.axis(k)]) continue;
        Terms row = {{var_of(pc.tet_to, pc.vertex_to, k), 1}};
        double lhs_ref = sys.reference[row[0].first];
        for (const auto& [v, c] : form[k]) {
          row.push_back({v, -c});
          lhs_ref -= static_cast<double>(c) * sys.reference[v];
        }
        // Sanity check (§4.4): on the scaled input the residual is the local quantization error.
        sys.max_path_residual =
            std::max(sys.max_path_residual, std::fabs(static_cast<double>(offset[k]) - lhs_ref));
        add(row, Rational(static_cast<long>(offset[k])),
            {RowOrigin::Path, static_cast<int>(ci), k});
      }
    }
  }

  if (!inconsistent.empty()) {
    std::vector<int> ids;
    for (const auto& o : inconsistent) ids.push_back(o.id);
    return make_error(ErrorCode::StageFailed,
                      "igm: " + std::to_string(inconsistent.size()) +
                          " constraint rows are inconsistent with the others; the first is " +
                          describe(inconsistent[0]),
                      ids);
  }

  sys.z_of_var.assign(sys.n_vars, -1);
  for (int v = 0; v < sys.n_vars; ++v) {
    if (sys.elim.is_eliminated(v)) continue;
    sys.z_of_var[v] = static_cast<int>(sys.var_of_z.size());
    sys.var_of_z.push_back(v);
  }

  if (mode == Mode::Quantized) {
    // §4.6: every integer unknown must be a constant integer in X = P z + q.
    int free_ints = 0, fractional = 0, first_free = -1, first_frac = -1;
    for (int v = 0; v < sys.n_vars; ++v) {
      if (!sys.integer_var[v]) continue;
      if (!sys.elim.is_eliminated(v) || !sys.elim.expression(v).is_constant()) {
        if (first_free < 0) first_free = v;
        ++free_ints;
      } else if (sys.elim.expression(v).constant.get_den() != 1) {
        if (first_frac < 0) first_frac = v;
        ++fractional;
      }
    }
    if (free_ints > 0) {
      return make_error(ErrorCode::StageFailed,
                        "igm: the path constraints leave " + std::to_string(free_ints) +
                            " integer unknowns free (§4.6), e.g. " + sys.describe(pm, first_free));
    }
    if (fractional > 0) {
      return make_error(ErrorCode::StageFailed,
                        "igm: the path constraints force " + std::to_string(fractional) +
                            " integer unknowns to fractional values, e.g. " +
                            sys.describe(pm, first_frac) + " = " +
                            to_string(sys.elim.expression(first_frac).constant));
    }
  }
  log.verbose("igm: " + std::to_string(sys.rows) + " constraint rows (" +
              std::to_string(sys.redundant_rows) + " redundant), " + std::to_string(sys.n_free()) +
              " free of " + std::to_string(sys.n_vars) + " unknowns");
  return sys;
}

}  // namespace hexquant::igm
