// SPDX-License-Identifier: MIT
#include "cli/blockwise_report.h"

namespace hexquant::cli {

Json blockwise_json(const BlockwiseReport& r) {
  Json j = Json::object();
  j["zero_arcs"] = r.plan.zero_arcs;
  j["zero_patches"] = r.plan.zero_patches;
  j["zero_blocks"] = r.plan.zero_blocks;
  j["plane_classes"] = r.plan.sheets;
  j["pinned_classes"] = r.plan.pinned_sheets;
  j["moved_classes"] = r.plan.moved_sheets;
  j["epsilon_denominator"] = r.plan.denominator;
  j["cone_cells"] = r.cone_cells;
  j["tets_in"] = r.tets_in;
  j["tets"] = r.tets;
  j["tets_added"] = r.tets - r.tets_in;
  j["clipped_tets"] = r.clipped_tets;
  j["exact_vertices"] = r.exact_vertices;
  j["seconds"] = r.seconds;
  Json st = Json::object();
  for (const StageTime& s : r.stages) st[s.name] = s.seconds;
  j["stage_seconds"] = st;
  return j;
}

IgmMethod parse_igm_method(const std::string& s) {
  return s == "global" ? IgmMethod::Global : (s == "blockwise" ? IgmMethod::Blockwise : IgmMethod::Auto);
}

void add_igm_method_json(const PipelineResult& r, Json& j) {
  j["method"] = r.igm_method;
  j["global_verdict"] = r.global_verdict.empty() ? Json(nullptr) : Json(r.global_verdict);
  j["blockwise"] = r.blockwise ? blockwise_json(*r.blockwise) : Json(nullptr);
}

}  // namespace hexquant::cli
