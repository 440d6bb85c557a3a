// SPDX-License-Identifier: MIT
// Shared helpers of the CLI commands (internal to src/cli).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "cli/cli.h"
#include "core/error.h"
#include "core/log.h"

namespace hexquant::cli {

using Json = nlohmann::ordered_json;

/// Options every command has.
struct CommonOptions {
  bool json = false;
  bool quiet = false;
  bool verbose = false;
  Logger logger() const {
    return Logger::stderr_logger(quiet ? LogLevel::Quiet
                                       : (verbose ? LogLevel::Verbose : LogLevel::Info));
  }
};

void add_common(CLI::App* cmd, CommonOptions& o);

/// Maps a library error to the command's exit code and prints it to stderr ("error: ...").
/// With --json also prints {"ok": false, "error": ..., "error_code": ...} on stdout.
int report_error(const Error& e, const CommonOptions& o, Json extra = Json::object());
int exit_code_for(ErrorCode code);

/// Prints the JSON report (one object, one line) to stdout.
void print_json(const Json& j);

/// A subcommand and the function that runs it once it was selected.
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};
using Commands = std::vector<Command>;

void register_info(CLI::App& app, Commands& commands);
void register_generate(CLI::App& app, Commands& commands);
void register_refine(CLI::App& app, Commands& commands);
void register_mc(CLI::App& app, Commands& commands);
void register_extract(CLI::App& app, Commands& commands);
void register_sanitize(CLI::App& app, Commands& commands);
void register_trace(CLI::App& app, Commands& commands);
void register_quantize(CLI::App& app, Commands& commands);
void register_igm(CLI::App& app, Commands& commands);

}  // namespace hexquant::cli
