// SPDX-License-Identifier: MIT
#include "io/files.h"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <filesystem>

namespace hexquant {
namespace {

// ---- Registry of this process's temporary files, readable from a signal handler. ----------
// Fixed storage (no allocation in the handler); a slot is marked used only after its path is
// complete, and cleared before it is reused.
constexpr int kSlots = 64;
constexpr std::size_t kSlotPath = 4096;
char g_slot_path[kSlots][kSlotPath];
volatile std::sig_atomic_t g_slot_used[kSlots];

int register_temp(const std::string& path) {
  if (path.size() >= kSlotPath) return -1;
  for (int i = 0; i < kSlots; ++i) {
    if (g_slot_used[i]) continue;
    std::memcpy(g_slot_path[i], path.c_str(), path.size() + 1);
    g_slot_used[i] = 1;
    return i;
  }
  return -1;  // more than kSlots pending outputs: still removed on error paths, not on signals
}

void unregister_temp(const std::string& path) {
  for (int i = 0; i < kSlots; ++i) {
    if (g_slot_used[i] && path == g_slot_path[i]) {
      g_slot_used[i] = 0;
      return;
    }
  }
}

bool registered(const std::string& path) {
  for (int i = 0; i < kSlots; ++i)
    if (g_slot_used[i] && path == g_slot_path[i]) return true;
  return false;
}

void remove_temp(const std::string& temp) {
  ::unlink(temp.c_str());
  unregister_temp(temp);
}

OutputTransaction* g_transaction = nullptr;

// FNV-1a: a stable short name for targets whose names are too long to repeat in the temp name.
std::uint64_t fnv1a(std::string_view s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

struct SplitPath {
  std::string dir;   // "" or ending in '/'
  std::string base;  // last component
};

SplitPath split_path(const std::string& p) {
  const std::size_t slash = p.rfind('/');
  if (slash == std::string::npos) return {"", p};
  return {p.substr(0, slash + 1), p.substr(slash + 1)};
}

// ".<prefix>.<hash>.hexquant-tmp-": what every temporary file of `base` starts with.
std::string temp_stem(const std::string& base) {
  char hash[17];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(fnv1a(base)));
  return "." + base.substr(0, 64) + "." + hash + ".hexquant-tmp-";
}

Error io_error(const std::string& path, const std::string& what, int err) {
  return make_error(ErrorCode::Io, path + ": " + what + ": " + os_reason(err));
}

const char* file_kind(mode_t m) {
  if (S_ISDIR(m)) return "a directory";
  if (S_ISFIFO(m)) return "a FIFO";
  if (S_ISCHR(m)) return "a character device";
  if (S_ISBLK(m)) return "a block device";
  if (S_ISSOCK(m)) return "a socket";
  return "not a regular file";
}

// Fails if `target` exists and cannot be replaced by a rename (a directory).
Result<bool> check_replaceable(const std::string& target) {
  struct stat st {};
  if (::stat(target.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
    return make_error(ErrorCode::Io, target + ": cannot write: it is a directory");
  return true;
}

Result<bool> rename_into_place(const std::string& temp, const std::string& target) {
  if (::rename(temp.c_str(), target.c_str()) != 0) {
    const int err = errno;
    remove_temp(temp);
    return io_error(target, "cannot rename the temporary file into place", err);
  }
  unregister_temp(temp);
  return true;
}

bool write_all(int fd, std::string_view content) {
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  return true;
}

// Writes `content` into a fresh temporary file next to `target`; returns its path.
Result<std::string> write_temp(const std::string& target, std::string_view content) {
  const SplitPath sp = split_path(target);
  if (sp.base.empty() || sp.base == "." || sp.base == "..")
    return make_error(ErrorCode::Io, target + ": cannot write: not a file name");
  if (auto ok = check_replaceable(target); !ok) return ok.error();
  remove_stale_temp_files(target);
  const std::string temp = temp_path_for(target, static_cast<long>(::getpid()));
  register_temp(temp);  // before it exists, so a signal right after the open still removes it
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) {
    const int err = errno;
    unregister_temp(temp);
    return io_error(target, "cannot create a temporary file in " + (sp.dir.empty() ? "." : sp.dir),
                    err);
  }
  const bool written = write_all(fd, content);
  const int write_err = errno;
  const bool closed = ::close(fd) == 0;
  const int close_err = errno;
  if (!written || !closed) {
    remove_temp(temp);
    return io_error(target, "cannot write", written ? close_err : write_err);
  }
  return temp;
}

}  // namespace

std::string os_reason(int err) {
  return std::strerror(err);
}

std::string temp_path_for(const std::string& target, long pid) {
  const SplitPath sp = split_path(target);
  return sp.dir + temp_stem(sp.base) + std::to_string(pid);
}

int remove_stale_temp_files(const std::string& target) {
  const SplitPath sp = split_path(target);
  const std::string stem = temp_stem(sp.base);
  DIR* d = ::opendir(sp.dir.empty() ? "." : sp.dir.c_str());
  if (!d) return 0;
  int removed = 0;
  const long self = static_cast<long>(::getpid());
  while (const dirent* e = ::readdir(d)) {
    const std::string_view name(e->d_name);
    if (name.size() <= stem.size() || name.substr(0, stem.size()) != stem) continue;
    const std::string_view digits = name.substr(stem.size());
    long pid = 0;
    bool numeric = digits.size() <= 10;
    for (char c : digits) {
      numeric = numeric && c >= '0' && c <= '9';
      if (numeric) pid = pid * 10 + (c - '0');
    }
    if (!numeric || pid <= 0) continue;
    const std::string path = sp.dir + std::string(name);
    // Our own pid: a leftover of an earlier process with the same pid unless we hold it now.
    const bool dead = pid == self ? !registered(path)
                                  : (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH);
    if (dead && ::unlink(path.c_str()) == 0) ++removed;
  }
  ::closedir(d);
  return removed;
}

void remove_temp_files_signal_safe() {
  for (int i = 0; i < kSlots; ++i) {
    if (g_slot_used[i]) ::unlink(g_slot_path[i]);
  }
}

Result<std::string> read_text_file(const std::string& path) {
  // O_NONBLOCK: opening a FIFO without a writer would otherwise wait forever.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return io_error(path, "cannot open", errno);
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int err = errno;
    ::close(fd);
    return io_error(path, "cannot read", err);
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    return make_error(ErrorCode::Io, path + ": cannot read: " + file_kind(st.st_mode) +
                                         " (only regular files are read)");
  }
  std::string text;
  text.resize(static_cast<std::size_t>(st.st_size));
  std::size_t have = 0;
  while (true) {
    if (have == text.size()) text.resize(text.size() + 65536);  // the file grew
    const ssize_t n = ::read(fd, text.data() + have, text.size() - have);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      return io_error(path, "cannot read", err);
    }
    if (n == 0) break;
    have += static_cast<std::size_t>(n);
  }
  ::close(fd);
  text.resize(have);
  return text;
}

Result<bool> write_file_atomic(const std::string& path, std::string_view content) {
  if (g_transaction) {
    for (const auto& s : g_transaction->staged_) {
      if (same_file(s.target, path))
        return make_error(ErrorCode::Usage, path + ": named as two outputs of one command");
    }
  }
  auto temp = write_temp(path, content);
  if (!temp) return temp.error();
  if (g_transaction) {
    g_transaction->staged_.push_back({path, *temp});
    return true;
  }
  return rename_into_place(*temp, path);
}

OutputTransaction::OutputTransaction() : previous_(g_transaction) {
  g_transaction = this;
}

OutputTransaction::~OutputTransaction() {
  abort();
  g_transaction = previous_;
}

void OutputTransaction::abort() {
  for (const Staged& s : staged_) remove_temp(s.temp);
  staged_.clear();
}

std::vector<std::string> OutputTransaction::targets() const {
  std::vector<std::string> out;
  for (const Staged& s : staged_) out.push_back(s.target);
  return out;
}

Result<bool> OutputTransaction::commit() {
  for (const Staged& s : staged_) {
    if (auto ok = check_replaceable(s.target); !ok) {
      abort();
      return ok.error();
    }
  }
  std::vector<Staged> staged = std::move(staged_);
  staged_.clear();
  for (std::size_t i = 0; i < staged.size(); ++i) {
    if (auto ok = rename_into_place(staged[i].temp, staged[i].target); !ok) {
      for (std::size_t k = i + 1; k < staged.size(); ++k) remove_temp(staged[k].temp);
      return ok.error();
    }
  }
  return true;
}

bool same_file(const std::string& a, const std::string& b) {
  struct stat sa {
  }, sb{};
  if (::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0)
    return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
  std::error_code ea, eb;
  const auto ca = std::filesystem::weakly_canonical(a, ea);
  const auto cb = std::filesystem::weakly_canonical(b, eb);
  if (ea || eb) return a == b;
  return ca == cb;
}

}  // namespace hexquant
