// SPDX-License-Identifier: MIT
// Precision of the lazy constraints per family (paper Sec. 5.3): on quantizations with
// legitimate contacts (valid: nothing may cut them) and with violating ones (Fig. 8-type
// collapses: every constraint generated must cut them), the solver's discovery and the
// independent checker must agree.
//  - type (i), eq. (10): a link is cut exactly when the sum of its lengths is <= 0;
//  - type (ii), eq. (11): discovery (Dijkstra forests, Sec. 5.4) finds a violation exactly when
//    the checker's zero-distance flood finds a contact, and every row and exact disjunction either
//    one generates is violated by the quantization it was generated from (it cuts it);
//  - types (iii)/(iv), eq. (12): a cycle row is generated only when the cycle collapses.
// The quantizations: the optimum with all constraints (valid, with zero arcs and legitimate
// contacts at s = 0), the optimum of the ablation without lazy constraints (collapsed
// singularities, Fig. 8 center), and non-negative combinations of the two (consistent, and
// non-negative blocks (8) stay non-negative).
// Feature curves on the boundary are critical links like singular arcs (the integer-grid map keeps
// them on grid lines): shapes with feature lines marked on boundary faces add that family, and a
// dedicated test builds violating and legitimate feature contacts by hand.
#include <gtest/gtest.h>

#include <functional>

#include "generate/generate.h"
#include "mc/mc.h"
#include "quantize/entities.h"
#include "quantize/integer_program.h"
#include "quantize/quantize.h"
#include "quantize/separation.h"

namespace hexquant {
namespace {

using namespace quantize_detail;

struct Shape {
  std::string name;
  GenerateOptions options;
  // Marks feature edges (identity-map polycubes; the boxes actually generated).
  std::function<void(ParamMesh&, const std::vector<IntBox>&)> features;
};

// Marks as feature edges the edges of boundary faces with normal +-z that run along `axis` at
// coordinate `at` of the other in-plane axis (positions are the parameters: identity maps), and
// closes them as the reader does (a vertex with other than 0 or 2 feature edges is a feature
// vertex). The lines lie on walls when `at` is a box coordinate.
void mark_boundary_lines(ParamMesh& pm, int axis, double at) {
  const TetMesh& m = pm.mesh;
  const int other = 1 - axis;  // axis is 0 (x) or 1 (y); lines on faces of constant z
  pm.has_features = true;
  for (int f = 0; f < m.n_faces(); ++f) {
    if (!m.is_boundary_face(f)) continue;
    const auto& v = m.face_vertices(f);
    const double z = m.position(v[0])[2];
    if (m.position(v[1])[2] != z || m.position(v[2])[2] != z) continue;
    for (int k = 0; k < 3; ++k) {
      const Vec3d& a = m.position(v[k]);
      const Vec3d& b = m.position(v[(k + 1) % 3]);
      if (a[other] != at || b[other] != at || a[axis] == b[axis]) continue;
      pm.feature_edge[m.find_edge(v[k], v[(k + 1) % 3])] = 1;
    }
  }
  std::vector<int> degree(m.n_vertices(), 0);
  for (int e = 0; e < m.n_edges(); ++e)
    if (pm.feature_edge[e])
      for (int u : m.edge_vertices(e)) ++degree[u];
  for (int u = 0; u < m.n_vertices(); ++u) pm.feature_vertex[u] = degree[u] != 0 && degree[u] != 2;
}

// 3 x 3 x 1 slab of nine unit boxes (walls at x, y = 1, 2) with feature lines on its top and
// bottom faces at x = 1 and x = 2 (along y) and at y = 1 (along x): they cross each other and end
// on the creases.
GenerateOptions feature_slab() {
  GenerateOptions o;
  o.shape = ShapeKind::Polycube;
  for (int x = 0; x < 3; ++x)
    for (int y = 0; y < 3; ++y) o.boxes.push_back({{x, y, 0}, {x + 1, y + 1, 1}});
  return o;
}
void feature_slab_lines(ParamMesh& pm, const std::vector<IntBox>&) {
  mark_boundary_lines(pm, 1, 1);
  mark_boundary_lines(pm, 1, 2);
  mark_boundary_lines(pm, 0, 1);
}

// Feature lines for a generated polycube: along y at the first box coordinate strictly inside
// the bounding box in x, and along x likewise in y.
void interior_box_lines(ParamMesh& pm, const std::vector<IntBox>& boxes) {
  for (int axis = 0; axis < 2; ++axis) {
    const int other = 1 - axis;
    int lo = boxes[0].lo[other], hi = boxes[0].hi[other];
    for (const IntBox& b : boxes) {
      lo = std::min(lo, b.lo[other]);
      hi = std::max(hi, b.hi[other]);
    }
    int at = lo;
    for (const IntBox& b : boxes)
      for (int c : {b.lo[other], b.hi[other]})
        if (at == lo && c > lo && c < hi) at = c;
    if (at != lo) mark_boundary_lines(pm, axis, at);
  }
}

std::vector<Shape> shapes() {
  std::vector<Shape> out;
  for (int k : {3, 5}) {
    GenerateOptions o;
    o.shape = ShapeKind::Prism;
    o.prism_valence = k;
    out.push_back({"prism-" + std::to_string(k), o, {}});
  }
  GenerateOptions fig6;  // paper Fig. 6: two offset concave edges that Z>=0 can align
  fig6.shape = ShapeKind::Polycube;
  fig6.boxes = {{{10, 0, 0}, {20, 30, 10}}, {{0, 0, 0}, {10, 10, 10}}, {{20, 0, 0}, {30, 11, 10}}};
  out.push_back({"fig6 bar", fig6, {}});
  GenerateOptions tunnel;  // genus 1: a frame around a hole (type iv cycles)
  tunnel.shape = ShapeKind::Polycube;
  tunnel.boxes = {{{0, 0, 0}, {3, 1, 1}},
                  {{0, 2, 0}, {3, 3, 1}},
                  {{0, 1, 0}, {1, 2, 1}},
                  {{2, 1, 0}, {3, 2, 1}}};
  out.push_back({"tunnel", tunnel, {}});
  for (std::uint64_t seed : {3u, 11u, 29u}) {  // random polycubes (the stress corpus' kind)
    GenerateOptions o;
    o.shape = ShapeKind::Polycube;
    o.random_boxes = 5;
    o.seed = seed;
    out.push_back({"polycube seed " + std::to_string(seed), o, {}});
  }
  // Boundary feature curves (critical links that are not singular).
  out.push_back({"feature slab", feature_slab(), feature_slab_lines});
  for (std::uint64_t seed : {3u, 11u}) {
    GenerateOptions o;
    o.shape = ShapeKind::Polycube;
    o.random_boxes = 5;
    o.seed = seed;
    // Lines at a box coordinate strictly inside the bounding box, so they lie on walls.
    out.push_back(
        {"polycube seed " + std::to_string(seed) + " with feature lines", o, interior_box_lines});
  }
  return out;
}

struct Verdicts {
  std::vector<LazyRow> discovery, checker, topology;
  int collapsed_links = 0, cut_links = 0;
};

Verdicts verdicts(const MotorcycleComplex& mc, const std::vector<std::int64_t>& x) {
  const McIndex ix(mc);
  const EntityIndex ent = collect_entities(mc);
  const QCharts q = build_qcharts(mc, ix.positions, x);
  EXPECT_TRUE(q.consistent);
  Verdicts v;
  v.discovery = find_separation_violations(ix, ent, q, x);
  v.checker = find_checker_violations(ix, ent, q, x, 1000, true);
  v.topology = find_topology_violations(mc, generator_cycles(ix, ent), x);
  for (const Entity& e : ent.entities) {
    if (e.kind != Entity::Kind::Link || e.halfarcs.empty()) continue;
    std::int64_t s = 0;
    Row row;  // (10) as the solver states it
    row.rhs = 1;
    for (HalfArcId ha : e.halfarcs) {
      s += x[ha.arc().idx];
      row.vars.push_back(ha.arc().idx);
      row.coeffs.push_back(1);
    }
    v.collapsed_links += s <= 0;
    v.cut_links += !row_holds(row, x);
  }
  return v;
}

// Every generated constraint must cut the quantization it was generated from.
void expect_cuts(const std::vector<LazyRow>& rows, const std::vector<std::int64_t>& x,
                 const std::string& what) {
  for (const LazyRow& r : rows) {
    if (!r.row.vars.empty()) {
      EXPECT_FALSE(row_holds(r.row, x)) << what << ": row " << r.what;
    }
    for (const Disjunction& d : r.exact) {
      EXPECT_FALSE(d.alternatives.empty()) << what << ": " << r.what;
      EXPECT_FALSE(disjunction_holds(d, x)) << what << ": disjunction " << r.what;
    }
  }
}

TEST(QuantizePrecision, DiscoveryAndCheckerAgreePerFamily) {
  int legit = 0, violating = 0;
  for (const Shape& s : shapes()) {
    GenerateOptions o = s.options;
    o.walls = true;
    auto g = generate(o);
    ASSERT_TRUE(g.ok()) << s.name << ": " << g.error().message;
    if (s.features) s.features(g->mesh, g->boxes);
    const ParamAnalysis pa = analyze(g->mesh);
    auto mc = build_motorcycle_complex(g->mesh, pa);
    ASSERT_TRUE(mc.ok()) << s.name;
    if (s.features) {  // the feature family is really there: curves that are not singular
      int feature_arcs = 0;
      for (const Arc& a : mc->arcs) feature_arcs += a.feature && !a.singular;
      EXPECT_GT(feature_arcs, 0) << s.name;
    }
    for (ArcRange r : {ArcRange::NonNegative, ArcRange::Integer}) {
      QuantizeOptions qo;
      qo.scale = 0;
      qo.range = r;
      const auto good = quantize(*mc, qo);
      ASSERT_TRUE(good.ok()) << s.name << ": " << good.error().message;
      qo.lazy_constraints = false;
      const auto bad = quantize(*mc, qo);
      ASSERT_TRUE(bad.ok()) << s.name;
      std::vector<std::vector<std::int64_t>> candidates{good->length, bad->length};
      for (int k : {1, 2}) {
        std::vector<std::int64_t> mix = good->length;
        for (std::size_t a = 0; a < mix.size(); ++a) mix[a] += k * bad->length[a];
        candidates.push_back(mix);
      }
      for (std::size_t i = 0; i < candidates.size(); ++i) {
        const auto& x = candidates[i];
        const std::string what = s.name + " " + to_string(r) + " candidate " + std::to_string(i);
        const QuantizationCheck chk = check_quantization(*mc, x);
        ASSERT_TRUE(chk.consistent) << what;
        const Verdicts v = verdicts(*mc, x);
        // (i): the row (10) cuts exactly the collapsed links.
        EXPECT_EQ(v.cut_links, v.collapsed_links) << what;
        // (ii): the forest search and the flood agree on whether a contact exists.
        EXPECT_EQ(v.discovery.empty(), v.checker.empty())
            << what << ": discovery " << v.discovery.size() << ", checker " << v.checker.size()
            << (v.discovery.empty() ? "" : " (" + v.discovery[0].what + ")")
            << (v.checker.empty() ? "" : " (" + v.checker[0].what + ")");
        expect_cuts(v.discovery, x, what);
        expect_cuts(v.checker, x, what);
        // (iii)/(iv): only collapsing cycles produce rows, and they cut.
        expect_cuts(v.topology, x, what);
        const bool invalid = v.collapsed_links > 0 || !v.checker.empty() || !v.topology.empty();
        EXPECT_EQ(chk.valid, !invalid) << what;
        if (i == 0) {
          // The solver's answer: valid, nothing cuts it (the legitimate contacts it keeps at
          // s = 0, e.g. links on their own boundary regions, are not cut).
          EXPECT_TRUE(chk.valid) << what;
          EXPECT_TRUE(v.discovery.empty()) << what;
        }
        (chk.valid ? legit : violating)++;
      }
    }
  }
  // Both kinds occur (the corpus is not trivially one-sided).
  EXPECT_GT(legit, 10);
  EXPECT_GT(violating, 5);
}

// Hand-built quantizations of the feature slab (identity map, so an arc's parameter interval is
// read off its end nodes' positions). Lengths: per axis, one value per unit interval [i, i + 1].
std::vector<std::int64_t> slab_lengths(const MotorcycleComplex& mc, const ParamMesh& pm,
                                       const std::array<std::array<int, 3>, 3>& unit) {
  std::vector<std::int64_t> x(mc.n_arcs(), 0);
  for (int a = 0; a < mc.n_arcs(); ++a) {
    const Vec3d& p = pm.mesh.position(mc.nodes[mc.arcs[a].from.idx].vertex);
    const Vec3d& q = pm.mesh.position(mc.nodes[mc.arcs[a].to.idx].vertex);
    for (int k = 0; k < 3; ++k) {
      if (p[k] == q[k]) continue;
      const int lo = static_cast<int>(std::min(p[k], q[k])),
                hi = static_cast<int>(std::max(p[k], q[k]));
      for (int i = lo; i < hi; ++i) x[a] += unit[k][i];
    }
  }
  return x;
}

bool names_pair(const QuantizationCheck& c, const std::string& a, const std::string& b) {
  for (const std::string& v : c.violations) {
    const auto i = v.find(a);
    if (i == std::string::npos) continue;
    if (v.find(b, a == b ? i + a.size() : 0) != std::string::npos) return true;
  }
  return false;
}

TEST(QuantizePrecision, BoundaryFeatureCurvesAreSeparated) {
  GenerateOptions o = feature_slab();
  o.walls = true;
  auto g = generate(o);
  ASSERT_TRUE(g.ok()) << g.error().message;
  feature_slab_lines(g->mesh, g->boxes);
  const ParamAnalysis pa = analyze(g->mesh);
  auto mc = build_motorcycle_complex(g->mesh, pa);
  ASSERT_TRUE(mc.ok()) << mc.error().message;
  int feature_arcs = 0;
  for (const Arc& a : mc->arcs) feature_arcs += a.feature && !a.singular;
  ASSERT_EQ(feature_arcs, 2 * 3 * 3);  // three lines of three unit arcs on top and bottom

  struct Case {
    std::string what;
    std::array<std::array<int, 3>, 3> unit;
    bool valid;
    std::vector<std::pair<std::string, std::string>> pairs;  // entity kinds the checker names
  };
  const std::vector<Case> cases{
      // Legitimate: the lines cross at shared nodes and end on the creases; the unit [2, 3] in
      // y is zero, so the lines along y reach the crease y = 3 at their own end nodes (in D1 u D2).
      {"crossing lines, y in [2, 3] collapsed", {{{1, 1, 1}, {1, 1, 0}, {1, 0, 0}}}, true, {}},
      // The lines x = 1 and x = 2 coincide: two feature curves (condition ii).
      {"x in [1, 2] collapsed",
       {{{1, 0, 1}, {1, 1, 1}, {1, 0, 0}}},
       false,
       {{"feature link", "feature link"}}},
      // The line x = 1 lies on the crease x = 0 and on the side face x = 0.
      {"x in [0, 1] collapsed",
       {{{0, 1, 1}, {1, 1, 1}, {1, 0, 0}}},
       false,
       {{"feature link", "singular link"}, {"feature link", "boundary region"}}},
      // Everything but one unit per axis collapsed (the optimum when features are ignored).
      {"one unit per axis",
       {{{1, 0, 0}, {1, 0, 0}, {1, 0, 0}}},
       false,
       {{"feature link", "feature link"}, {"feature link", "singular link"}}},
  };
  for (const Case& c : cases) {
    const std::vector<std::int64_t> x = slab_lengths(*mc, g->mesh, c.unit);
    const QuantizationCheck chk = check_quantization(*mc, x);
    ASSERT_TRUE(chk.consistent) << c.what;
    EXPECT_EQ(chk.valid, c.valid) << c.what << ": "
                                  << (chk.violations.empty() ? "" : chk.violations[0]);
    for (const auto& [a, b] : c.pairs)
      EXPECT_TRUE(names_pair(chk, a, b) || names_pair(chk, b, a))
          << c.what << ": " << a << " / " << b;
    const Verdicts v = verdicts(*mc, x);
    EXPECT_EQ(v.discovery.empty(), c.valid) << c.what;
    EXPECT_EQ(v.checker.empty(), c.valid) << c.what;
    expect_cuts(v.discovery, x, c.what);
    expect_cuts(v.checker, x, c.what);
  }

  // The solver: every range gives the 3 x 2 x 1 grid the separated lines need (x: crease, two
  // lines, crease; y: crease, one line, crease), certified; without the feature marks the slab
  // needs fewer.
  for (ArcRange r : {ArcRange::Positive, ArcRange::NonNegative, ArcRange::Integer}) {
    QuantizeOptions qo;
    qo.scale = 0;
    qo.range = r;
    const auto q = quantize(*mc, qo);
    ASSERT_TRUE(q.ok()) << to_string(r) << ": " << q.error().message;
    EXPECT_TRUE(check_quantization(*mc, q->length).valid) << to_string(r);
    EXPECT_EQ(q->hexes, r == ArcRange::Positive ? 9 : 6) << to_string(r);
  }
  ParamMesh plain = g->mesh;
  plain.has_features = false;
  auto mc_plain = build_motorcycle_complex(plain, analyze(plain));
  ASSERT_TRUE(mc_plain.ok());
  QuantizeOptions qo;
  qo.scale = 0;
  qo.range = ArcRange::NonNegative;
  const auto q = quantize(*mc_plain, qo);
  ASSERT_TRUE(q.ok());
  // Fewer hexes than 6: the separated feature curves are what needs the 3 x 2 x 1 grid. (One hex,
  // the box, would be valid; the checker still rejects it: patches of two side faces that meet
  // only along their common crease through zero-length patches count as a contact today.)
  EXPECT_LT(q->hexes, 6);
}

}  // namespace
}  // namespace hexquant
