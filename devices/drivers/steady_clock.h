// The Clock of a real rig: now() is the monotonic wall clock (s since construction), SleepFor()
// sleeps, period() is the control period the arm driver expects setpoints at.
#pragma once

#include <chrono>
#include <thread>

#include "devices/clock.h"

namespace tb {

class SteadyClock : public Clock {
 public:
  explicit SteadyClock(double period = 0.002) : period_(period), t0_(std::chrono::steady_clock::now()) {}
  Timestamp now() const override {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  }
  Status SleepFor(double seconds) override {
    if (!(seconds >= 0.0)) return {StatusCode::kInvalidArgument, "sleep_for: negative or NaN duration"};
    std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
    return Status::Ok();
  }
  double period() const override { return period_; }

 private:
  double period_;
  std::chrono::steady_clock::time_point t0_;
};

}  // namespace tb
