// `testbed serve-robot`: the simulated robot of one scene, served over the loopback robot protocol
// (devices/drivers/robot_link.h, docs/robot_server.md) so that a campaign in another process drives
// it through RobotLink / RemoteRobot exactly as it would drive a real arm's driver.
//
// Contract
//  - Listens on 127.0.0.1 only. Serves one client at a time, in order; each client's hello carries
//    its scenario (resolved YAML), which must name the served scene; the server then builds a fresh
//    in-process bench (campaign/sim_bench.h) for it, so clients never see each other's state.
//  - Every request is answered; a request the server cannot decode ends that client's connection
//    (the client's link breaks with the reason), never the server.
//  - The physics advances only on clock.sleep_for and bench.settle requests (lock-step).
#pragma once

#include <atomic>
#include <functional>
#include <string>

namespace tb {

struct RobotServerOptions {
  std::string scene;                        // MJCF the robot simulates (absolute or relative to the working directory)
  int port = 0;                             // 0: any free port (reported through on_listening)
  int max_clients = -1;                     // stop after this many clients; -1: serve until *stop
  double idle_timeout_s = -1;               // drop a client silent this long; -1: never
  const std::atomic<bool>* stop = nullptr;  // checked between requests and while waiting for a client
  std::function<void(int port)> on_listening;  // called once the socket listens
  bool log = true;                             // one line per client on stderr
};

// Serves until max_clients have been served or *stop; returns 0, or throws std::runtime_error if
// the socket cannot listen or the scene cannot be loaded.
int ServeRobot(const RobotServerOptions& options);

}  // namespace tb
