// SPDX-License-Identifier: MIT
// Unknowns and exact linear constraints of the integer-grid map on the cut mesh (reparam.md
// §2, §4, encoding (b)): transitions, boundary / feature / singular alignment, and either the
// quantization path constraints (13) with the root pin, or nothing more (rounding baseline).
// Internal to the igm stage.
#pragma once

#include <string>
#include <vector>

#include "core/error.h"
#include "core/log.h"
#include "igm/cut_mesh.h"
#include "igm/elimination.h"
#include "quantize/path_constraint.h"

namespace hexquant::igm {

enum class Mode { Quantized, Rounding };

struct IgmSystem {
  CutMesh cut;
  Mode mode = Mode::Quantized;
  double scale = 1;
  int n_region_vars = 0, n_vars = 0;
  Eliminator elim;
  /// Integer unknowns of Def. 3 (reparam.md §7.1): piece translations, boundary / feature plane
  /// coordinates, the two coordinates across singular and feature edges, feature vertices.
  std::vector<char> integer_var;
  std::vector<int> z_of_var;  // index into z for free variables, -1 for eliminated ones
  std::vector<int> var_of_z;
  /// The scaled input map in the working charts (a feasible point of all constraints except
  /// integrality and the path constraints).
  std::vector<double> reference;
  int rows = 0, redundant_rows = 0;
  double max_path_residual = 0;

  int region_var(int r, int k) const { return 3 * r + k; }
  int piece_var(int p, int k) const { return n_region_vars + 3 * p + k; }
  bool is_piece_var(int v) const { return v >= n_region_vars; }
  int n_free() const { return static_cast<int>(var_of_z.size()); }
  /// Human-readable name of a variable (for messages).
  std::string describe(const ParamMesh& pm, int var) const;
};

/// Validates the input (exactly seamless, positively oriented, aligned) and builds the system.
/// In Quantized mode `constraints` must be non-null; every integer unknown must then be fixed to
/// an integer (§4.6), else StageFailed naming the first free or fractional one.
Result<IgmSystem> build_system(const ParamMesh& pm, const ParamAnalysis& pa, Mode mode,
                               const PathConstraintSet* constraints, double scale,
                               const Logger& log);

}  // namespace hexquant::igm
