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

namespace hexquant {
struct ParamMesh;
struct ParamAnalysis;
}  // namespace hexquant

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

/// Adds --no-sanitize (skip the automatic sanitization of sanitize_input) to a command.
void add_no_sanitize(CLI::App* cmd, bool& no_sanitize);

/// The automatic sanitization of every command that needs an exactly seamless map: runs
/// ensure_truly_seamless (seamless/seamless.h; an exact check only, when the map already passes)
/// on `pm` unless `no_sanitize`, prints its line() via the logger and stores the report object
/// {ran, skipped, max_displacement, max_displacement_relative, seconds} in `report`. The wall
/// faces of a file with walls are checked and aligned too (SanitizeOptions::align_walls), so
/// every command sanitizes a file the same way and the walls can build the motorcycle complex.
/// Returns kOk, or the exit code after reporting the error (4 with the named reason if
/// sanitization fails, 3 for flipped/degenerate input tets). `analysis` (optional) receives
/// analyze() of the final map unless `no_sanitize`.
int sanitize_input(ParamMesh& pm, bool no_sanitize, const CommonOptions& o, Json& report,
                   ParamAnalysis* analysis = nullptr);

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
void register_mesh(CLI::App& app, Commands& commands);
void register_requantize(CLI::App& app, Commands& commands);
void register_render(CLI::App& app, Commands& commands);
void register_optimize(CLI::App& app, Commands& commands);

}  // namespace hexquant::cli
