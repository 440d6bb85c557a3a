// SPDX-License-Identifier: MIT
// io/files.h: regular-file reading (FIFOs and directories refused, never blocking), atomic
// writes with recognisable temporary files (stale ones of dead processes removed, names short
// enough for 255-character targets), transactions committing all outputs together, and the OS
// reason in every I/O error.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "io/files.h"
#include "io/hexex.h"
#include "support/test_support.h"

namespace hexquant {
namespace {
namespace fs = std::filesystem;

std::string slurp(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

std::vector<std::string> names_in(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

// A pid that is certainly not running: a child that has exited and been reaped.
long dead_pid() {
  const pid_t pid = ::fork();
  if (pid == 0) ::_exit(0);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return pid;
}

TEST(Files, ReadRefusesMissingFilesDirectoriesAndFifosWithTheReason) {
  const std::string dir = test::temp_dir();
  auto missing = read_text_file(dir + "/nope.hexex");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().code, ErrorCode::Io);
  EXPECT_NE(missing.error().message.find("No such file or directory"), std::string::npos)
      << missing.error().message;

  auto directory = read_text_file(dir);
  ASSERT_FALSE(directory.ok());
  EXPECT_EQ(directory.error().code, ErrorCode::Io);
  EXPECT_NE(directory.error().message.find("a directory"), std::string::npos);

  // A FIFO without a writer: open() would block forever without O_NONBLOCK.
  const std::string fifo = dir + "/pipe.hexex";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  auto f = read_hexex(fifo);
  ASSERT_FALSE(f.ok());
  EXPECT_EQ(f.error().code, ErrorCode::Io);
  EXPECT_NE(f.error().message.find("a FIFO"), std::string::npos) << f.error().message;
}

TEST(Files, AtomicWriteLeavesNoTemporaryFile) {
  const std::string dir = test::temp_dir();
  ASSERT_TRUE(write_file_atomic(dir + "/a.txt", "hello").ok());
  EXPECT_EQ(slurp(dir + "/a.txt"), "hello");
  ASSERT_TRUE(write_file_atomic(dir + "/a.txt", "again").ok());
  EXPECT_EQ(slurp(dir + "/a.txt"), "again");
  EXPECT_EQ(names_in(dir), std::vector<std::string>{"a.txt"});
}

TEST(Files, WriteErrorsNameTheOsReason) {
  const std::string dir = test::temp_dir();
  auto no_dir = write_file_atomic(dir + "/missing/out.hexex", "x");
  ASSERT_FALSE(no_dir.ok());
  EXPECT_EQ(no_dir.error().code, ErrorCode::Io);
  EXPECT_NE(no_dir.error().message.find("No such file or directory"), std::string::npos)
      << no_dir.error().message;
  fs::create_directories(dir + "/sub");
  auto is_dir = write_file_atomic(dir + "/sub", "x");
  ASSERT_FALSE(is_dir.ok());
  EXPECT_NE(is_dir.error().message.find("directory"), std::string::npos);
  EXPECT_TRUE(fs::is_directory(dir + "/sub"));
  EXPECT_EQ(names_in(dir), std::vector<std::string>{"sub"});
}

TEST(Files, TemporaryNamesFitEveryLegalTargetName) {
  const std::string dir = test::temp_dir();
  const std::string name(255, 'x');  // NAME_MAX
  const std::string temp = temp_path_for(dir + "/" + name, 4194304);
  EXPECT_LE(fs::path(temp).filename().string().size(), 255u);
  EXPECT_EQ(fs::path(temp).parent_path(), fs::path(dir));
  EXPECT_NE(temp.find("hexquant-tmp-4194304"), std::string::npos);
  // Different long names that share a prefix get different temporary names.
  EXPECT_NE(temp_path_for(dir + "/" + name, 1), temp_path_for(dir + "/" + name + "y", 1));
  ASSERT_TRUE(write_file_atomic(dir + "/" + name, "long").ok());
  EXPECT_EQ(slurp(dir + "/" + name), "long");
  EXPECT_EQ(names_in(dir).size(), 1u);
}

TEST(Files, StaleTemporaryFilesOfDeadProcessesAreRemovedByTheNextWrite) {
  const std::string dir = test::temp_dir();
  const std::string target = dir + "/out.mesh";
  const std::string stale = temp_path_for(target, dead_pid());
  const std::string alive = temp_path_for(target, static_cast<long>(::getppid()));
  const std::string other = temp_path_for(dir + "/other.mesh", dead_pid());
  for (const auto& p : {stale, alive, other}) std::ofstream(p) << "partial";
  ASSERT_TRUE(write_file_atomic(target, "complete").ok());
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(alive));  // its process may still be writing
  EXPECT_TRUE(fs::exists(other));  // another target's
  EXPECT_EQ(slurp(target), "complete");
}

TEST(Files, TransactionCommitsAllOutputsTogetherOrNone) {
  const std::string dir = test::temp_dir();
  {
    OutputTransaction tx;
    ASSERT_TRUE(write_file_atomic(dir + "/a", "A").ok());
    ASSERT_TRUE(write_file_atomic(dir + "/b", "B").ok());
    EXPECT_FALSE(fs::exists(dir + "/a"));  // staged only
    EXPECT_EQ(names_in(dir).size(), 2u);   // the two temporary files
    // Not committed: a failing command writes nothing.
  }
  EXPECT_TRUE(names_in(dir).empty());
  {
    OutputTransaction tx;
    ASSERT_TRUE(write_file_atomic(dir + "/a", "A").ok());
    ASSERT_TRUE(write_file_atomic(dir + "/b", "B").ok());
    auto twice = write_file_atomic(dir + "/./a", "again");
    ASSERT_FALSE(twice.ok());
    EXPECT_EQ(twice.error().code, ErrorCode::Usage);
    ASSERT_TRUE(tx.commit().ok());
  }
  EXPECT_EQ(names_in(dir), (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(slurp(dir + "/a"), "A");
  EXPECT_EQ(slurp(dir + "/b"), "B");
}

TEST(Files, TransactionChecksEveryTargetBeforeRenamingAny) {
  const std::string dir = test::temp_dir();
  OutputTransaction tx;
  ASSERT_TRUE(write_file_atomic(dir + "/a", "A").ok());
  ASSERT_TRUE(write_file_atomic(dir + "/b", "B").ok());
  fs::create_directories(dir + "/b");  // b cannot be replaced any more
  auto c = tx.commit();
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.error().code, ErrorCode::Io);
  EXPECT_EQ(names_in(dir), std::vector<std::string>{"b"});  // a not written, temps removed
}

TEST(Files, SignalCleanupRemovesPendingTemporaryFiles) {
  const std::string dir = test::temp_dir();
  OutputTransaction tx;
  ASSERT_TRUE(write_file_atomic(dir + "/a", "A").ok());
  ASSERT_EQ(names_in(dir).size(), 1u);
  remove_temp_files_signal_safe();  // what the CLI's SIGINT/SIGTERM handler calls
  EXPECT_TRUE(names_in(dir).empty());
}

TEST(Files, SameFile) {
  const std::string dir = test::temp_dir();
  std::ofstream(dir + "/x") << "x";
  EXPECT_TRUE(same_file(dir + "/x", dir + "/./x"));
  EXPECT_TRUE(same_file(dir + "/missing", dir + "/sub/../missing"));
  fs::create_symlink(dir + "/x", dir + "/link");
  EXPECT_TRUE(same_file(dir + "/x", dir + "/link"));
  EXPECT_FALSE(same_file(dir + "/x", dir + "/y"));
}

}  // namespace
}  // namespace hexquant
