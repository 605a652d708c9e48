// The fingertip sensor driver for a tactile board on a serial line (protocol in
// docs/tactile_board.md, codec in tactile_board_protocol.h): four quadrant ADC counts per fingertip,
// streamed by the board at its sample rate (the FSR electronics sample at 10 Hz).
//
// Contract
//  - Configure() opens the port (termios, raw 8N1); a missing or non-tty path fails naming it.
//  - Activate() starts a reader thread and waits up to first_frame_timeout for a valid frame with
//    the configured number of tips; without one it fails (kTimeout) and the device stays inactive.
//  - Read() returns the newest valid frame: counts as doubles (TipInfo::unit "counts"), the outer
//    channels multiplied by outer_newtons_per_count, and the board time (since activation, s; wraps
//    of the 32-bit microsecond counter are unwrapped). A count above adc_max marks its tip invalid,
//    which the device layer turns into a fault.
//  - Watchdog and faults (the device goes to Error; Recover() then Configure() and Activate() to
//    reconnect): no valid frame for `watchdog` seconds (a stalled or silent stream), a lost line
//    (hang-up, EIO), or a frame with a different tip count.
//  - Dropped or corrupted bytes cost the frames they hit (counted in stats(), never delivered);
//    sequence gaps (frames lost on the line) are counted and the stream goes on.
#pragma once

#include <atomic>
#include <chrono>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "devices/drivers/serial_port.h"
#include "devices/drivers/tactile_board_protocol.h"
#include "devices/fingertip_sensor.h"

namespace tb {

struct TactileBoardConfig {
  std::string port;  // e.g. /dev/ttyACM0 or /dev/serial/by-id/...
  int baud = 115200;
  std::vector<std::string> tips = {"left", "right"};  // in the board's order
  double sample_rate = 10.0;                          // Hz, the board's frame rate (TipInfo::sample_rate)
  int adc_max = 1023;                                 // largest plausible count (10-bit ADC)
  double outer_newtons_per_count = 0.0;               // outer channels → N (0: the board has none)
  double watchdog = 0.35;                             // s without a valid frame → fault (3.5 periods at 10 Hz)
  double first_frame_timeout = 1.0;                   // s, in Activate()
};

struct TactileBoardStats {
  tactile_board::ParserStats parser;
  uint64_t seq_gaps = 0;  // frames missing between consecutive sequence numbers
};

class SerialTactileBoard : public FingertipSensor {
 public:
  explicit SerialTactileBoard(TactileBoardConfig config, std::string name = "tactile_board");
  ~SerialTactileBoard() override;
  std::vector<TipInfo> tips() const override;
  TactileBoardStats stats() const;

 protected:
  Status OnConfigure() override;
  Status OnActivate() override;
  Status OnDeactivate() override;
  Status OnCleanup() override;
  Status OnShutdown() override;
  void OnRecover() override;
  Result<TactileFrame> DoRead() override;

 private:
  using Steady = std::chrono::steady_clock;
  void ReaderLoop();
  void StopReader();

  TactileBoardConfig config_;
  SerialPort port_;
  std::thread reader_;
  std::atomic<bool> stop_{false};

  mutable std::mutex mu_;  // guards everything below
  tactile_board::Parser parser_;
  bool have_frame_ = false;
  tactile_board::BoardFrame latest_;
  double latest_time_ = 0.0;  // s since the first frame after activation
  Steady::time_point last_valid_;
  bool line_lost_ = false;
  std::string bad_frame_;  // why the last frame was unusable ("" = fine)
  uint16_t last_seq_ = 0;
  uint32_t last_us_ = 0;
  double board_time_ = 0.0;
  uint64_t seq_gaps_ = 0;
};

}  // namespace tb
