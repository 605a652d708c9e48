#include "devices/drivers/tactile_board.h"

#include <termios.h>

#include <sstream>

namespace tb {

SerialTactileBoard::SerialTactileBoard(TactileBoardConfig config, std::string name)
    : FingertipSensor(std::move(name)), config_(std::move(config)) {}

SerialTactileBoard::~SerialTactileBoard() {
  StopReader();
  port_.Close();
}

std::vector<TipInfo> SerialTactileBoard::tips() const {
  std::vector<TipInfo> out;
  for (const std::string& n : config_.tips) out.push_back({n, "counts", config_.sample_rate});
  return out;
}

TactileBoardStats SerialTactileBoard::stats() const {
  std::lock_guard<std::mutex> lock(mu_);
  return {parser_.stats(), seq_gaps_};
}

Status SerialTactileBoard::OnConfigure() {
  if (config_.tips.empty() || config_.tips.size() > tactile_board::kMaxTips) {
    return {StatusCode::kInvalidArgument, name() + ": tips: expected 1..30 names"};
  }
  if (!(config_.watchdog > 0.0) || !(config_.first_frame_timeout > 0.0) || config_.adc_max <= 0) {
    return {StatusCode::kInvalidArgument, name() + ": watchdog, first_frame_timeout and adc_max must be positive"};
  }
  try {
    port_.Open(config_.port, config_.baud);
  } catch (const std::exception& e) {
    return {StatusCode::kInvalidArgument, name() + ": " + e.what()};
  }
  return Status::Ok();
}

Status SerialTactileBoard::OnActivate() {
  if (!port_.is_open()) {
    try {
      port_.Open(config_.port, config_.baud);
    } catch (const std::exception& e) {
      return {StatusCode::kFault, name() + ": " + e.what()};
    }
  }
  {
    std::lock_guard<std::mutex> lock(mu_);
    parser_.Reset();
    have_frame_ = false;
    line_lost_ = false;
    bad_frame_.clear();
    board_time_ = 0.0;
  }
  tcflush(port_.fd(), TCIFLUSH);  // old bytes would be stale readings
  stop_ = false;
  reader_ = std::thread(&SerialTactileBoard::ReaderLoop, this);
  const Steady::time_point deadline = Steady::now() + std::chrono::duration_cast<Steady::duration>(
                                                          std::chrono::duration<double>(config_.first_frame_timeout));
  while (Steady::now() < deadline) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      if (have_frame_ && bad_frame_.empty()) return Status::Ok();
      if (line_lost_) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  StopReader();
  std::lock_guard<std::mutex> lock(mu_);
  if (line_lost_) return {StatusCode::kFault, name() + ": " + config_.port + ": connection lost while activating"};
  return {StatusCode::kTimeout, name() + ": " + config_.port + ": no valid frame within " +
                                    std::to_string(config_.first_frame_timeout) + " s" +
                                    (bad_frame_.empty() ? "" : " (" + bad_frame_ + ")")};
}

Status SerialTactileBoard::OnDeactivate() {
  StopReader();
  return Status::Ok();
}

Status SerialTactileBoard::OnCleanup() {
  StopReader();
  port_.Close();
  return Status::Ok();
}

Status SerialTactileBoard::OnShutdown() { return OnCleanup(); }

void SerialTactileBoard::OnRecover() {
  StopReader();
  port_.Close();  // reopened by Configure(): the board may have come back on a new line
}

void SerialTactileBoard::StopReader() {
  stop_ = true;
  if (reader_.joinable()) reader_.join();
}

void SerialTactileBoard::ReaderLoop() {
  std::vector<uint8_t> buf(4096);
  std::vector<tactile_board::BoardFrame> frames;
  while (!stop_) {
    const long n = port_.ReadSome(buf.data(), buf.size(), 20);
    if (n < 0) {
      std::lock_guard<std::mutex> lock(mu_);
      line_lost_ = true;
      return;
    }
    if (n == 0) continue;
    frames.clear();
    std::lock_guard<std::mutex> lock(mu_);
    parser_.Feed(buf.data(), static_cast<size_t>(n), &frames);
    for (tactile_board::BoardFrame& f : frames) {
      if (f.tips.size() != config_.tips.size()) {
        std::ostringstream why;
        why << "the board sends " << f.tips.size() << " tips, the configuration names " << config_.tips.size();
        bad_frame_ = why.str();
        continue;
      }
      if (have_frame_) {
        const uint16_t step = static_cast<uint16_t>(f.seq - last_seq_);
        if (step == 0) continue;  // a repeat: not new
        seq_gaps_ += step - 1u;
        board_time_ += static_cast<uint32_t>(f.time_us - last_us_) * 1e-6;  // unsigned: unwraps
      }
      bad_frame_.clear();
      last_seq_ = f.seq;
      last_us_ = f.time_us;
      latest_ = std::move(f);
      latest_time_ = board_time_;
      have_frame_ = true;
      last_valid_ = Steady::now();
    }
  }
}

Result<TactileFrame> SerialTactileBoard::DoRead() {
  std::lock_guard<std::mutex> lock(mu_);
  if (line_lost_) return {Fault(config_.port + ": connection lost"), {}};
  if (!bad_frame_.empty()) return {Fault(bad_frame_), {}};
  const double silent = std::chrono::duration<double>(Steady::now() - last_valid_).count();
  if (!have_frame_ || silent > config_.watchdog) {
    std::ostringstream why;
    why << "watchdog: no valid frame for " << silent << " s (limit " << config_.watchdog << " s)";
    return {Fault(why.str()), {}};
  }
  TactileFrame out;
  out.stamp = latest_time_;
  for (const auto& t : latest_.tips) {
    QuadrantReading r;
    for (size_t k = 0; k < 4; ++k) {
      r.q[k] = t[k];
      if (t[k] > config_.adc_max) r.valid = false;
    }
    out.tips.push_back(r);
  }
  for (uint16_t o : latest_.outer) out.outer.push_back(o * config_.outer_newtons_per_count);
  return {Status::Ok(), out};
}

}  // namespace tb
