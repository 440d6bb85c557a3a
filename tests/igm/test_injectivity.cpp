// SPDX-License-Identifier: MIT
// The injectivity steps in the reduced variables: the untangler (src/untangle) untangles a
// tangled start while the constraints stay exact; the stiffening rules touch only inverted tets.
#include <gtest/gtest.h>

#include <optional>
#include <random>

#include "igm/fixtures.h"
#include "igm/igm.h"
#include "igm/numeric.h"
#include "igm/system.h"

namespace hexquant::igm {
namespace {

struct BoxSetup {
  ParamMesh pm;
  PathConstraintSet pcs;
  std::optional<IgmSystem> sys;
};

// The 3x2x2 box with constraints to the corners (3,0,0), (0,2,0), (0,0,2) at scale 2.
BoxSetup box_setup() {
  BoxSetup s;
  test::BoxSpec spec;
  s.pm = test::make_box(spec);
  const TetMesh& m = s.pm.mesh;
  s.pcs.root_vertex = 0;
  s.pcs.root_tet = test::tet_with_vertex(m, 0);
  s.pcs.scale = 2;
  const int corners[3] = {test::box_vertex(spec, spec.nx, 0, 0),
                          test::box_vertex(spec, 0, spec.ny, 0),
                          test::box_vertex(spec, 0, 0, spec.nz)};
  const Vec3i off[3] = {{3, 0, 0}, {0, 2, 0}, {0, 0, 2}};
  for (int a = 0; a < 3; ++a)
    s.pcs.constraints.push_back(test::make_constraint(
        m, 0, s.pcs.root_tet, corners[a], test::tet_with_vertex(m, corners[a]), off[a]));
  auto sys = build_system(s.pm, analyze(s.pm), Mode::Quantized, &s.pcs, 2.0, Logger());
  EXPECT_TRUE(sys.ok()) << sys.error().message;
  s.sys = std::move(sys).value();
  return s;
}

int count_inverted_at(const TetData& data, const ReducedMap& map, const std::vector<double>& y,
                      double margin) {
  std::vector<double> x;
  map.eval(y, x);
  return count_inverted(relative_dets(data, x), margin);
}

TEST(Injectivity, UntanglerUntanglesATangledStart) {
  BoxSetup s = box_setup();
  const TetData data = build_tet_data(s.pm, *s.sys);
  const ReducedMap map(*s.sys, {}, {});
  std::vector<double> y(map.n_active());
  for (int a = 0; a < map.n_active(); ++a)
    y[a] = s.sys->reference[s.sys->var_of_z[map.z_of_active(a)]];
  QuadraticProblem qp(data, map, y);
  qp.assemble({});
  ASSERT_TRUE(qp.solve({}, {}, y));
  std::vector<double> x;
  map.eval(y, x);
  ASSERT_EQ(count_inverted(relative_dets(data, x), 0.0), 0);
  // Tangle: move every free unknown by up to 0.6 grid units.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> noise(-0.6, 0.6);
  for (double& v : y) v += noise(rng);
  map.eval(y, x);
  const int tangled = count_inverted(relative_dets(data, x), 0.0);
  ASSERT_GT(tangled, 0) << "the perturbation must invert some tets for this test to mean anything";
  InjectivityOptions opt;
  const std::vector<double> y_before = y;
  const UntangleReport b = untangle_map(data, map, y, opt, Logger());
  map.eval(y, x);
  EXPECT_EQ(count_inverted(relative_dets(data, x), opt.min_relative_det), 0)
      << tangled << " tangled at start";
  EXPECT_TRUE(b.untangled) << b.stop_reason;
  EXPECT_EQ(b.inverted_before, count_inverted_at(data, map, y_before, opt.min_relative_det));
  EXPECT_GT(b.min_det, opt.min_relative_det);
  EXPECT_GT(b.newton_iterations, 0);
  EXPECT_FALSE(b.eps_schedule.empty());
  // The constraints hold whatever y is: the untangled map still satisfies them exactly after
  // recovery (checked by the quantized pipeline tests); here the corners stay pinned.
}

TEST(Injectivity, StiffeningRulesTouchOnlyInvertedTets) {
  BoxSetup s = box_setup();
  const TetData data = build_tet_data(s.pm, *s.sys);
  const int nt = data.n_tets();
  std::vector<double> x(data.target);  // the scaled input: det = 1 everywhere
  std::vector<double> dets = relative_dets(data, x);
  for (double d : dets) EXPECT_NEAR(d, 1.0, 1e-12);
  dets[3] = -0.5;
  dets[7] = 0.0;
  InjectivityOptions opt;
  std::vector<double> w(nt, 1.0);
  EXPECT_EQ(stiffen(data, x, dets, opt, w), 2);
  for (int t = 0; t < nt; ++t) EXPECT_EQ(w[t], (t == 3 || t == 7) ? opt.stiffening_factor : 1.0);
  opt.max_weight = 10;
  for (int i = 0; i < 5; ++i) stiffen(data, x, dets, opt, w);
  EXPECT_EQ(w[3], 10.0);  // capped
  opt.rule = StiffeningRule::Distortion;
  std::vector<double> wd(nt, 1.0);
  EXPECT_EQ(stiffen(data, x, dets, opt, wd), 2);
  for (int t = 0; t < nt; ++t) {
    if (t == 3 || t == 7) {
      EXPECT_GE(wd[t], 1.0);
      EXPECT_LE(wd[t], 2.0);  // additive, at most +1 per iteration
    } else {
      EXPECT_EQ(wd[t], 1.0);
    }
  }
}

}  // namespace
}  // namespace hexquant::igm
