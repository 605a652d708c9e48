#include "devices/status.h"

namespace tb {

const char* ToString(StatusCode code) {
  switch (code) {
    case StatusCode::kOk:
      return "ok";
    case StatusCode::kNotActive:
      return "not_active";
    case StatusCode::kInvalidArgument:
      return "invalid_argument";
    case StatusCode::kLimitExceeded:
      return "limit_exceeded";
    case StatusCode::kFault:
      return "fault";
    case StatusCode::kTimeout:
      return "timeout";
    case StatusCode::kUnavailable:
      return "unavailable";
  }
  return "unknown";
}

std::string Status::ToString() const {
  if (ok()) return "ok";
  return std::string(tb::ToString(code_)) + ": " + message_;
}

}  // namespace tb
