// The clock every driver shares. On hardware, now() reads a monotonic clock and SleepFor() sleeps;
// in simulation, SleepFor() advances the physics by that much simulated time, so a control loop
// written against Clock runs identically (and deterministically) on both.
#pragma once

#include "devices/status.h"
#include "devices/types.h"

namespace tb {

class Clock {
 public:
  virtual ~Clock() = default;
  virtual Timestamp now() const = 0;
  // Advances by `seconds` (>= 0). Fails with kFault if the world could not advance (e.g. diverged).
  virtual Status SleepFor(double seconds) = 0;
  // The control period drivers expect setpoints at, in seconds (the physics step in sim).
  virtual double period() const = 0;
};

}  // namespace tb
