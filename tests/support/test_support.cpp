// SPDX-License-Identifier: MIT
#include "support/test_support.h"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace hexquant::test {
namespace fs = std::filesystem;

std::string data_path(const std::string& relative) {
  return std::string(HEXQUANT_DATA_DIR) + "/" + relative;
}

bool have_data() { return fs::is_directory(HEXQUANT_DATA_DIR); }

std::vector<std::string> sample_files() {
  std::vector<std::string> out;
  const fs::path root = fs::path(HEXQUANT_DATA_DIR) / "mc3d-samples";
  if (!fs::is_directory(root)) return out;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (e.path().extension() == ".hexex")
      out.push_back(fs::relative(e.path(), HEXQUANT_DATA_DIR).string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string fixture_path(const std::string& relative) {
  return std::string(HEXQUANT_TEST_DATA_DIR) + "/" + relative;
}

namespace {
struct TempRoot {
  fs::path path;
  TempRoot() {
    path = fs::temp_directory_path() / ("hexquant-test-" + std::to_string(::getpid()));
    fs::create_directories(path);
  }
  ~TempRoot() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};
std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'') q += "'\\''";
    else q += c;
  }
  return q + "'";
}
std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace

std::string temp_dir() {
  static TempRoot root;
  static int counter = 0;
  const fs::path p = root.path / ("d" + std::to_string(counter++));
  fs::create_directories(p);
  return p.string();
}

nlohmann::json CliResult::json() const { return nlohmann::json::parse(out); }

CliResult run_cli(const std::vector<std::string>& args) {
  const std::string dir = temp_dir();
  std::string cmd = shell_quote(HEXQUANT_CLI);
  for (const auto& a : args) cmd += " " + shell_quote(a);
  cmd += " >" + shell_quote(dir + "/out") + " 2>" + shell_quote(dir + "/err");
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = slurp(dir + "/out");
  r.err = slurp(dir + "/err");
  return r;
}

}  // namespace hexquant::test
