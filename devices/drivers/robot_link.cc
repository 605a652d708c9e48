#include "devices/drivers/robot_link.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>

namespace tb::wire {

static_assert(sizeof(double) == 8, "doubles cross the link as 64-bit IEEE-754");

namespace {

bool LittleEndianHost() {
  const uint16_t one = 1;
  unsigned char b;
  std::memcpy(&b, &one, 1);
  return b == 1;
}

// Field encodings are little-endian; this host's byte order is checked once (every platform the
// project builds on is little-endian, and a big-endian one gets a clear error, not wrong numbers).
void RequireLittleEndian() {
  static const bool ok = LittleEndianHost();
  if (!ok) throw WireError("the robot protocol is implemented for little-endian hosts only");
}

template <class T>
void Put(std::string* buf, T v) {
  RequireLittleEndian();
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  buf->append(b, sizeof(T));
}

}  // namespace

const char* ToString(Msg m) {
  switch (m) {
    case Msg::kHello:
      return "hello";
    case Msg::kBye:
      return "bye";
    case Msg::kClockNow:
      return "clock.now";
    case Msg::kClockSleep:
      return "clock.sleep_for";
    case Msg::kArmWrite:
      return "arm.write_setpoint";
    case Msg::kArmRead:
      return "arm.read";
    case Msg::kGripCommand:
      return "gripper.command";
    case Msg::kGripRead:
      return "gripper.read";
    case Msg::kTactileRead:
      return "tactile.read";
    case Msg::kCamCreate:
      return "camera.create";
    case Msg::kCamConfigure:
      return "camera.configure";
    case Msg::kCamActivate:
      return "camera.activate";
    case Msg::kCamDeactivate:
      return "camera.deactivate";
    case Msg::kCamCapture:
      return "camera.capture";
    case Msg::kCamReseed:
      return "camera.reseed";
    case Msg::kBenchReset:
      return "bench.reset";
    case Msg::kBenchLayout:
      return "bench.layout";
    case Msg::kBenchSettle:
      return "bench.settle";
    case Msg::kBenchBudget:
      return "bench.step_budget";
    case Msg::kBenchCounters:
      return "bench.counters";
    case Msg::kTruthObjects:
      return "truth.objects";
    case Msg::kTruthBodyPose:
      return "truth.body_pose";
    case Msg::kTruthTcpPose:
      return "truth.tcp_pose";
  }
  return "unknown";
}

// ---- Writer ----------------------------------------------------------------------------------
void Writer::U16(uint16_t v) { Put(&buf_, v); }
void Writer::U32(uint32_t v) { Put(&buf_, v); }
void Writer::U64(uint64_t v) { Put(&buf_, v); }
void Writer::F64(double v) { Put(&buf_, v); }

void Writer::Str(const std::string& s) {
  if (s.size() > kMaxPayload) throw WireError("string of " + std::to_string(s.size()) + " bytes is too long");
  U32(static_cast<uint32_t>(s.size()));
  buf_.append(s);
}

void Writer::Vec(const Vec3& v) {
  for (int i = 0; i < 3; ++i) F64(v[i]);
}

void Writer::Pose(const tb::Pose& X) {
  Vec(X.translation());
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) F64(X.linear()(r, c));
  }
}

void Writer::Mat(const cv::Mat& m) {
  if (m.dims > 2) throw WireError("only 2-D matrices cross the link");
  I32(m.rows);
  I32(m.cols);
  I32(m.type());
  const cv::Mat c = m.isContinuous() ? m : m.clone();
  const size_t n = c.total() * c.elemSize();
  if (n > kMaxPayload) throw WireError("matrix of " + std::to_string(n) + " bytes is too large");
  U32(static_cast<uint32_t>(n));
  if (n > 0) buf_.append(reinterpret_cast<const char*>(c.data), n);
}

void Writer::Status(const tb::Status& s) {
  U8(static_cast<uint8_t>(s.code()));
  Str(s.message());
}

void Writer::DeviceState(const Component& c) {
  U8(static_cast<uint8_t>(c.state()));
  Str(c.fault_reason());
}

void Writer::Limits(const SafetyLimits& l) {
  F64(l.max_linear_speed);
  F64(l.max_angular_speed);
  F64(l.max_wrist_force);
  F64(l.max_grip_force);
  F64(l.max_finger_speed);
  Vec(l.workspace.min());
  Vec(l.workspace.max());
}

void Writer::GripperInfo(const tb::GripperInfo& i) {
  F64(i.min_width);
  F64(i.max_width);
  F64(i.max_force);
  F64(i.max_speed);
}

void Writer::GripperCommand(const tb::GripperCommand& c) {
  F64(c.width);
  F64(c.speed);
  F64(c.force);
}

void Writer::GripperState(const tb::GripperState& s) {
  F64(s.stamp);
  F64(s.width);
  F64(s.width_rate);
  F64(s.target_width);
  Bool(s.moving);
  Bool(s.stalled);
}

void Writer::ArmState(const EndEffectorState& s) {
  F64(s.stamp);
  Pose(s.X_WE);
  Pose(s.setpoint);
  Vec(s.wrench.force);
  Vec(s.wrench.torque);
}

void Writer::Tactile(const TactileFrame& f) {
  F64(f.stamp);
  U32(static_cast<uint32_t>(f.tips.size()));
  for (const QuadrantReading& r : f.tips) {
    for (double q : r.q) F64(q);
    Bool(r.valid);
  }
  U32(static_cast<uint32_t>(f.outer.size()));
  for (double o : f.outer) F64(o);
}

void Writer::Tips(const std::vector<TipInfo>& tips) {
  U32(static_cast<uint32_t>(tips.size()));
  for (const TipInfo& t : tips) {
    Str(t.name);
    Str(t.unit);
    F64(t.sample_rate);
  }
}

void Writer::Calibration(const StereoCalibration& c) {
  I32(c.image_size.width);
  I32(c.image_size.height);
  for (const cv::Mat* m : {&c.K1, &c.D1, &c.K2, &c.D2, &c.R, &c.T, &c.R1, &c.R2, &c.P1, &c.P2, &c.Q}) Mat(*m);
  Pose(c.X_WC1);
}

void Writer::Frame(const StereoFrame& f) {
  F64(f.stamp_left);
  F64(f.stamp_right);
  Mat(f.left);
  Mat(f.right);
}

// ---- Reader ----------------------------------------------------------------------------------
const char* Reader::Take(size_t n) {
  if (static_cast<size_t>(end_ - p_) < n) throw WireError("truncated payload");
  const char* at = p_;
  p_ += n;
  return at;
}

namespace {
template <class T>
T Get(const char* at) {
  RequireLittleEndian();
  T v;
  std::memcpy(&v, at, sizeof(T));
  return v;
}
}  // namespace

uint8_t Reader::U8() { return static_cast<uint8_t>(*Take(1)); }
uint16_t Reader::U16() { return Get<uint16_t>(Take(2)); }
uint32_t Reader::U32() { return Get<uint32_t>(Take(4)); }
uint64_t Reader::U64() { return Get<uint64_t>(Take(8)); }
double Reader::F64() { return Get<double>(Take(8)); }

std::string Reader::Str() {
  const uint32_t n = U32();
  const char* at = Take(n);
  return std::string(at, n);
}

Vec3 Reader::Vec() {
  Vec3 v;
  for (int i = 0; i < 3; ++i) v[i] = F64();
  return v;
}

tb::Pose Reader::Pose() {
  tb::Pose X = tb::Pose::Identity();
  X.translation() = Vec();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = F64();
  }
  return X;
}

cv::Mat Reader::Mat() {
  const int rows = I32(), cols = I32(), type = I32();
  const uint32_t n = U32();
  if (rows < 0 || cols < 0 || (type & ~CV_MAT_TYPE_MASK) != 0) throw WireError("bad matrix header");
  const char* at = Take(n);
  if (rows == 0 || cols == 0) {
    if (n != 0) throw WireError("empty matrix with data");
    return cv::Mat();
  }
  cv::Mat m(rows, cols, type);
  if (m.total() * m.elemSize() != n) throw WireError("matrix size does not match its header");
  std::memcpy(m.data, at, n);
  return m;
}

tb::Status Reader::Status() {
  const uint8_t code = U8();
  if (code > static_cast<uint8_t>(StatusCode::kUnavailable)) throw WireError("unknown status code");
  return tb::Status(static_cast<StatusCode>(code), Str());
}

Reader::Device Reader::DeviceState() {
  Device d;
  const uint8_t s = U8();
  if (s > static_cast<uint8_t>(LifecycleState::kFinalized)) throw WireError("unknown lifecycle state");
  d.state = static_cast<LifecycleState>(s);
  d.fault_reason = Str();
  return d;
}

SafetyLimits Reader::Limits() {
  SafetyLimits l;
  l.max_linear_speed = F64();
  l.max_angular_speed = F64();
  l.max_wrist_force = F64();
  l.max_grip_force = F64();
  l.max_finger_speed = F64();
  const Vec3 lo = Vec(), hi = Vec();
  l.workspace = Eigen::AlignedBox3d(lo, hi);
  return l;
}

tb::GripperInfo Reader::GripperInfo() {
  tb::GripperInfo i;
  i.min_width = F64();
  i.max_width = F64();
  i.max_force = F64();
  i.max_speed = F64();
  return i;
}

tb::GripperCommand Reader::GripperCommand() {
  tb::GripperCommand c;
  c.width = F64();
  c.speed = F64();
  c.force = F64();
  return c;
}

tb::GripperState Reader::GripperState() {
  tb::GripperState s;
  s.stamp = F64();
  s.width = F64();
  s.width_rate = F64();
  s.target_width = F64();
  s.moving = Bool();
  s.stalled = Bool();
  return s;
}

EndEffectorState Reader::ArmState() {
  EndEffectorState s;
  s.stamp = F64();
  s.X_WE = Pose();
  s.setpoint = Pose();
  s.wrench.force = Vec();
  s.wrench.torque = Vec();
  return s;
}

TactileFrame Reader::Tactile() {
  TactileFrame f;
  f.stamp = F64();
  const uint32_t n = U32();
  if (n > 64) throw WireError("implausible tip count");
  f.tips.resize(n);
  for (QuadrantReading& r : f.tips) {
    for (double& q : r.q) q = F64();
    r.valid = Bool();
  }
  const uint32_t m = U32();
  if (m > 64) throw WireError("implausible outer-face count");
  f.outer.resize(m);
  for (double& o : f.outer) o = F64();
  return f;
}

std::vector<TipInfo> Reader::Tips() {
  const uint32_t n = U32();
  if (n > 64) throw WireError("implausible tip count");
  std::vector<TipInfo> tips(n);
  for (TipInfo& t : tips) {
    t.name = Str();
    t.unit = Str();
    t.sample_rate = F64();
  }
  return tips;
}

StereoCalibration Reader::Calibration() {
  StereoCalibration c;
  c.image_size.width = I32();
  c.image_size.height = I32();
  for (cv::Mat* m : {&c.K1, &c.D1, &c.K2, &c.D2, &c.R, &c.T, &c.R1, &c.R2, &c.P1, &c.P2, &c.Q}) *m = Mat();
  c.X_WC1 = Pose();
  return c;
}

StereoFrame Reader::Frame() {
  StereoFrame f;
  f.stamp_left = F64();
  f.stamp_right = F64();
  f.left = Mat();
  f.right = Mat();
  return f;
}

// ---- Frames and sockets ------------------------------------------------------------------------
namespace {

bool WriteAll(int fd, const char* p, size_t n, std::string* error) {
  while (n > 0) {
    const ssize_t k = ::send(fd, p, n, MSG_NOSIGNAL);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) {
      *error = std::string("send: ") + std::strerror(errno);
      return false;
    }
    p += k;
    n -= static_cast<size_t>(k);
  }
  return true;
}

// Waits for fd to become readable by `deadline` (a steady-clock time; max() = forever).
bool WaitReadable(int fd, std::chrono::steady_clock::time_point deadline, std::string* error) {
  for (;;) {
    int ms = -1;
    if (deadline != std::chrono::steady_clock::time_point::max()) {
      const auto left =
          std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) {
        *error = "timed out";
        return false;
      }
      ms = static_cast<int>(std::min<int64_t>(left.count(), 1 << 30));
    }
    pollfd p{fd, POLLIN, 0};
    const int r = ::poll(&p, 1, ms);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) {
      *error = std::string("poll: ") + std::strerror(errno);
      return false;
    }
    if (r > 0) return true;
  }
}

bool ReadAll(int fd, char* p, size_t n, std::chrono::steady_clock::time_point deadline, std::string* error) {
  while (n > 0) {
    if (!WaitReadable(fd, deadline, error)) return false;
    const ssize_t k = ::recv(fd, p, n, 0);
    if (k < 0 && errno == EINTR) continue;
    if (k == 0) {
      *error = "connection closed by the peer";
      return false;
    }
    if (k < 0) {
      *error = std::string("recv: ") + std::strerror(errno);
      return false;
    }
    p += k;
    n -= static_cast<size_t>(k);
  }
  return true;
}

void NoDelay(int fd) {
  const int one = 1;
  ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
}

}  // namespace

bool SendFrame(int fd, const Frame& f, std::string* error) {
  if (f.payload.size() > kMaxPayload) {
    *error = "payload of " + std::to_string(f.payload.size()) + " bytes is over the limit";
    return false;
  }
  Writer h;
  h.U16(kMagic);
  h.U16(static_cast<uint16_t>(f.type));
  h.U32(f.seq);
  h.U32(static_cast<uint32_t>(f.payload.size()));
  std::string bytes = h.take();
  bytes += f.payload;  // one send: no small-packet stall between header and body
  return WriteAll(fd, bytes.data(), bytes.size(), error);
}

bool WaitForData(int fd, double timeout_s) {
  std::string ignored;
  return WaitReadable(
      fd, std::chrono::steady_clock::now() + std::chrono::microseconds(static_cast<int64_t>(timeout_s * 1e6)),
      &ignored);
}

bool ReceiveFrame(int fd, double timeout_s, Frame* f, std::string* error) {
  const auto deadline = timeout_s < 0 ? std::chrono::steady_clock::time_point::max()
                                      : std::chrono::steady_clock::now() +
                                            std::chrono::microseconds(static_cast<int64_t>(timeout_s * 1e6));
  std::string header(12, '\0');
  if (!ReadAll(fd, header.data(), header.size(), deadline, error)) return false;
  Reader r(header);
  const uint16_t magic = r.U16();
  const uint16_t type = r.U16();
  f->seq = r.U32();
  const uint32_t n = r.U32();
  if (magic != kMagic) {
    *error = "bad frame magic (not the graspbed robot protocol)";
    return false;
  }
  if (n > kMaxPayload) {
    *error = "frame payload of " + std::to_string(n) + " bytes is over the limit";
    return false;
  }
  f->type = static_cast<Msg>(type);
  f->payload.assign(n, '\0');
  return ReadAll(fd, f->payload.data(), n, deadline, error);
}

bool ParseTcpUrl(const std::string& url, std::string* host, int* port, std::string* error) {
  const std::string scheme = "tcp://";
  const size_t colon = url.rfind(':');
  if (url.compare(0, scheme.size(), scheme) != 0 || colon == std::string::npos || colon < scheme.size()) {
    *error = "expected tcp://HOST:PORT, got '" + url + "'";
    return false;
  }
  *host = url.substr(scheme.size(), colon - scheme.size());
  const std::string p = url.substr(colon + 1);
  char* end = nullptr;
  const long v = std::strtol(p.c_str(), &end, 10);
  if (host->empty() || p.empty() || *end != '\0' || v < 1 || v > 65535) {
    *error = "expected tcp://HOST:PORT with a port in 1..65535, got '" + url + "'";
    return false;
  }
  *port = static_cast<int>(v);
  return true;
}

int ConnectTcp(const std::string& host, int port, double timeout_s, std::string* error) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* res = nullptr;
  if (int e = ::getaddrinfo(host.c_str(), std::to_string(port).c_str(), &hints, &res); e != 0) {
    *error = "cannot resolve '" + host + "': " + gai_strerror(e);
    return -1;
  }
  int fd = -1;
  *error = "no address";
  for (addrinfo* a = res; a != nullptr && fd < 0; a = a->ai_next) {
    fd = ::socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC | SOCK_NONBLOCK, a->ai_protocol);
    if (fd < 0) continue;
    int r = ::connect(fd, a->ai_addr, a->ai_addrlen);
    if (r < 0 && errno == EINPROGRESS) {
      pollfd p{fd, POLLOUT, 0};
      r = ::poll(&p, 1, static_cast<int>(timeout_s * 1000)) == 1 ? 0 : -1;
      int err = 0;
      socklen_t len = sizeof(err);
      if (r == 0) ::getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &len);
      if (r != 0 || err != 0) {
        *error = r != 0 ? "connect timed out" : std::string("connect: ") + std::strerror(err);
        r = -1;
      }
    } else if (r < 0) {
      *error = std::string("connect: ") + std::strerror(errno);
    }
    if (r < 0) {
      ::close(fd);
      fd = -1;
    }
  }
  ::freeaddrinfo(res);
  if (fd >= 0) {
    ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
    NoDelay(fd);
  }
  return fd;
}

int ListenLoopback(int port, int* bound_port, std::string* error) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    *error = std::string("socket: ") + std::strerror(errno);
    return -1;
  }
  const int one = 1;
  ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);  // loopback only: the simulated robot is never exposed
  if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a)) < 0 || ::listen(fd, 4) < 0) {
    *error = "127.0.0.1:" + std::to_string(port) + ": " + std::strerror(errno);
    ::close(fd);
    return -1;
  }
  socklen_t len = sizeof(a);
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  if (bound_port != nullptr) *bound_port = ntohs(a.sin_port);
  return fd;
}

int AcceptOne(int listen_fd, double timeout_s, std::string* error) {
  const auto deadline = timeout_s < 0 ? std::chrono::steady_clock::time_point::max()
                                      : std::chrono::steady_clock::now() +
                                            std::chrono::microseconds(static_cast<int64_t>(timeout_s * 1e6));
  if (!WaitReadable(listen_fd, deadline, error)) return -1;
  const int fd = ::accept4(listen_fd, nullptr, nullptr, SOCK_CLOEXEC);
  if (fd < 0) {
    *error = std::string("accept: ") + std::strerror(errno);
    return -1;
  }
  NoDelay(fd);
  return fd;
}

}  // namespace tb::wire
