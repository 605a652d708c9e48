#include "campaign/remote_bench.h"

#include <stdexcept>

#include "campaign/campaign_spec.h"

namespace tb {

using wire::Msg;

// Ground truth by request. A failed request (broken link) throws: the trial runner records the
// trial as failed and the campaign stops at the broken link (TrialBench::broken).
class RemoteBench::Truth : public WorldTruth {
 public:
  explicit Truth(RobotLink* link) : link_(link) {}
  std::vector<std::string> Objects() const override {
    std::string rest;
    Require(link_->Call(Msg::kTruthObjects, {}, &rest));
    wire::Reader r(rest);
    std::vector<std::string> out(r.U32());
    for (std::string& o : out) o = r.Str();
    return out;
  }
  bool HasObject(const std::string& body) const override {
    for (const std::string& o : Objects()) {
      if (o == body) return true;
    }
    return false;
  }
  Pose BodyPose(const std::string& body) const override {
    wire::Writer w;
    w.Str(body);
    std::string rest;
    Require(link_->Call(Msg::kTruthBodyPose, w.take(), &rest));
    wire::Reader r(rest);
    return r.Pose();
  }
  Pose TcpPose() const override {
    std::string rest;
    Require(link_->Call(Msg::kTruthTcpPose, {}, &rest));
    wire::Reader r(rest);
    return r.Pose();
  }

 private:
  static void Require(const Status& s) {
    if (!s.ok()) throw std::runtime_error("ground truth: " + s.message());
  }
  RobotLink* link_;
};

RemoteBench::RemoteBench(const Scenario& scenario, const std::string& url, double reply_timeout_s) {
  link_ = std::make_unique<RobotLink>(url, ResolvedScenarioYaml(scenario), scenario.source_path, reply_timeout_s);
  remote_ = std::make_unique<RemoteRobot>(link_.get());
  truth_ = std::make_unique<Truth>(link_.get());
}

RemoteBench::~RemoteBench() = default;

const WorldTruth& RemoteBench::truth() const { return *truth_; }

Status RemoteBench::CycleDevices() {
  if (Status s = DeactivateAll(remote_->devices()); !s.ok()) return s;
  return ReactivateAll(remote_->devices());
}

Status RemoteBench::Reset() {
  if (Status s = link_->Call(Msg::kBenchReset, {}, nullptr); !s.ok()) return s;
  return CycleDevices();
}

Status RemoteBench::ApplyLayout(uint64_t layout_seed) {
  wire::Writer w;
  w.U64(layout_seed);
  if (Status s = link_->Call(Msg::kBenchLayout, w.take(), nullptr); !s.ok()) return s;
  return CycleDevices();
}

Status RemoteBench::Settle(int steps) {
  wire::Writer w;
  w.I32(steps);
  return link_->Call(Msg::kBenchSettle, w.take(), nullptr);
}

void RemoteBench::SetStepBudget(int64_t steps) {
  wire::Writer w;
  w.I64(steps);
  link_->Call(Msg::kBenchBudget, w.take(), nullptr);  // a broken link shows at the next call
}

PhysicsCounters RemoteBench::counters() const {
  PhysicsCounters c;
  std::string rest;
  const Status s = link_->Call(Msg::kBenchCounters, {}, &rest);
  c.interrupted = link_->interrupted();
  if (!s.ok()) {
    c.timestep = link_->info().period;
    return c;
  }
  wire::Reader r(rest);
  c.steps = r.I64();
  c.step_seconds = r.F64();
  c.time = r.F64();
  c.timestep = r.F64();
  c.diverged = r.Bool();
  c.divergence = r.Str();
  c.over_budget = r.Bool();
  c.interrupted = r.Bool() || link_->interrupted();
  return c;
}

void RemoteBench::ReseedCamera(uint64_t seed, uint64_t first_frame) {
  wire::Writer w;
  w.U64(seed);
  w.U64(first_frame);
  link_->Call(Msg::kCamReseed, w.take(), nullptr);
}

}  // namespace tb
