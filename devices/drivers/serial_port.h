// A raw 8N1 serial port through termios (Linux tty, USB CDC/FTDI adapters, pseudo-terminals).
// Contract: Open() configures raw mode (no echo, no line editing, no flow control) at `baud` and
// throws std::runtime_error naming the path and the reason. ReadSome() waits up to timeout_ms for
// bytes: it returns the count (> 0), 0 on a timeout, and -1 once the line is gone (hang-up, EIO:
// the adapter was unplugged or the other end closed). Not thread-safe; one reader.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace tb {

class SerialPort {
 public:
  SerialPort() = default;
  ~SerialPort() { Close(); }
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  void Open(const std::string& path, int baud);
  void Close();
  bool is_open() const { return fd_ >= 0; }
  int fd() const { return fd_; }
  long ReadSome(uint8_t* buf, size_t n, int timeout_ms);
  // Writes all of `n` bytes; false if the line is gone.
  bool WriteAll(const uint8_t* buf, size_t n);

 private:
  int fd_ = -1;
};

}  // namespace tb
