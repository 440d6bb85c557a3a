// SPDX-License-Identifier: MIT
// Internal to src/mc: state of the independent validator (validate*.cpp). It shares no code with
// the builder: block charts, normals and boundaries are recomputed from the ParamMesh.
#pragma once

#include <string>
#include <vector>

#include "mc/mc.h"

namespace hexquant::mc_validate {

struct Checker {
  const MotorcycleComplex& mc;
  const ParamMesh& pm;
  const ParamAnalysis& pa;
  const McValidateOptions& options;
  McValidation& out;

  std::vector<char> bb;              // per face: wall or boundary
  std::vector<int> edge_bb;          // per edge: number of wall or boundary faces
  std::vector<Transition> to_block;  // recomputed per tet
  std::vector<Vec3Q> chart;          // recomputed block chart, 4 per tet
  std::vector<char> chart_ok;        // per block: its chart could be recomputed

  const TetMesh& mesh() const { return pm.mesh; }
  void fail(const std::string& msg) {
    if (out.n_failures++ < options.max_messages) out.failures.push_back(msg);
  }
  const Vec3Q& at(int t, int v) const { return chart[4 * t + mesh().local_vertex(t, v)]; }
};

std::string name_block(const MotorcycleComplex& mc, int b);
std::string name_patch(const MotorcycleComplex& mc, int p);
std::string name_arc(const MotorcycleComplex& mc, const TetMesh& m, int a);
std::string name_node(const MotorcycleComplex& mc, int n);
std::string text(const Vec3Q& x);
/// b - a is a non-zero multiple of one axis: that Dir, else kNoDir.
Dir axis_dir(const Vec3Q& a, const Vec3Q& b);

bool check_ids(Checker& c);      // every id in range (else nothing else is checked)
void check_blocks(Checker& c);   // partition, charts, holonomy, cuboids, regular interior
void check_patches(Checker& c);  // coverage, planes, transitions, rectangles, eq. (7)
void check_arcs(Checker& c);     // chains, straightness, lengths, flags, wedges, singular cover
void check_blocks_incidence(Checker& c);     // sides, edges, corners
void check_nodes_links_regions(Checker& c);  // degrees, sectors, Def. 5, Def. 6, Euler

}  // namespace hexquant::mc_validate
