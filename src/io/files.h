// SPDX-License-Identifier: MIT
// Reading and writing whole files safely: inputs must be regular files (a FIFO or a device could
// block or never end), every failure names the OS reason (strerror), and outputs appear
// atomically (temporary file next to the target + rename) -- all outputs of one command together
// when they are written inside an OutputTransaction.
//
// Temporary files are named ".<name prefix>.<hash of the name>.hexquant-tmp-<pid>" in the
// target's directory (at most ~110 characters, so every legal target name works). They are
// removed on every error path, by remove_temp_files_signal_safe() from a signal handler, and --
// when a process was killed -- by the next write to the same target once that pid is gone.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"

namespace hexquant {

/// Reads the whole file. ErrorCode::Io ("path: cannot open: No such file or directory",
/// "path: not a regular file (a FIFO)", ...) if it cannot be read; never blocks on a FIFO.
Result<std::string> read_text_file(const std::string& path);

/// Writes `content` to `path` through a temporary file in the same directory and a rename: the
/// target is either unchanged or complete. Inside an OutputTransaction the rename waits for
/// commit(). Errors are ErrorCode::Io with the OS reason.
Result<bool> write_file_atomic(const std::string& path, std::string_view content);

/// All outputs of one command, committed together. While a transaction is open (at most one per
/// process), write_file_atomic writes the temporary files only; commit() renames them all into
/// place (after checking that every target can be replaced); a transaction destroyed without
/// commit() removes its temporary files, so a failing command writes nothing.
class OutputTransaction {
 public:
  OutputTransaction();
  ~OutputTransaction();
  OutputTransaction(const OutputTransaction&) = delete;
  OutputTransaction& operator=(const OutputTransaction&) = delete;

  /// Renames every staged file into place. On error nothing more is renamed and the remaining
  /// temporary files are removed (targets renamed before the failure stay written; the targets
  /// are checked first, so only an OS failure between the renames can cause that).
  Result<bool> commit();
  /// Removes the staged temporary files (also done by the destructor).
  void abort();
  /// Targets staged so far.
  std::vector<std::string> targets() const;

  struct Staged {
    std::string target, temp;
  };

 private:
  friend Result<bool> write_file_atomic(const std::string& path, std::string_view content);
  std::vector<Staged> staged_;
  OutputTransaction* previous_ = nullptr;
};

/// The temporary file name used for `target` by process `pid` (same directory).
std::string temp_path_for(const std::string& target, long pid);

/// Removes the temporary files of `target` left by processes that no longer exist. Returns the
/// number removed. Called by write_file_atomic before it creates its own.
int remove_stale_temp_files(const std::string& target);

/// Unlinks every temporary file this process currently has. Async-signal-safe: for SIGINT /
/// SIGTERM handlers (and a fatal out-of-memory exit).
void remove_temp_files_signal_safe();

/// True if the two paths name the same existing file (same device and inode), or are the same
/// path lexically after normalisation.
bool same_file(const std::string& a, const std::string& b);

/// "reason" text of errno, e.g. "No such file or directory".
std::string os_reason(int err);

}  // namespace hexquant
