// SPDX-License-Identifier: MIT
#include "core/error.h"

namespace hexquant {

const char* to_string(ErrorCode code) {
  switch (code) {
    case ErrorCode::Io: return "io";
    case ErrorCode::MalformedInput: return "malformed-input";
    case ErrorCode::InvalidInput: return "invalid-input";
    case ErrorCode::SanitizeFailed: return "sanitize-failed";
    case ErrorCode::StageFailed: return "stage-failed";
    case ErrorCode::CheckFailed: return "check-failed";
    case ErrorCode::Usage: return "usage";
  }
  return "?";
}

}  // namespace hexquant
