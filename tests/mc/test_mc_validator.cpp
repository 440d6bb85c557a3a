// SPDX-License-Identifier: MIT
// The validator rejects broken walls and tampered complexes, naming the entity.
#include <gtest/gtest.h>

#include "mc/mc_invariants.h"
#include "mc/synthetic.h"

namespace hexquant {
namespace {

using test::BuiltMc;

bool mentions(const McValidation& v, const std::string& a, const std::string& b = "") {
  for (const auto& f : v.failures)
    if (f.find(a) != std::string::npos && f.find(b) != std::string::npos) return true;
  return false;
}

std::string all(const McValidation& v) {
  std::string s;
  for (const auto& f : v.failures) s += f + "\n";
  return s;
}

int face_with(const ParamMesh& pm, const std::function<bool(const std::array<Vec3Q, 3>&)>& rule) {
  const TetMesh& m = pm.mesh;
  for (int f = 0; f < m.n_faces(); ++f) {
    const int t = m.halfface_tet(2 * f);
    std::array<Vec3Q, 3> p;
    for (int i = 0; i < 3; ++i) p[i] = pm.param_of(t, m.face_vertices(f)[i]);
    if (rule(p)) return f;
  }
  return -1;
}

bool on_x(const std::array<Vec3Q, 3>& p, const Rational& x) {
  return p[0][0] == x && p[1][0] == x && p[2][0] == x;
}

TEST(McValidator, AWallFaceRemovedIsRejected) {
  for (std::uint32_t seed : {0u, 5u}) {
    const auto s = test::polycube({{0, 0, 0}, {1, 0, 0}});
    test::Synthetic t = s;
    if (seed) test::scramble(t, seed);
    ParamMesh pm = test::make_mesh(t, s, test::on_integer_plane);
    const ParamMesh ref = test::make_mesh(s, test::on_integer_plane);
    const int f = face_with(ref, [](const auto& p) { return on_x(p, 1); });
    ASSERT_GE(f, 0);
    pm.wall_face[f] = 0;
    BuiltMc b;
    ASSERT_TRUE(test::build_mc(std::move(pm), b));
    EXPECT_FALSE(b.validation.ok());
    EXPECT_TRUE(mentions(b.validation, "block 0", "box boundary")) << all(b.validation);
  }
}

TEST(McValidator, AStrayWallFaceIsRejected) {
  // An axis-aligned face inside a subdivided cube: the complex builds, the validator refuses it.
  const auto s = test::polycube({{0, 0, 0}}, 2);
  ParamMesh pm = test::make_mesh(s, test::on_integer_plane);
  const Rational half(1, 2);
  const int f = face_with(pm, [&](const auto& p) { return on_x(p, half); });
  ASSERT_GE(f, 0);
  pm.wall_face[f] = 1;
  BuiltMc b;
  ASSERT_TRUE(test::build_mc(std::move(pm), b));
  EXPECT_FALSE(b.validation.ok());
  EXPECT_TRUE(mentions(b.validation, "wall face " + std::to_string(f), "box boundary"))
      << all(b.validation);
}

TEST(McValidator, AWallFaceRemovedFromThePrismIsRejected) {
  const auto s = test::prism(3);
  ParamMesh pm = test::make_mesh(s, test::on_integer_plane);
  // A sector interface face (u = 0 in its chart) that is not on the boundary.
  int f = -1;
  for (int g = 0; g < pm.mesh.n_faces() && f < 0; ++g) {
    if (pm.mesh.is_boundary_face(g) || !pm.wall_face[g]) continue;
    f = g;
  }
  ASSERT_GE(f, 0);
  pm.wall_face[f] = 0;
  BuiltMc b;
  ASSERT_TRUE(test::build_mc(std::move(pm), b));
  EXPECT_FALSE(b.validation.ok());
  EXPECT_TRUE(mentions(b.validation, "block")) << all(b.validation);
}

TEST(McValidator, AnUnalignedWallFaceIsRejectedByTheBuilder) {
  const auto s = test::polycube({{0, 0, 0}});
  ParamMesh pm = test::make_mesh(s, test::on_integer_plane);
  int f = -1;
  for (int g = 0; g < pm.mesh.n_faces() && f < 0; ++g)
    if (!pm.mesh.is_boundary_face(g)) f = g;  // interior faces of the Kuhn cube are diagonal
  pm.wall_face[f] = 1;
  BuiltMc b;
  const auto r = test::build_mc(std::move(pm), b);
  ASSERT_FALSE(r);
  EXPECT_NE(std::string(r.message()).find("face " + std::to_string(f)), std::string::npos)
      << r.message();
  EXPECT_NE(std::string(r.message()).find("not axis-aligned"), std::string::npos) << r.message();
}

TEST(McValidator, ASingularEdgeInsideABlockIsRejected) {
  // The prism without its sector walls: the singular axis would lie inside a block.
  BuiltMc b;
  const auto r =
      test::build_mc(test::make_mesh(test::prism(3), [](const auto&) { return false; }), b);
  ASSERT_FALSE(r);
  EXPECT_NE(std::string(r.message()).find("singular edge"), std::string::npos) << r.message();
}

TEST(McValidator, TamperedComplexesAreRejected) {
  BuiltMc b;
  ASSERT_TRUE(test::build_mc(
      test::make_mesh(test::polycube({{0, 0, 0}, {1, 0, 0}}), test::on_integer_plane), b));
  ASSERT_TRUE(b.validation.ok()) << all(b.validation);
  {
    MotorcycleComplex mc = b.mc;
    mc.arcs[3].length += 1;
    const auto v = validate(mc, b.pm, b.pa);
    EXPECT_TRUE(mentions(v, "arc 3", "length")) << all(v);
  }
  {
    MotorcycleComplex mc = b.mc;
    mc.blocks[1].hi[0] += 1;
    const auto v = validate(mc, b.pm, b.pa);
    EXPECT_TRUE(mentions(v, "block 1", "box")) << all(v);
  }
  {
    MotorcycleComplex mc = b.mc;
    int p = 0;
    while (mc.patches[p].boundary) ++p;
    mc.patches[p].transition.translation[1] += 1;
    const auto v = validate(mc, b.pm, b.pa);
    EXPECT_TRUE(mentions(v, "patch " + std::to_string(p), "transition")) << all(v);
  }
  {
    MotorcycleComplex mc = b.mc;
    std::swap(mc.blocks[0].edges[0], mc.blocks[0].edges[1]);
    const auto v = validate(mc, b.pm, b.pa);
    EXPECT_TRUE(mentions(v, "block 0", "block edge")) << all(v);
  }
  {
    MotorcycleComplex mc = b.mc;
    mc.patches[0].sides.pop_back();
    const auto v = validate(mc, b.pm, b.pa);
    EXPECT_TRUE(mentions(v, "patch 0", "sides")) << all(v);
  }
  {
    MotorcycleComplex mc = b.mc;
    mc.singular_links.pop_back();
    const auto v = validate(mc, b.pm, b.pa);
    EXPECT_FALSE(v.ok());
  }
}

}  // namespace
}  // namespace hexquant
