// SPDX-License-Identifier: MIT
#include "cli/common.h"

#include <cstdio>
#include <iostream>

#include "seamless/seamless.h"

namespace hexquant::cli {

void add_common(CLI::App* cmd, CommonOptions& o) {
  cmd->add_flag("--json", o.json,
                "Print the report as one JSON object on stdout (progress and diagnostics go to "
                "stderr)");
  cmd->add_flag("-q,--quiet", o.quiet, "No progress lines on stderr");
  cmd->add_flag("-v,--verbose", o.verbose, "More detail on stderr");
}

int exit_code_for(ErrorCode code) {
  switch (code) {
    case ErrorCode::Io: return kIoError;
    case ErrorCode::MalformedInput: return kMalformedInput;
    case ErrorCode::InvalidInput: return kInvalidInput;
    case ErrorCode::SanitizeFailed: return kSanitizeFailed;
    case ErrorCode::StageFailed: return kStageFailed;
    case ErrorCode::CheckFailed: return kCheckFailed;
    case ErrorCode::Usage: return kUsage;
  }
  return kStageFailed;
}

int report_error(const Error& e, const CommonOptions& o, Json extra) {
  std::fprintf(stderr, "error: %s\n", e.message.c_str());
  if (o.json) {
    Json j = Json::object();
    j["ok"] = false;
    j["error"] = e.message;
    j["error_code"] = to_string(e.code);
    for (auto& [k, v] : extra.items()) j[k] = v;
    print_json(j);
  }
  return exit_code_for(e.code);
}

void add_no_sanitize(CLI::App* cmd, bool& no_sanitize) {
  cmd->add_flag("--no-sanitize", no_sanitize,
                "Do not sanitize the input automatically (by default a map that is not truly "
                "seamless, or whose wall faces are not axis-aligned, is first made exactly "
                "seamless with aligned walls, see `hexquant sanitize`); a map that is not exactly "
                "seamless then fails with the error of the stage (exit code 3)");
}

int sanitize_input(ParamMesh& pm, bool no_sanitize, const CommonOptions& o, Json& report,
                   ParamAnalysis* analysis) {
  const Logger log = o.logger();
  report = Json::object();
  report["ran"] = false;
  report["skipped"] = no_sanitize;
  if (no_sanitize) {
    report["max_displacement"] = 0.0;
    report["max_displacement_relative"] = 0.0;
    report["seconds"] = 0.0;
    log.info("sanitize: skipped (--no-sanitize)");
    return kOk;
  }
  SanitizeOptions so;
  so.align_walls = pm.has_walls;
  so.logger = log;
  auto s = ensure_truly_seamless(pm, so, analysis);
  if (!s) {
    Error e = s.error();
    e.message = pm.source + ": " + e.message;
    if (e.code == ErrorCode::SanitizeFailed)
      e.message += " (the input must be nearly seamless; see `hexquant sanitize --help`)";
    return report_error(e, o);
  }
  report["ran"] = s->ran;
  report["max_displacement"] = s->max_displacement;
  report["max_displacement_relative"] = s->max_displacement_relative;
  report["seconds"] = s->seconds;
  log.info(s->line());
  return kOk;
}

void print_json(const Json& j) {
  std::cout << j.dump() << std::endl;
}

}  // namespace hexquant::cli
