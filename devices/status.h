// Status results shared by every device and by the code that drives them.
// Contract: a Status is cheap to copy; ok() is true only for StatusCode::kOk. Devices never throw for
// run-time conditions (limits, faults, bad arguments); they return a Status that names what went wrong.
#pragma once

#include <string>
#include <utility>

namespace tb {

enum class StatusCode {
  kOk,
  kNotActive,        // the device is not in the Active lifecycle state
  kInvalidArgument,  // NaN, wrong size, out of the device's physical range
  kLimitExceeded,    // the request violates a configured safety limit; nothing was sent
  kFault,            // the device (or simulation) reported a fault; it is now in the Error state
  kTimeout,          // the operation did not finish in the allotted time
  kUnavailable,      // the device has nothing to give yet (no frame, no reading)
};

const char* ToString(StatusCode code);

class Status {
 public:
  Status() = default;
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}
  static Status Ok() { return {}; }

  bool ok() const { return code_ == StatusCode::kOk; }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }
  std::string ToString() const;

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
};

// A value or the reason there is none. value is default-constructed when !status.ok().
template <class T>
struct Result {
  Status status;
  T value{};
  bool ok() const { return status.ok(); }
};

}  // namespace tb
