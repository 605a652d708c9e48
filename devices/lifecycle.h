// Device lifecycle, after ros2_control's hardware_interface:
//
//   Unconfigured --Configure()--> Inactive --Activate()--> Active
//        ^                           |  ^                    |
//        +------- Cleanup() ---------+  +---- Deactivate() --+
//   any state --fault--> Error --Recover()--> Unconfigured;  any state --Shutdown()--> Finalized
//
// Configure() opens/validates (files, ports, model handles); Activate() starts producing data and
// accepting commands; only an Active device reads or writes. A fault (simulation divergence,
// hardware error) moves the device to Error; every call then fails with kFault until Recover().
#pragma once

#include <string>
#include <vector>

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

  Status Configure();
  Status Activate();
  Status Deactivate();
  Status Cleanup();
  Status Recover();
  Status Shutdown();

  LifecycleState state() const { return state_; }
  const std::string& name() const { return name_; }
  bool active() const { return state_ == LifecycleState::kActive; }
  // Why the device faulted (empty unless state() is kError).
  const std::string& fault_reason() const { return fault_reason_; }

 protected:
  // Driver hooks; the default does nothing and succeeds. A failing hook leaves the state unchanged.
  virtual Status OnConfigure() { return Status::Ok(); }
  virtual Status OnActivate() { return Status::Ok(); }
  virtual Status OnDeactivate() { return Status::Ok(); }
  virtual Status OnCleanup() { return Status::Ok(); }
  virtual Status OnShutdown() { return Status::Ok(); }
  // Called by Recover() before leaving Error: release what Activate() acquired (controllers,
  // outputs), since a fault can strike an active device without Deactivate() ever running.
  virtual void OnRecover() {}

  // kOk when Active, otherwise kNotActive/kFault naming the operation.
  Status RequireActive(const char* operation) const;
  // Moves to Error and returns a kFault status carrying `why`.
  Status Fault(const std::string& why);

 private:
  Status Transition(LifecycleState from, LifecycleState to, Status (Component::*hook)(), const char* verb);
  std::string name_;
  LifecycleState state_ = LifecycleState::kUnconfigured;
  std::string fault_reason_;
};

// A rig's devices cycled as after a re-home, in order: DeactivateAll deactivates the active ones;
// ReactivateAll brings each back to Active (a faulted one through Recover and Configure first).
// Both stop at the first failure and return it.
Status DeactivateAll(const std::vector<Component*>& devices);
Status ReactivateAll(const std::vector<Component*>& devices);

}  // namespace tb
