// SPDX-License-Identifier: MIT
// Test helpers: locating the shared datasets, running the CLI, temporary files.
#pragma once

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace hexquant::test {

/// Path of a file under ../shared/data (the real datasets).
std::string data_path(const std::string& relative);
/// True if ../shared/data exists; tests that need it call HEXQUANT_REQUIRE_DATA() first.
bool have_data();
/// All .hexex files of ../shared/data/mc3d-samples (relative paths, sorted).
std::vector<std::string> sample_files();
/// Path of a file under tests/data (small committed fixtures).
std::string fixture_path(const std::string& relative);

/// A fresh directory under the build tree, removed at exit of the test binary.
std::string temp_dir();

struct CliResult {
  int exit_code = -1;
  std::string out, err;
  nlohmann::json json() const;  // parses `out` (one JSON object)
};
/// Runs the hexquant executable with the given arguments (shell-quoted internally).
CliResult run_cli(const std::vector<std::string>& args);

}  // namespace hexquant::test

#define HEXQUANT_REQUIRE_DATA()                                                         \
  do {                                                                                  \
    if (!::hexquant::test::have_data())                                                 \
      GTEST_SKIP() << "../shared/data is absent: dataset tests skipped";               \
  } while (0)
