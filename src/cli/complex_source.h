// SPDX-License-Identifier: MIT
// Shared by `hexquant mc`, `trace` and `quantize`: the options that say where the motorcycle
// complex comes from (traced by default, or the input's walls) and the report of the trace.
#pragma once

#include <string>

#include "cli/common.h"
#include "trace/trace.h"

namespace hexquant::cli {

struct ComplexCliOptions {
  bool walls_from_input = false;
  bool no_reduce = false;
  bool keep_singular_walls = true;  // defaults of ComplexSource (QGP3D's, mc.md §8.1)
  bool split_self_adjacent = true;
  std::string write_walls;
};

/// Adds --no-reduce, --[no-]keep-singular-walls, --[no-]split-self-adjacent, and optionally
/// --walls-from-input and --write-walls.
void add_complex_options(CLI::App* cmd, ComplexCliOptions& o, bool walls_from_input,
                         bool write_walls);

ComplexSource complex_source(const ComplexCliOptions& o, const Logger& log);

/// The error `hexquant mc/quantize --walls-from-input` gives for a file without walls.
Error no_walls_error(const std::string& file);

/// Writes the mesh with its walls in the MC3D-samples format (exact rationals), atomically.
Result<bool> write_walls_file(const std::string& path, const ParamMesh& pm);

/// Trace counts (zeros and the mesh's own counts if not traced) merged into `j`: traced, tets_in,
/// tets, walls, blocks_before_reduction, splits, trace {...}.
void add_trace_json(Json& j, const TracedComplex& c);
/// Per-stage trace seconds ("trace_spawn", ...) merged into `stages`.
void add_trace_seconds(Json& stages, const TraceStats& st);

/// Block / patch / arc / node counts of a wall configuration as JSON.
Json counts_json(const ComplexCounts& c);

/// Peak resident set of this process in MB.
double peak_memory_mb();

}  // namespace hexquant::cli
