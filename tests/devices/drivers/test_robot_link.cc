// The loopback robot protocol's wire format and client drivers (devices/drivers/robot_link.h,
// devices/drivers/remote_robot.h), against a scripted fake robot on 127.0.0.1:
//   - every field crosses bit for bit (NaN payloads, -0.0, images);
//   - truncated or foreign frames are protocol errors, not undefined behaviour;
//   - a robot that stops answering, answers out of sequence, hangs up or reports a non-finite pose
//     faults the devices, and every later call is refused without being sent.
#include "devices/drivers/robot_link.h"

#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <thread>

#include "devices/drivers/remote_robot.h"

using Catch::Matchers::Contains;
namespace wire = tb::wire;

namespace {

uint64_t Bits(double v) {
  uint64_t b;
  std::memcpy(&b, &v, 8);
  return b;
}

// A fake robot: answers hello with a plausible description, then gives every request to `answer`,
// which writes the reply payload and returns false to stay silent (the client then times out) .
class FakeRobot {
 public:
  using Answer = std::function<bool(const wire::Frame& request, wire::Writer* reply, wire::Frame* raw)>;
  explicit FakeRobot(Answer answer) : answer_(std::move(answer)) {
    std::string error;
    listen_ = wire::ListenLoopback(0, &port_, &error);
    REQUIRE(listen_ >= 0);
    thread_ = std::thread([this] { Serve(); });
  }
  ~FakeRobot() {
    stop_ = true;
    thread_.join();
    ::close(listen_);
  }
  std::string url() const { return "tcp://127.0.0.1:" + std::to_string(port_); }

 private:
  void Serve() {
    std::string error;
    const int fd = wire::AcceptOne(listen_, 10.0, &error);
    if (fd < 0) return;
    bool hung_up = false;
    while (!stop_ && !hung_up) {
      if (!wire::WaitForData(fd, 0.05)) continue;
      wire::Frame f;
      if (!wire::ReceiveFrame(fd, 1.0, &f, &error)) break;
      wire::Writer w;
      wire::Frame raw{f.type, f.seq, {}};
      if (f.type == wire::Msg::kHello) {
        Hello(&w);
      } else if (!answer_(f, &w, &raw)) {
        continue;  // silent
      }
      if (raw.payload.empty()) raw.payload = w.take();
      if (raw.payload == "HANG UP") {
        hung_up = true;
        break;
      }
      wire::SendFrame(fd, raw, &error);
    }
    ::close(fd);
  }
  static void Hello(wire::Writer* w) {
    w->Status(tb::Status::Ok());
    w->Str("/fake/scene.xml");
    w->F64(0.002);
    w->Str("fake_arm");
    w->Limits(tb::SafetyLimits{});
    w->Str("fake_gripper");
    w->Limits(tb::SafetyLimits{});
    w->GripperInfo(tb::GripperInfo{});
    w->Bool(false);
    w->Str("");
    w->Tips({});
  }
  Answer answer_;
  int listen_ = -1, port_ = 0;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// An arm state reply (status ok, device active).
void ArmReply(wire::Writer* w, double x) {
  w->Status(tb::Status::Ok());
  w->U8(static_cast<uint8_t>(tb::LifecycleState::kActive));
  w->Str("");
  tb::EndEffectorState s;
  s.stamp = 0.0;
  s.X_WE.translation() = tb::Vec3(x, 0, 0.3);
  s.setpoint = s.X_WE;
  w->ArmState(s);
}

void GripReply(wire::Writer* w) {
  w->Status(tb::Status::Ok());
  w->U8(static_cast<uint8_t>(tb::LifecycleState::kActive));
  w->Str("");
  w->GripperState(tb::GripperState{});
}

}  // namespace

TEST_CASE("robot link: fields cross bit for bit and malformed payloads are errors", "[robot_link]") {
  wire::Writer w;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  w.F64(-0.0);
  w.F64(nan);
  w.F64(1.0 / 3.0);
  w.I64(-5);
  w.Str("a\0b");  // NOLINT(bugprone-string-literal-with-embedded-nul): on purpose, only "a" is written (below)
  tb::Pose X = tb::Pose::Identity();
  X.translation() = tb::Vec3(0.1, -0.2, 0.3);
  X.linear() = Eigen::AngleAxisd(0.7, tb::Vec3(1, 2, 3).normalized()).toRotationMatrix();
  w.Pose(X);
  cv::Mat img(7, 5, CV_8UC3);
  cv::randu(img, 0, 255);
  w.Mat(img);
  w.Mat(cv::Mat());
  w.Status({tb::StatusCode::kLimitExceeded, "too fast"});

  const std::string bytes = w.take();
  wire::Reader r(bytes);
  CHECK(Bits(r.F64()) == Bits(-0.0));
  CHECK(Bits(r.F64()) == Bits(nan));
  CHECK(Bits(r.F64()) == Bits(1.0 / 3.0));
  CHECK(r.I64() == -5);
  CHECK(r.Str() == std::string("a"));  // a C string literal: its first byte only
  const tb::Pose Y = r.Pose();
  CHECK(Y.matrix() == X.matrix());
  const cv::Mat back = r.Mat();
  REQUIRE(back.size() == img.size());
  CHECK(back.type() == img.type());
  CHECK(cv::norm(back, img, cv::NORM_INF) == 0);
  CHECK(r.Mat().empty());
  const tb::Status s = r.Status();
  CHECK(s.code() == tb::StatusCode::kLimitExceeded);
  CHECK(s.message() == "too fast");
  CHECK(r.done());

  // Every truncation of the payload is caught.
  for (size_t n = 0; n < bytes.size(); n += 7) {
    wire::Reader t(bytes.substr(0, n));
    auto read_all = [&] { t.F64(), t.F64(), t.F64(), t.I64(), t.Str(), t.Pose(), t.Mat(), t.Mat(), t.Status(); };
    CHECK_THROWS_AS(read_all(), wire::WireError);
  }
  // A status code the protocol does not define.
  wire::Writer bad;
  bad.U8(200);
  bad.Str("x");
  wire::Reader rb(bad.take());
  CHECK_THROWS_AS(rb.Status(), wire::WireError);
}

TEST_CASE("robot link: addresses", "[robot_link]") {
  std::string host, error;
  int port = 0;
  CHECK(wire::ParseTcpUrl("tcp://127.0.0.1:5555", &host, &port, &error));
  CHECK(host == "127.0.0.1");
  CHECK(port == 5555);
  for (const char* bad :
       {"127.0.0.1:5555", "tcp://127.0.0.1", "tcp://:80", "tcp://h:0", "tcp://h:70000", "tcp://h:8x"}) {
    INFO(bad);
    CHECK_FALSE(wire::ParseTcpUrl(bad, &host, &port, &error));
    CHECK_THAT(error, Contains("tcp://HOST:PORT"));
  }
  // Nobody listening: a clear error naming the address.
  int free_port = 0;
  const int fd = wire::ListenLoopback(0, &free_port, &error);
  REQUIRE(fd >= 0);
  ::close(fd);
  CHECK_THROWS_WITH(tb::RobotLink("tcp://127.0.0.1:" + std::to_string(free_port), "", ""), Contains("serve-robot"));
}

TEST_CASE("robot link: a robot that stops answering faults the devices within the reply timeout", "[robot_link]") {
  std::atomic<int> sleeps{0};
  FakeRobot fake([&](const wire::Frame& f, wire::Writer* w, wire::Frame*) {
    if (f.type == wire::Msg::kArmRead) return ArmReply(w, 0.0), true;
    if (f.type == wire::Msg::kGripRead) return GripReply(w), true;
    if (f.type == wire::Msg::kClockSleep) {
      if (sleeps++ == 0) return w->Status(tb::Status::Ok()), true;
      return false;  // the second period never ends
    }
    return w->Status({tb::StatusCode::kUnavailable, "not faked"}), true;
  });
  tb::RobotLink link_(fake.url(), "", "", /*reply_timeout_s=*/0.3);
  tb::RemoteRobot remote(&link_);
  tb::Robot& robot = remote.robot();
  CHECK(robot.arm->name() == "fake_arm");
  CHECK(robot.tactile == nullptr);
  REQUIRE(robot.clock->SleepFor(0.002).ok());
  const auto t0 = std::chrono::steady_clock::now();
  const tb::Status s = robot.clock->SleepFor(0.002);
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  CHECK(s.code() == tb::StatusCode::kFault);
  CHECK_THAT(s.message(), Contains("no reply to clock.sleep_for"));
  CHECK(waited >= 0.25);
  CHECK(waited < 2.0);
  CHECK_FALSE(link_.broken().empty());
  // Every device now refuses, with the link's reason, and moves to Error.
  const tb::Result<tb::EndEffectorState> a = robot.arm->Read();
  CHECK(a.status.code() == tb::StatusCode::kFault);
  CHECK_THAT(a.status.message(), Contains("robot link"));
  CHECK(robot.arm->state() == tb::LifecycleState::kError);
  CHECK(robot.gripper->Read().status.code() == tb::StatusCode::kFault);
  CHECK(robot.gripper->state() == tb::LifecycleState::kError);
}

TEST_CASE("robot link: a non-finite pose, a hang-up and an out-of-sequence reply fault the devices", "[robot_link]") {
  SECTION("non-finite pose") {
    std::atomic<int> reads{0};
    FakeRobot fake([&](const wire::Frame& f, wire::Writer* w, wire::Frame*) {
      if (f.type == wire::Msg::kArmRead) return ArmReply(w, reads++ == 0 ? 0.0 : std::nan("")), true;
      if (f.type == wire::Msg::kGripRead) return GripReply(w), true;
      return w->Status(tb::Status::Ok()), true;
    });
    tb::RobotLink link_(fake.url(), "", "");
    tb::RemoteRobot remote(&link_);
    const tb::Result<tb::EndEffectorState> a = remote.robot().arm->Read();
    CHECK(a.status.code() == tb::StatusCode::kFault);
    CHECK_THAT(a.status.message(), Contains("non-finite"));
    CHECK(remote.robot().arm->state() == tb::LifecycleState::kError);
    CHECK(link_.broken().empty());  // the link is fine; the device is not
  }
  SECTION("hang-up") {
    FakeRobot fake([&](const wire::Frame& f, wire::Writer* w, wire::Frame* raw) {
      if (f.type == wire::Msg::kArmRead) return ArmReply(w, 0.0), true;
      if (f.type == wire::Msg::kGripRead) return GripReply(w), true;
      raw->payload = "HANG UP";
      return true;
    });
    tb::RobotLink link_(fake.url(), "", "");
    tb::RemoteRobot remote(&link_);
    const tb::Status s = remote.robot().clock->SleepFor(0.002);
    CHECK(s.code() == tb::StatusCode::kFault);
    CHECK_THAT(s.message(), Contains("connection"));
    CHECK(remote.robot().gripper->Command({0.05, 0.05, 10}).code() == tb::StatusCode::kFault);
    CHECK(remote.robot().gripper->state() == tb::LifecycleState::kError);
  }
  SECTION("out of sequence") {
    FakeRobot fake([&](const wire::Frame& f, wire::Writer* w, wire::Frame* raw) {
      if (f.type == wire::Msg::kArmRead) return ArmReply(w, 0.0), true;
      if (f.type == wire::Msg::kGripRead) return GripReply(w), true;
      raw->seq = f.seq + 1;
      w->Status(tb::Status::Ok());
      return true;
    });
    tb::RobotLink link_(fake.url(), "", "");
    tb::RemoteRobot remote(&link_);
    const tb::Status s = remote.robot().clock->SleepFor(0.002);
    CHECK(s.code() == tb::StatusCode::kFault);
    CHECK_THAT(s.message(), Contains("out of sequence"));
  }
}

TEST_CASE("robot link: a foreign byte stream is refused by its header", "[robot_link]") {
  std::string error;
  int port = 0;
  const int lfd = wire::ListenLoopback(0, &port, &error);
  REQUIRE(lfd >= 0);
  std::thread peer([&] {
    const int fd = wire::AcceptOne(lfd, 5.0, &error);
    if (fd < 0) return;
    const std::string http = "HTTP/1.1 200 OK\r\n\r\n";
    ::send(fd, http.data(), http.size(), MSG_NOSIGNAL);
    ::usleep(200000);
    ::close(fd);
  });
  std::string cerr;
  const int fd = wire::ConnectTcp("127.0.0.1", port, 5.0, &cerr);
  REQUIRE(fd >= 0);
  wire::Frame f;
  CHECK_FALSE(wire::ReceiveFrame(fd, 2.0, &f, &cerr));
  CHECK_THAT(cerr, Contains("magic"));
  ::close(fd);
  peer.join();
  ::close(lfd);
}
