// SPDX-License-Identifier: MIT
#include "core/log.h"

#include <cstdio>

namespace hexquant {

Logger Logger::stderr_logger(LogLevel level) {
  return Logger(
      [](LogLevel, const std::string& msg) {
        std::fprintf(stderr, "[hexquant] %s\n", msg.c_str());
        std::fflush(stderr);
      },
      level);
}

}  // namespace hexquant
