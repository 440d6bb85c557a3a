// SPDX-License-Identifier: MIT
#include "cli/common.h"

#include <cstdio>
#include <iostream>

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

void print_json(const Json& j) {
  std::cout << j.dump() << std::endl;
}

}  // namespace hexquant::cli
