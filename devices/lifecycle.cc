#include "devices/lifecycle.h"

namespace tb {

const char* ToString(LifecycleState state) {
  switch (state) {
    case LifecycleState::kUnconfigured:
      return "unconfigured";
    case LifecycleState::kInactive:
      return "inactive";
    case LifecycleState::kActive:
      return "active";
    case LifecycleState::kError:
      return "error";
    case LifecycleState::kFinalized:
      return "finalized";
  }
  return "unknown";
}

Status Component::transition(LifecycleState from, LifecycleState to, Status (Component::*hook)(), const char* verb) {
  if (state_ != from) {
    return {StatusCode::kInvalidArgument,
            name_ + ": cannot " + verb + " from state " + ToString(state_) + " (needs " + ToString(from) + ")"};
  }
  Status s = (this->*hook)();
  if (!s.ok()) return s;
  state_ = to;
  return s;
}

Status Component::configure() {
  return transition(LifecycleState::kUnconfigured, LifecycleState::kInactive, &Component::on_configure, "configure");
}
Status Component::activate() {
  return transition(LifecycleState::kInactive, LifecycleState::kActive, &Component::on_activate, "activate");
}
Status Component::deactivate() {
  return transition(LifecycleState::kActive, LifecycleState::kInactive, &Component::on_deactivate, "deactivate");
}
Status Component::cleanup() {
  return transition(LifecycleState::kInactive, LifecycleState::kUnconfigured, &Component::on_cleanup, "clean up");
}

Status Component::recover() {
  if (state_ != LifecycleState::kError) {
    return {StatusCode::kInvalidArgument,
            name_ + ": recover() only from error, state is " + std::string(ToString(state_))};
  }
  on_recover();
  fault_reason_.clear();
  state_ = LifecycleState::kUnconfigured;
  return Status::Ok();
}

Status Component::shutdown() {
  if (state_ == LifecycleState::kFinalized) return Status::Ok();
  if (state_ == LifecycleState::kActive) on_deactivate();
  if (state_ == LifecycleState::kError) on_recover();
  Status s = on_shutdown();
  state_ = LifecycleState::kFinalized;
  return s;
}

Status Component::require_active(const char* operation) const {
  if (state_ == LifecycleState::kActive) return Status::Ok();
  if (state_ == LifecycleState::kError) {
    return {StatusCode::kFault, name_ + ": " + operation + " refused, device faulted: " + fault_reason_};
  }
  return {StatusCode::kNotActive, name_ + ": " + operation + " needs state active, device is " + ToString(state_)};
}

Status Component::fault(const std::string& why) {
  state_ = LifecycleState::kError;
  fault_reason_ = why;
  return {StatusCode::kFault, name_ + ": " + why};
}

}  // namespace tb
