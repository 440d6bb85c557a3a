// SPDX-License-Identifier: MIT
#include "cli/complex_source.h"

#include <sys/resource.h>

namespace hexquant::cli {

Json counts_json(const ComplexCounts& c) {
  Json j = Json::object();
  j["blocks"] = c.blocks;
  j["patches"] = c.patches;
  j["arcs"] = c.arcs;
  j["nodes"] = c.nodes;
  j["toroidal_blocks"] = c.toroidal_blocks;
  j["self_adjacent_blocks"] = c.self_adjacent_blocks;
  return j;
}

void add_complex_options(CLI::App* cmd, ComplexCliOptions& o, bool walls_from_input,
                         bool write_walls) {
  if (walls_from_input) {
    cmd->add_flag("--walls-from-input", o.walls_from_input,
                  "Build the complex from the wall section stored in the file instead of tracing "
                  "(a file without walls is then an error); the tracing options are ignored");
  }
  cmd->add_flag("--no-reduce", o.no_reduce, "Keep every traced wall (no reduction)");
  cmd->add_flag("--keep-singular-walls,!--no-keep-singular-walls", o.keep_singular_walls,
                "During reduction keep walls that touch singular arcs or nodes (default on, as "
                "for quantization)");
  cmd->add_flag("--split-self-adjacent,!--no-split-self-adjacent", o.split_self_adjacent,
                "Split blocks that touch themselves by extra walls and keep the reduction from "
                "creating such blocks (default on, as for quantization)");
  if (write_walls) {
    cmd->add_option("--write-walls", o.write_walls,
                    "Write the (refined) mesh with its walls in the MC3D-samples format (exact "
                    "rationals, atomically), readable with --walls-from-input");
  }
}

ComplexSource complex_source(const ComplexCliOptions& o, const Logger& log) {
  ComplexSource s;
  s.walls_from_input = o.walls_from_input;
  s.reduce = !o.no_reduce;
  s.keep_singular_walls = o.keep_singular_walls;
  s.split_self_adjacent = o.split_self_adjacent;
  s.logger = log;
  return s;
}

Error no_walls_error(const std::string& file) {
  return Error{ErrorCode::InvalidInput,
               file +
                   ": the file has no wall section; --walls-from-input builds the complex from "
                   "the walls stored in the input (leave it out to trace them)",
               {}};
}

Result<bool> write_walls_file(const std::string& path, const ParamMesh& pm) {
  HexexWriteOptions wo;
  wo.exact = true;
  return write_hexex(path, to_hexex(pm), wo);
}

namespace {}  // namespace

void add_trace_json(Json& j, const TracedComplex& c) {
  const TraceStats& st = c.trace;
  j["traced"] = c.traced;
  j["tets_in"] = c.traced ? st.tets_in : c.mesh.mesh.n_tets();
  j["tets"] = c.mesh.mesh.n_tets();
  j["walls"] = c.mesh.n_walls();
  j["blocks_before_reduction"] = c.traced ? st.before_reduction.blocks : c.mc.n_blocks();
  Json splits = Json::object();
  splits["toroidal_found"] = st.toroidal_found;
  splits["self_adjacent_found"] = st.self_adjacent_found;
  splits["torus_splits"] = st.torus_splits;
  splits["self_adjacent_splits"] = st.self_adjacent_splits;
  j["splits"] = splits;
  if (!c.traced) return;
  Json t = Json::object();
  t["interior_walls"] = st.interior_walls;
  t["fronts"] = st.motorcycles;
  t["edge_splits"] = st.edge_splits;
  t["face_splits"] = st.face_splits;
  t["min_volume_ratio"] = st.min_volume_ratio;
  t["before_reduction"] = counts_json(st.before_reduction);
  t["after_reduction"] = counts_json(st.after_reduction);
  t["removed_patches"] = st.removed_patches;
  j["trace"] = t;
}

void add_trace_seconds(Json& stages, const TraceStats& st) {
  stages["trace_spawn"] = st.seconds_spawn;
  stages["trace_trace"] = st.seconds_trace;
  stages["trace_blocks"] = st.seconds_blocks;
  stages["trace_split"] = st.seconds_split;
  stages["trace_reduce"] = st.seconds_reduce;
  stages["trace_output"] = st.seconds_output;
}

double peak_memory_mb() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

}  // namespace hexquant::cli
