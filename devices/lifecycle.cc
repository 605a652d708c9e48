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

Status Component::Transition(LifecycleState from, LifecycleState to, Status (Component::*hook)(), const char* verb) {
  if (state_ != from) {
    return {StatusCode::kInvalidArgument,
            name_ + ": cannot " + verb + " from state " + ToString(state_) + " (needs " + ToString(from) + ")"};
  }
  Status s = (this->*hook)();
  if (!s.ok()) return s;
  state_ = to;
  return s;
}

Status Component::Configure() {
  return Transition(LifecycleState::kUnconfigured, LifecycleState::kInactive, &Component::OnConfigure, "configure");
}
Status Component::Activate() {
  return Transition(LifecycleState::kInactive, LifecycleState::kActive, &Component::OnActivate, "activate");
}
Status Component::Deactivate() {
  return Transition(LifecycleState::kActive, LifecycleState::kInactive, &Component::OnDeactivate, "deactivate");
}
Status Component::Cleanup() {
  return Transition(LifecycleState::kInactive, LifecycleState::kUnconfigured, &Component::OnCleanup, "clean up");
}

Status Component::Recover() {
  if (state_ != LifecycleState::kError) {
    return {StatusCode::kInvalidArgument,
            name_ + ": Recover() only from error, state is " + std::string(ToString(state_))};
  }
  OnRecover();
  fault_reason_.clear();
  state_ = LifecycleState::kUnconfigured;
  return Status::Ok();
}

Status Component::Shutdown() {
  if (state_ == LifecycleState::kFinalized) return Status::Ok();
  if (state_ == LifecycleState::kActive) OnDeactivate();
  if (state_ == LifecycleState::kError) OnRecover();
  Status s = OnShutdown();
  state_ = LifecycleState::kFinalized;
  return s;
}

Status Component::RequireActive(const char* operation) const {
  if (state_ == LifecycleState::kActive) return Status::Ok();
  if (state_ == LifecycleState::kError) {
    return {StatusCode::kFault, name_ + ": " + operation + " refused, device faulted: " + fault_reason_};
  }
  return {StatusCode::kNotActive, name_ + ": " + operation + " needs state active, device is " + ToString(state_)};
}

Status Component::Fault(const std::string& why) {
  state_ = LifecycleState::kError;
  fault_reason_ = why;
  return {StatusCode::kFault, name_ + ": " + why};
}

Status DeactivateAll(const std::vector<Component*>& devices) {
  for (Component* c : devices) {
    if (c->active()) {
      if (Status s = c->Deactivate(); !s.ok()) return s;
    }
  }
  return Status::Ok();
}

Status ReactivateAll(const std::vector<Component*>& devices) {
  for (Component* c : devices) {
    if (c->state() == LifecycleState::kError) {
      if (Status s = c->Recover(); !s.ok()) return s;
      if (Status s = c->Configure(); !s.ok()) return s;
    }
    if (c->state() == LifecycleState::kInactive) {
      if (Status s = c->Activate(); !s.ok()) return s;
    }
  }
  return Status::Ok();
}

}  // namespace tb
