#include <catch2/catch.hpp>

#include "devices/lifecycle.h"

namespace {

class Probe : public tb::Component {
 public:
  Probe() : Component("probe") {}
  bool fail_configure = false;
  int configured = 0, activated = 0;
  tb::Status Use() { return RequireActive("use"); }
  tb::Status Break() { return Fault("sensor cable cut"); }

 protected:
  tb::Status OnConfigure() override {
    if (fail_configure) return {tb::StatusCode::kInvalidArgument, "bad port"};
    ++configured;
    return tb::Status::Ok();
  }
  tb::Status OnActivate() override {
    ++activated;
    return tb::Status::Ok();
  }
};

}  // namespace

TEST_CASE("lifecycle follows configure -> activate -> deactivate -> cleanup", "[devices]") {
  Probe p;
  REQUIRE(p.state() == tb::LifecycleState::kUnconfigured);
  CHECK(p.Use().code() == tb::StatusCode::kNotActive);
  REQUIRE(p.Configure().ok());
  CHECK(p.state() == tb::LifecycleState::kInactive);
  CHECK(p.Use().code() == tb::StatusCode::kNotActive);
  REQUIRE(p.Activate().ok());
  CHECK(p.Use().ok());
  REQUIRE(p.Deactivate().ok());
  CHECK(p.state() == tb::LifecycleState::kInactive);
  REQUIRE(p.Cleanup().ok());
  CHECK(p.state() == tb::LifecycleState::kUnconfigured);
  CHECK(p.configured == 1);
  CHECK(p.activated == 1);
}

TEST_CASE("lifecycle rejects out-of-order transitions and keeps its state", "[devices]") {
  Probe p;
  const tb::Status s = p.Activate();
  CHECK(s.code() == tb::StatusCode::kInvalidArgument);
  CHECK_THAT(s.message(), Catch::Contains("probe") && Catch::Contains("unconfigured"));
  CHECK(p.state() == tb::LifecycleState::kUnconfigured);
  p.fail_configure = true;
  CHECK_FALSE(p.Configure().ok());
  CHECK(p.state() == tb::LifecycleState::kUnconfigured);
}

TEST_CASE("a fault moves to Error, refuses use until recovered", "[devices]") {
  Probe p;
  REQUIRE(p.Configure().ok());
  REQUIRE(p.Activate().ok());
  CHECK(p.Break().code() == tb::StatusCode::kFault);
  CHECK(p.state() == tb::LifecycleState::kError);
  const tb::Status use = p.Use();
  CHECK(use.code() == tb::StatusCode::kFault);
  CHECK_THAT(use.message(), Catch::Contains("sensor cable cut"));
  CHECK_FALSE(p.Activate().ok());
  REQUIRE(p.Recover().ok());
  CHECK(p.state() == tb::LifecycleState::kUnconfigured);
  REQUIRE(p.Configure().ok());
  REQUIRE(p.Activate().ok());
  CHECK(p.Use().ok());
  CHECK(p.Shutdown().ok());
  CHECK(p.state() == tb::LifecycleState::kFinalized);
}
