// SPDX-License-Identifier: MIT
// Mesh freedom (issue 13 item 2): exact detection of over-constrained elements, the exact local
// refinement with the path constraints carried over, and the integer-grid map on refined meshes.
#include <gtest/gtest.h>

#include "core/predicates.h"
#include "generate/generate.h"
#include "igm/fixtures.h"
#include "igm/freedom.h"
#include "igm/igm.h"
#include "igm/refine.h"
#include "igm/system.h"

namespace hexquant::igm {
namespace {

// Every ring of the mesh on which a path constraint and the root can be carried: a box with
// constraints to its three corners, and its charts scrambled (transitions on every face).
struct Case {
  ParamMesh pm;
  PathConstraintSet pcs;
  Rational volume;
};

Case box_case(bool scrambled, int nx = 3) {
  test::BoxSpec spec;
  spec.nx = nx;
  Case c;
  c.pm = test::make_box(spec);
  std::vector<Rotation> rot;
  if (scrambled) c.pm = test::scramble_charts(c.pm, 7, &rot);
  const TetMesh& m = c.pm.mesh;
  const int root = test::box_vertex(spec, 0, 0, 0);
  c.pcs.root_vertex = root;
  c.pcs.root_tet = test::tet_with_vertex(m, root);
  c.pcs.scale = 2;
  const int corners[3] = {test::box_vertex(spec, spec.nx, 0, 0),
                          test::box_vertex(spec, 0, spec.ny, 0),
                          test::box_vertex(spec, 0, 0, spec.nz)};
  const Vec3i ext(3, 2, 2);
  for (int a = 0; a < 3; ++a) {
    Vec3i off(0, 0, 0);
    off[a] = ext[a];
    const int t = test::tet_with_vertex(m, corners[a]);
    PathConstraint pc = test::make_constraint(m, root, c.pcs.root_tet, corners[a], t, off);
    if (scrambled) pc.offset = rot[t].apply(pc.offset);
    c.pcs.constraints.push_back(pc);
  }
  c.volume = Rational(12);
  return c;
}

Rational exact_volume(const ParamMesh& pm) {
  Rational v;
  for (int t = 0; t < pm.mesh.n_tets(); ++t)
    v += det3(pm.param(t, 0), pm.param(t, 1), pm.param(t, 2), pm.param(t, 3));
  return v / 6;
}

IgmOptions options(int refinement_rounds) {
  IgmOptions o;
  o.refinement_rounds = refinement_rounds;
  return o;
}

void expect_valid_on(const ParamMesh& pm, const PathConstraintSet& pcs, const Rational& volume) {
  const ParamAnalysis pa = analyze(pm);
  auto r = compute_integer_grid_map(pm, pa, pcs, options(0));
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_TRUE(r->report.valid_igm) << r->report.check.reason;
  EXPECT_EQ(r->report.volume, volume);
  const ParamAnalysis pa_out = analyze(r->map);
  for (const Vec3Q& res : path_constraint_residuals(r->map, pa_out, pcs)) EXPECT_EQ(res, Vec3Q());
}

TEST(RefineInput, CarriesPathConstraintsAndTheMapOver) {
  for (bool scrambled : {false, true}) {
    SCOPED_TRACE(scrambled ? "scrambled charts" : "identity charts");
    const Case c = box_case(scrambled);
    const TetMesh& m = c.pm.mesh;
    const ParamAnalysis pa = analyze(c.pm);
    // Interior and boundary faces and edges, among them faces and edges of the constraint paths.
    std::vector<int> faces, edges;
    for (int f = 0; f < m.n_faces(); f += 5) faces.push_back(f);
    for (int e = 0; e < m.n_edges(); e += 7) edges.push_back(e);
    auto r = refine_input(c.pm, pa, c.pcs, faces, edges);
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_EQ(r->faces_split, static_cast<int>(faces.size()));
    EXPECT_GT(r->edges_split, 0);
    EXPECT_GT(r->pm.mesh.n_tets(), m.n_tets() + 2 * r->faces_split);
    EXPECT_TRUE(r->pa.seamless());
    EXPECT_EQ(r->pa.inverted_tets + r->pa.degenerate_tets, 0);
    EXPECT_EQ(exact_volume(r->pm), exact_volume(c.pm));  // exact splits
    EXPECT_EQ(r->pa.singular_edges.size() > 0, pa.singular_edges.size() > 0);
    ASSERT_TRUE(validate_path_constraints(r->pm, r->constraints).ok());
    // The input map satisfies the carried constraints exactly where it satisfied the old ones.
    const auto before = path_constraint_residuals(c.pm, pa, c.pcs);
    const auto after = path_constraint_residuals(r->pm, r->pa, r->constraints);
    ASSERT_EQ(before.size(), after.size());
    for (std::size_t i = 0; i < before.size(); ++i) EXPECT_EQ(before[i], after[i]) << i;
    expect_valid_on(r->pm, r->constraints, c.volume);
  }
}

// One cell thick in u, with the u extent quantized to zero: every vertex is on u = 0.
TEST(FindOverConstrained, ACollapsedExtentMakesEveryTetFlat) {
  Case c = box_case(false, 1);
  c.pcs.constraints[0].offset = Vec3i(0, 0, 0);  // the u extent quantized to zero
  const ParamAnalysis pa = analyze(c.pm);
  auto sys = build_system(c.pm, pa, Mode::Quantized, &c.pcs, 2.0, Logger());
  ASSERT_TRUE(sys.ok()) << sys.error().message;
  const OverConstrained oc = find_over_constrained(c.pm, pa, *sys);
  EXPECT_EQ(static_cast<int>(oc.flat_tets.size()), c.pm.mesh.n_tets());
  EXPECT_TRUE(oc.forced_tets.empty());
  // No refinement can give a zero-extent box volume: reported invalid after the rounds, not hung.
  IgmOptions o = options(2);
  o.injectivity.stall_rounds = 4;
  auto r = compute_integer_grid_map(c.pm, pa, c.pcs, o);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_FALSE(r->report.valid_igm);
  EXPECT_EQ(r->report.method, "refined");
  EXPECT_GT(r->report.tets_added, 0);
}

TEST(FindOverConstrained, TheUnconstrainedBoxHasNone) {
  const Case c = box_case(true);
  const ParamAnalysis pa = analyze(c.pm);
  auto sys = build_system(c.pm, pa, Mode::Quantized, &c.pcs, 2.0, Logger());
  ASSERT_TRUE(sys.ok());
  EXPECT_TRUE(find_over_constrained(c.pm, pa, *sys).empty());
  auto r = compute_integer_grid_map(c.pm, pa, c.pcs, options(3));
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->report.method, "global");
  EXPECT_EQ(r->report.tets_added, 0);
}

// A U-shaped polycube without walls: the edges joining the two concave creases through the
// middle block have both ends on y = 1 (the tops of the two arms). Without walls nothing says
// that the plane is a wall inside the block, so they count as pinned and are split; the map on
// the refined mesh is the same integer grid.
TEST(FindOverConstrained, PinnedEdgesOfAUShapeAreSplit) {
  GenerateOptions g;
  g.shape = ShapeKind::Polycube;
  g.boxes = {{{0, 0, 0}, {1, 1, 2}}, {{1, 0, 0}, {2, 2, 2}}, {{2, 0, 0}, {3, 1, 2}}};
  auto shape = generate(g);
  ASSERT_TRUE(shape.ok()) << shape.error().message;
  const ParamMesh& pm = shape->mesh;
  ASSERT_FALSE(pm.has_walls);
  const ParamAnalysis pa = analyze(pm);
  ASSERT_FALSE(pa.singular_nodes.empty());
  const int root = pa.singular_nodes[0];
  PathConstraintSet pcs = test::constraints_from_igm(pm, pa, root, pm.mesh.vertex_tets(root)[0]);
  pcs.scale = 1;
  auto sys = build_system(pm, pa, Mode::Quantized, &pcs, 1.0, Logger());
  ASSERT_TRUE(sys.ok()) << sys.error().message;
  const OverConstrained oc = find_over_constrained(pm, pa, *sys);
  EXPECT_FALSE(oc.pinned_edges.empty());
  for (int e : oc.pinned_edges) {
    const auto& ev = pm.mesh.edge_vertices(e);
    EXPECT_EQ(pm.mesh.position(ev[0])[1], 1.0);
    EXPECT_EQ(pm.mesh.position(ev[1])[1], 1.0);
  }
  auto r = compute_integer_grid_map(pm, pa, pcs, options(3));
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_TRUE(r->report.valid_igm) << r->report.check.reason;
  EXPECT_EQ(r->report.method, "refined");
  EXPECT_GT(r->report.tets_added, 0);
  EXPECT_EQ(r->map.mesh.n_tets(), pm.mesh.n_tets() + r->report.tets_added);
  EXPECT_EQ(r->report.volume, Rational(8));
}

}  // namespace
}  // namespace hexquant::igm
