// SPDX-License-Identifier: MIT
// Progress and diagnostics. Library code reports through a Logger passed in its options, never to
// stdout (stdout belongs to the CLI's report). The default logger is silent.
#pragma once

#include <chrono>
#include <functional>
#include <string>

namespace hexquant {

enum class LogLevel { Quiet = 0, Info = 1, Verbose = 2 };

class Logger {
 public:
  using Sink = std::function<void(LogLevel, const std::string&)>;
  Logger() = default;
  explicit Logger(Sink sink, LogLevel level = LogLevel::Info) : sink_(std::move(sink)), level_(level) {}
  /// A logger writing "[hexquant] message" lines to stderr.
  static Logger stderr_logger(LogLevel level);

  void info(const std::string& msg) const { emit(LogLevel::Info, msg); }
  void verbose(const std::string& msg) const { emit(LogLevel::Verbose, msg); }
  bool enabled(LogLevel l) const { return sink_ && l <= level_; }

 private:
  void emit(LogLevel l, const std::string& msg) const {
    if (enabled(l)) sink_(l, msg);
  }
  Sink sink_;
  LogLevel level_ = LogLevel::Quiet;
};

/// Wall-clock stopwatch in seconds.
class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  void reset() { start_ = std::chrono::steady_clock::now(); }

 private:
  std::chrono::steady_clock::time_point start_;
};

}  // namespace hexquant
