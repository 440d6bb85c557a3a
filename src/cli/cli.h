// SPDX-License-Identifier: MIT
// The command-line interface: a thin layer that parses options into the stages' option structs,
// calls the library, and prints a report (a table, or one JSON object on stdout with --json).
#pragma once

namespace hexquant::cli {

/// Exit codes shared by all commands.
enum ExitCode : int {
  kOk = 0,
  kCheckFailed = 1,     // the command ran, but its result or input failed a check
  kMalformedInput = 2,  // syntax errors in an input file (file:line: reason)
  kInvalidInput = 3,    // semantically invalid input (non-manifold, non-seamless, inverted, ...)
  kSanitizeFailed = 4,  // the map could not be made exactly seamless
  kStageFailed = 5,     // a stage could not produce a result
  kIoError = 6,         // cannot read or write a file
  kUsage = 64,          // bad command-line arguments
};

int run(int argc, char** argv);

}  // namespace hexquant::cli
