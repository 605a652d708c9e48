#include "campaign/robot_server.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "campaign/campaign_spec.h"
#include "campaign/sim_bench.h"
#include "devices/drivers/robot_link.h"

namespace tb {
namespace {

using wire::Msg;

std::string Canonical(const std::string& path) {
  std::error_code ec;
  const std::filesystem::path p = std::filesystem::weakly_canonical(std::filesystem::absolute(path), ec);
  return ec ? path : p.string();
}

// One client's session: its scenario's bench and the replies to its requests.
class Session {
 public:
  explicit Session(const std::string& served_scene) : served_scene_(served_scene) {}

  // The reply payload to one request; throws wire::WireError on a request it cannot decode.
  std::string Handle(const wire::Frame& f) {
    wire::Reader r(f.payload);
    wire::Writer w;
    if (f.type == Msg::kHello) {
      Hello(r, &w);
      return w.take();
    }
    if (bench_ == nullptr) {
      w.Status({StatusCode::kInvalidArgument, "hello first"});
      return w.take();
    }
    Robot& robot = bench_->robot();
    switch (f.type) {
      case Msg::kClockNow:
        w.Status(Status::Ok());
        w.F64(robot.clock->now());
        break;
      case Msg::kClockSleep:
        w.Status(robot.clock->SleepFor(r.F64()));
        break;
      case Msg::kArmWrite: {
        const Pose X = r.Pose();
        w.Status(robot.arm->WriteSetpoint(X));
        w.DeviceState(*robot.arm);
        break;
      }
      case Msg::kArmRead: {
        const Result<EndEffectorState> s = robot.arm->Read();
        w.Status(s.status);
        w.DeviceState(*robot.arm);
        if (s.ok()) w.ArmState(s.value);
        break;
      }
      case Msg::kGripCommand: {
        const GripperCommand c = r.GripperCommand();
        w.Status(robot.gripper->Command(c));
        w.DeviceState(*robot.gripper);
        break;
      }
      case Msg::kGripRead: {
        const Result<GripperState> s = robot.gripper->Read();
        w.Status(s.status);
        w.DeviceState(*robot.gripper);
        if (s.ok()) w.GripperState(s.value);
        break;
      }
      case Msg::kTactileRead: {
        if (robot.tactile == nullptr) {
          w.Status({StatusCode::kUnavailable, "this robot has no fingertip sensors"});
          w.U8(static_cast<uint8_t>(LifecycleState::kUnconfigured));
          w.Str("");
          break;
        }
        const Result<TactileFrame> s = robot.tactile->Read();
        w.Status(s.status);
        w.DeviceState(*robot.tactile);
        if (s.ok()) w.Tactile(s.value);
        break;
      }
      case Msg::kCamCreate:
        try {
          bench_->camera();
          w.Status(Status::Ok());
        } catch (const std::exception& e) {
          w.Status({StatusCode::kInvalidArgument, e.what()});
        }
        break;
      case Msg::kCamConfigure:
      case Msg::kCamActivate:
      case Msg::kCamDeactivate:
      case Msg::kCamCapture:
        Camera(f.type, &w);
        break;
      case Msg::kCamReseed: {
        const uint64_t seed = r.U64();
        bench_->ReseedCamera(seed, r.U64());
        w.Status(Status::Ok());
        break;
      }
      case Msg::kBenchReset:
        w.Status(bench_->Reset());
        break;
      case Msg::kBenchLayout:
        try {
          w.Status(bench_->ApplyLayout(r.U64()));
        } catch (const wire::WireError&) {
          throw;
        } catch (const std::exception& e) {  // the randomiser cannot place the objects
          w.Status({StatusCode::kInvalidArgument, e.what()});
        }
        break;
      case Msg::kBenchSettle:
        w.Status(bench_->Settle(r.I32()));
        break;
      case Msg::kBenchBudget:
        bench_->SetStepBudget(r.I64());
        w.Status(Status::Ok());
        break;
      case Msg::kBenchCounters: {
        const PhysicsCounters c = bench_->counters();
        w.Status(Status::Ok());
        w.I64(c.steps);
        w.F64(c.step_seconds);
        w.F64(c.time);
        w.F64(c.timestep);
        w.Bool(c.diverged);
        w.Str(c.divergence);
        w.Bool(c.over_budget);
        w.Bool(c.interrupted);
        break;
      }
      case Msg::kTruthObjects: {
        const std::vector<std::string> objects = bench_->truth().Objects();
        w.Status(Status::Ok());
        w.U32(static_cast<uint32_t>(objects.size()));
        for (const std::string& o : objects) w.Str(o);
        break;
      }
      case Msg::kTruthBodyPose: {
        const std::string body = r.Str();
        if (!bench_->truth().HasObject(body)) {
          w.Status({StatusCode::kInvalidArgument, "no object '" + body + "' in " + served_scene_});
          break;
        }
        w.Status(Status::Ok());
        w.Pose(bench_->truth().BodyPose(body));
        break;
      }
      case Msg::kTruthTcpPose:
        w.Status(Status::Ok());
        w.Pose(bench_->truth().TcpPose());
        break;
      default:
        throw wire::WireError("unknown request type " + std::to_string(static_cast<int>(f.type)));
    }
    if (!r.done()) throw wire::WireError(std::string("trailing bytes in ") + wire::ToString(f.type));
    return w.take();
  }

 private:
  void Hello(wire::Reader& r, wire::Writer* w) {
    const uint32_t version = r.U32();
    const std::string yaml = r.Str();
    const std::string path = r.Str();
    if (version != wire::kVersion) {
      w->Status({StatusCode::kInvalidArgument, "protocol version " + std::to_string(version) +
                                                   ", this robot speaks version " + std::to_string(wire::kVersion)});
      return;
    }
    try {
      const Scenario s = ParseScenario(yaml, path, std::filesystem::path(path).parent_path().string());
      if (Canonical(s.scene) != served_scene_) {
        w->Status({StatusCode::kInvalidArgument,
                   path + ": scene: this robot serves " + served_scene_ + ", the scenario names " + s.scene});
        return;
      }
      bench_.reset();  // one GL context at a time
      bench_ = std::make_unique<SimBench>(s);
    } catch (const std::exception& e) {
      w->Status({StatusCode::kInvalidArgument, e.what()});
      return;
    }
    Robot& robot = bench_->robot();
    w->Status(Status::Ok());
    w->Str(served_scene_);
    w->F64(robot.clock->period());
    w->Str(robot.arm->name());
    w->Limits(robot.arm->limits());
    w->Str(robot.gripper->name());
    w->Limits(robot.gripper->limits());
    w->GripperInfo(robot.gripper->info());
    w->Bool(robot.tactile != nullptr);
    w->Str(robot.tactile != nullptr ? robot.tactile->name() : "");
    w->Tips(robot.tactile != nullptr ? robot.tactile->tips() : std::vector<TipInfo>{});
  }

  void Camera(Msg type, wire::Writer* w) {
    if (!bench_->has_camera()) {
      w->Status({StatusCode::kUnavailable, "camera.create first"});
      w->U8(static_cast<uint8_t>(LifecycleState::kUnconfigured));
      w->Str("");
      return;
    }
    StereoCamera* cam = bench_->camera();
    Status s;
    Result<StereoFrame> frame;
    switch (type) {
      case Msg::kCamConfigure:
        s = cam->Configure();
        break;
      case Msg::kCamActivate:
        s = cam->Activate();
        break;
      case Msg::kCamDeactivate:
        s = cam->Deactivate();
        break;
      default:
        frame = cam->Capture();
        s = frame.status;
        break;
    }
    w->Status(s);
    w->DeviceState(*cam);
    if (!s.ok()) return;
    if (type == Msg::kCamConfigure) w->Calibration(cam->calibration());
    if (type == Msg::kCamCapture) w->Frame(frame.value);
  }

  std::string served_scene_;
  std::unique_ptr<SimBench> bench_;
};

}  // namespace

int ServeRobot(const RobotServerOptions& options) {
  const std::string scene = Canonical(options.scene);
  if (!std::filesystem::is_regular_file(scene)) throw std::runtime_error("--scene: no such file: " + options.scene);
  std::string error;
  int port = 0;
  const int listen_fd = wire::ListenLoopback(options.port, &port, &error);
  if (listen_fd < 0) throw std::runtime_error("serve-robot: cannot listen on " + error);
  if (options.on_listening) options.on_listening(port);
  auto stopped = [&] { return options.stop != nullptr && options.stop->load(); };
  int served = 0;
  while (!stopped() && (options.max_clients < 0 || served < options.max_clients)) {
    const int fd = wire::AcceptOne(listen_fd, 0.2, &error);
    if (fd < 0) continue;  // a timeout: look at the stop flag again
    ++served;
    if (options.log) std::fprintf(stderr, "serve-robot: client %d connected\n", served);
    Session session(scene);
    std::string why = "said bye";
    int64_t requests = 0;
    for (;;) {
      wire::Frame f;
      // Idle waits in short slices, so a stop request is seen even while a client is silent; a frame
      // once begun is read whole (10 s for the rest of it).
      double waited = 0;
      bool got = false;
      error.clear();
      while (!stopped()) {
        if (wire::WaitForData(fd, 0.2)) {
          got = wire::ReceiveFrame(fd, 10.0, &f, &error);
          break;
        }
        waited += 0.2;
        if (options.idle_timeout_s >= 0 && waited >= options.idle_timeout_s) {
          error = "silent for " + std::to_string(options.idle_timeout_s) + " s";
          break;
        }
      }
      if (!got) {
        why = stopped() && error.empty() ? "server stopping" : error;
        break;
      }
      if (f.type == Msg::kBye) break;
      wire::Frame reply{f.type, f.seq, {}};
      try {
        reply.payload = session.Handle(f);
      } catch (const wire::WireError& e) {
        why = std::string("bad request: ") + e.what();
        break;
      }
      ++requests;
      if (!wire::SendFrame(fd, reply, &error)) {
        why = error;
        break;
      }
    }
    ::close(fd);
    if (options.log) {
      std::fprintf(stderr, "serve-robot: client %d gone after %lld requests (%s)\n", served,
                   static_cast<long long>(requests), why.c_str());
    }
  }
  ::close(listen_fd);
  return 0;
}

}  // namespace tb
