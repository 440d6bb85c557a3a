// SPDX-License-Identifier: MIT
// Automatic sanitization on real data: exact dataset files (mc3d-samples, with walls) converted
// to doubles with 1e-9 relative noise go through `hexquant mc --walls-from-input` and give the
// same valid motorcycle complex as the exact file; --no-sanitize makes mc reject them naming a
// face that really is non-seamless; the exact files are only checked. Library level: the walls
// are aligned only with SanitizeOptions::align_walls.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "io/hexex.h"
#include "seamless/seamless.h"
#include "seamless/synthetic.h"
#include "support/test_support.h"

namespace hexquant {
namespace {

// Small files with walls from the three families; femur_polycube has needle wall faces (two
// coordinates nearly constant) that the noise makes ambiguous, decided by their sheet neighbours.
const char* const kFiles[] = {
    "mc3d-samples/metamesh-guided-hexalab/"
    "2017_-_Explicit_Cylindrical_Maps_for_General_Tubular_Shapes_cylinder_grid_MC.hexex",
    "mc3d-samples/metamesh-guided-hexalab/"
    "2016_-_Polycube_simplification_for_coarse_layouts_of_surfaces_and_volumes_femur_polycube_"
    "out_MC.hexex",
    "mc3d-samples/singularity-constrained-fields/fanpart_MC.hexex",
    "mc3d-samples/hex-me/s02c_prism_MC.hexex",
};

// The dataset file as doubles with noise `a` (relative to the parametric bounding box), written
// as exact decimals of the doubles.
std::string write_noisy(const ParamMesh& exact, double a, const std::string& name) {
  const std::string path = test::temp_dir() + "/" + name + ".hexex";
  EXPECT_TRUE(write_hexex(path, to_hexex(test::perturb(exact, a, 99)), {.exact = false}).ok());
  return path;
}

nlohmann::json run_mc(const std::string& file, bool ran) {
  const auto r = test::run_cli({"mc", "--walls-from-input", file, "--json"});
  EXPECT_EQ(r.exit_code, 0) << file << ": " << r.err;
  if (r.exit_code != 0) return nlohmann::json::object();
  const auto j = r.json();
  const auto& s = j["sanitize"];
  EXPECT_EQ(s["ran"], ran) << file;
  EXPECT_EQ(s["skipped"], false) << file;
  EXPECT_TRUE(s["seconds"].get<double>() >= 0.0) << file;
  EXPECT_EQ(j["valid"], true) << file;
  EXPECT_EQ(j["validation_failure_count"], 0) << file;
  if (ran) {
    // The noise moved values by up to ~1.7e-9 of the bbox diagonal (sqrt(3) x 1e-9); the
    // sanitized map stays within a small multiple of that.
    EXPECT_GT(s["max_displacement_relative"].get<double>(), 0.0) << file;
    EXPECT_LE(s["max_displacement_relative"].get<double>(), 1e-7) << file;
  } else {
    EXPECT_EQ(s["max_displacement"].get<double>(), 0.0) << file;
  }
  return j;
}

TEST(AutoSanitizeDatasets, NoisyFilesGiveTheExactComplex) {
  HEXQUANT_REQUIRE_DATA();
  int n = 0;
  for (const char* rel : kFiles) {
    auto exact = load_param_mesh(test::data_path(rel));
    ASSERT_TRUE(exact.ok()) << exact.error().message;
    ASSERT_TRUE(exact->has_walls) << rel;
    const std::string noisy = write_noisy(*exact, 1e-9, "noisy" + std::to_string(n++));
    const auto je = run_mc(test::data_path(rel), false);
    const auto jn = run_mc(noisy, true);
    ASSERT_FALSE(je.empty() || jn.empty()) << rel;
    EXPECT_GT(je["blocks"].get<int>(), 0) << rel;
    for (const char* k :
         {"blocks", "patches", "arcs", "nodes", "singular_arcs", "singular_links",
          "boundary_regions", "node_kinds", "arc_kinds", "patch_kinds", "euler_characteristic"}) {
      EXPECT_EQ(jn[k], je[k]) << rel << ": " << k;
    }
  }
}

TEST(AutoSanitizeDatasets, NoSanitizeRejectsANonSeamlessFace) {
  HEXQUANT_REQUIRE_DATA();
  auto exact = load_param_mesh(test::data_path(kFiles[2]));
  ASSERT_TRUE(exact.ok()) << exact.error().message;
  const std::string noisy = write_noisy(*exact, 1e-9, "rejected");
  const auto r = test::run_cli({"mc", "--walls-from-input", noisy, "--no-sanitize", "--json"});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_EQ(r.json()["ok"], false);
  EXPECT_EQ(r.json()["error_code"], to_string(ErrorCode::InvalidInput));
  const std::string msg = r.json()["error"].get<std::string>();
  EXPECT_NE(msg.find("not exactly seamless"), std::string::npos) << msg;
  // The named face really has no exact Oct transition in the file as read.
  const std::string key = "first face ";
  const std::size_t at = msg.find(key);
  ASSERT_NE(at, std::string::npos) << msg;
  const int face = std::stoi(msg.substr(at + key.size()));
  auto back = load_param_mesh(noisy);
  ASSERT_TRUE(back.ok()) << back.error().message;
  const ParamAnalysis pa = analyze(*back);
  EXPECT_NE(std::find(pa.non_seamless_faces.begin(), pa.non_seamless_faces.end(), face),
            pa.non_seamless_faces.end())
      << face;
}

TEST(AutoSanitizeDatasets, WallsAreAlignedOnlyWhenAsked) {
  HEXQUANT_REQUIRE_DATA();
  auto exact = load_param_mesh(test::data_path(kFiles[2]));
  ASSERT_TRUE(exact.ok()) << exact.error().message;
  const ParamMesh noisy = test::perturb(*exact, 1e-9, 99);
  const TetMesh& m = noisy.mesh;
  int interior_walls = 0;
  for (int f = 0; f < m.n_faces(); ++f)
    interior_walls += noisy.wall_face[f] && !m.is_boundary_face(f);
  ASSERT_GT(interior_walls, 0);
  for (bool align : {false, true}) {
    ParamMesh pm = noisy;
    SanitizeOptions so;
    so.align_walls = align;
    // The snapping to the structure ties wall vertices to their planes on its own (as a
    // tolerance, not a requirement): off, so that only align_walls decides.
    so.structure_tolerance = 0;
    ParamAnalysis pa;
    auto s = ensure_truly_seamless(pm, so, &pa);
    ASSERT_TRUE(s.ok()) << s.error().message;
    EXPECT_TRUE(s->ran);
    EXPECT_TRUE(check_truly_seamless(pm, pa).ok());
    const SeamlessCheck with_walls = check_truly_seamless(pm, pa, true);
    EXPECT_EQ(with_walls.ok(), align) << with_walls.message();
    // Without alignment the unaligned faces are interior walls (boundary faces are aligned).
    for (int f : with_walls.unaligned_faces) {
      EXPECT_TRUE(pm.wall_face[f]) << f;
      EXPECT_FALSE(m.is_boundary_face(f)) << f;
    }
    if (!align) {
      EXPECT_GT(with_walls.unaligned_faces.size(), 0u);
    }
  }
  // The exact file passes the check with walls: its walls are aligned.
  EXPECT_TRUE(check_truly_seamless(*exact, analyze(*exact), true).ok());
}

// Flipped and degenerate input tets are never repaired: invalid input (exit 3) in every command,
// with the tets listed (minimal_invalid_charts: tet 0 inverted, tet 1 degenerate).
TEST(AutoSanitizeDatasets, FlippedInputIsInvalidInput) {
  HEXQUANT_REQUIRE_DATA();
  const std::string in = test::data_path("mc3d-tests/minimal_invalid_charts.hexex");
  const std::string out = test::temp_dir() + "/never_written.hexex";
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"mc", "--walls-from-input", in},
        std::vector<std::string>{"trace", in}, std::vector<std::string>{"igm", in, "--scale", "1"},
        std::vector<std::string>{"sanitize", in, "-o", out}}) {
    std::vector<std::string> a = args;
    a.push_back("--json");
    const auto r = test::run_cli(a);
    EXPECT_EQ(r.exit_code, 3) << args[0] << ": " << r.err;
    EXPECT_EQ(r.json()["error_code"], to_string(ErrorCode::InvalidInput)) << args[0];
    const std::string msg = r.json()["error"].get<std::string>();
    EXPECT_NE(msg.find("1 flipped and 1 degenerate tets"), std::string::npos) << msg;
    EXPECT_NE(msg.find("flipped: tet 0; degenerate: tet 1"), std::string::npos) << msg;
  }
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace hexquant
