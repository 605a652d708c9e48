// The tactile board's serial protocol (docs/tactile_board.md): one frame per ADC sample of every
// fingertip, framed, sequence-numbered and CRC-checked, so that a reader can find frames in a byte
// stream that may lose or corrupt bytes.
//
//   offset  size      field
//   0       2         sync 0xA5 0x5A
//   2       1         len: payload bytes that follow (8 + 8·tips + 2·outer), at most 255
//   3       2         seq: uint16 LE, +1 per frame (wraps)
//   5       4         board time: uint32 LE, microseconds (wraps)
//   9       1         tips T (1..30)
//   10      1         outer channels O (0..10)
//   11      8·T       per tip, four uint16 LE counts: north, south, east, west
//   11+8T   2·O       outer (back-face) channels, uint16 LE counts
//   3+len   2         CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF, no reflection, no final xor) of
//                     bytes [2, 3+len): the length byte and the payload; LE
//
// Pure (no I/O); the serial driver (tactile_board.h) and the tests' emulator share it.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace tb::tactile_board {

inline constexpr uint8_t kSync0 = 0xA5, kSync1 = 0x5A;
inline constexpr int kMaxTips = 30, kMaxOuter = 10;

struct BoardFrame {
  uint16_t seq = 0;
  uint32_t time_us = 0;
  std::vector<std::array<uint16_t, 4>> tips;  // N, S, E, W
  std::vector<uint16_t> outer;
};

// CRC-16/CCITT-FALSE; Crc16("123456789") == 0x29B1.
uint16_t Crc16(const uint8_t* data, size_t n);

// The frame's bytes. Throws std::invalid_argument for more than kMaxTips tips or kMaxOuter channels.
std::vector<uint8_t> Encode(const BoardFrame& frame);

struct ParserStats {
  uint64_t frames = 0;         // valid frames
  uint64_t crc_errors = 0;     // complete frames whose CRC did not match
  uint64_t malformed = 0;      // a length inconsistent with the tip/outer counts
  uint64_t skipped_bytes = 0;  // bytes passed over while looking for the sync
};

// Incremental decoder: feed bytes as they arrive; complete valid frames come out. After a bad CRC
// or a malformed header it resumes the search one byte after the sync it had taken, so a corrupted
// frame costs only itself.
class Parser {
 public:
  void Feed(const uint8_t* data, size_t n, std::vector<BoardFrame>* out);
  const ParserStats& stats() const { return stats_; }
  void Reset() { buffer_.clear(); }

 private:
  std::vector<uint8_t> buffer_;
  ParserStats stats_;
};

}  // namespace tb::tactile_board
