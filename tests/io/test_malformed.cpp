// SPDX-License-Identifier: MIT
// The malformed-input corpus (tests/data/malformed/expected.txt): every file is rejected with its
// specific "file:line: message", by the library and by the CLI (exit code 2, nothing on stdout).
#include <gtest/gtest.h>

#include <fstream>

#include "param/param.h"
#include "support/test_support.h"

namespace hexquant {
namespace {

struct Case {
  std::string file;
  int line;
  std::string message;
  int exit_code = 2;  // 2 malformed, 3 invalid (well-formed, but names no mesh entity)
};

std::vector<Case> corpus() {
  std::vector<Case> out;
  std::ifstream in(test::fixture_path("malformed/expected.txt"));
  std::string row;
  while (std::getline(in, row)) {
    if (row.empty() || row[0] == '#') continue;
    const auto a = row.find('|'), b = row.find('|', a + 1), c = row.find('|', b + 1);
    Case k{row.substr(0, a), std::stoi(row.substr(a + 1, b - a - 1)),
           row.substr(b + 1, c == std::string::npos ? std::string::npos : c - b - 1)};
    if (c != std::string::npos) k.exit_code = std::stoi(row.substr(c + 1));
    out.push_back(k);
  }
  return out;
}

TEST(Malformed, CorpusIsComplete) { EXPECT_GE(corpus().size(), 40u); }

TEST(Malformed, EveryFileGivesItsMessage) {
  for (const Case& c : corpus()) {
    const std::string path = test::fixture_path("malformed/" + c.file);
    const auto pm = load_param_mesh(path);
    ASSERT_FALSE(pm.ok()) << c.file << " was accepted";
    EXPECT_EQ(pm.error().code,
              c.exit_code == 3 ? ErrorCode::InvalidInput : ErrorCode::MalformedInput)
        << c.file;
    const std::string expect_prefix = path + ":" + std::to_string(c.line) + ": ";
    EXPECT_EQ(pm.error().message.rfind(expect_prefix, 0), 0u)
        << c.file << ": " << pm.error().message;
    EXPECT_NE(pm.error().message.find(c.message), std::string::npos)
        << c.file << ": " << pm.error().message;
  }
}

TEST(Malformed, CliExitsWithCodeTwoAndOneLine) {
  for (const Case& c : corpus()) {
    const std::string path = test::fixture_path("malformed/" + c.file);
    const auto r = test::run_cli({"info", path});
    EXPECT_EQ(r.exit_code, c.exit_code) << c.file;
    EXPECT_TRUE(r.out.empty()) << c.file;
    EXPECT_NE(r.err.find(path + ":" + std::to_string(c.line) + ": " ), std::string::npos)
        << c.file << ": " << r.err;
    const auto j = test::run_cli({"info", path, "--json"});
    EXPECT_EQ(j.exit_code, c.exit_code) << c.file;
    EXPECT_FALSE(j.json()["ok"].get<bool>()) << c.file;  // valid JSON, also for bytes >= 0x80
  }
}

TEST(Malformed, ReferenceBrokenFiles) {
  HEXQUANT_REQUIRE_DATA();
  const std::pair<const char*, const char*> cases[] = {
      {"minimal_missing_vertices.hexex", ":9: vertex 8 of 8: expected 3 coordinates, found 1"},
      {"minimal_missing_tets.hexex", ":15: expected tet 5 of 5, found end of file"},
      {"minimal_missing_uvw.hexex",
       ":13: tet 3 of 5: expected 4 vertex indices and 12 parameters, found 13"},
  };
  for (const auto& [file, message] : cases) {
    const auto pm = load_param_mesh(test::data_path(std::string("mc3d-tests/") + file));
    ASSERT_FALSE(pm.ok()) << file;
    EXPECT_EQ(pm.error().code, ErrorCode::MalformedInput);
    EXPECT_NE(pm.error().message.find(message), std::string::npos) << pm.error().message;
  }
  EXPECT_EQ(load_param_mesh(test::data_path("mc3d-tests/does_not_exist.hexex")).error().code,
            ErrorCode::Io);
}

}  // namespace
}  // namespace hexquant
