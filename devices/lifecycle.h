// Device lifecycle, after ros2_control's hardware_interface:
//
//   Unconfigured --configure()--> Inactive --activate()--> Active
//        ^                           |  ^                    |
//        +------- cleanup() ---------+  +---- deactivate() --+
//   any state --fault--> Error --recover()--> Unconfigured;  any state --shutdown()--> Finalized
//
// configure() opens/validates (files, ports, model handles); activate() starts producing data and
// accepting commands; only an Active device reads or writes. A fault (simulation divergence,
// hardware error) moves the device to Error; every call then fails with kFault until recover().
#pragma once

#include <string>

#include "devices/status.h"

namespace tb {

enum class LifecycleState { kUnconfigured, kInactive, kActive, kError, kFinalized };
const char* ToString(LifecycleState state);

class Component {
 public:
  explicit Component(std::string name) : name_(std::move(name)) {}
  virtual ~Component() = default;
  Component(const Component&) = delete;
  Component& operator=(const Component&) = delete;

  Status configure();
  Status activate();
  Status deactivate();
  Status cleanup();
  Status recover();
  Status shutdown();

  LifecycleState state() const { return state_; }
  const std::string& name() const { return name_; }
  bool active() const { return state_ == LifecycleState::kActive; }
  // Why the device faulted (empty unless state() is kError).
  const std::string& fault_reason() const { return fault_reason_; }

 protected:
  // Driver hooks; the default does nothing and succeeds. A failing hook leaves the state unchanged.
  virtual Status on_configure() { return Status::Ok(); }
  virtual Status on_activate() { return Status::Ok(); }
  virtual Status on_deactivate() { return Status::Ok(); }
  virtual Status on_cleanup() { return Status::Ok(); }
  virtual Status on_shutdown() { return Status::Ok(); }
  // Called by recover() before leaving Error: release what activate() acquired (controllers,
  // outputs), since a fault can strike an active device without deactivate() ever running.
  virtual void on_recover() {}

  // kOk when Active, otherwise kNotActive/kFault naming the operation.
  Status require_active(const char* operation) const;
  // Moves to Error and returns a kFault status carrying `why`.
  Status fault(const std::string& why);

 private:
  Status transition(LifecycleState from, LifecycleState to, Status (Component::*hook)(), const char* verb);
  std::string name_;
  LifecycleState state_ = LifecycleState::kUnconfigured;
  std::string fault_reason_;
};

}  // namespace tb
