#include "devices/drivers/tactile_board_protocol.h"

#include <stdexcept>

namespace tb::tactile_board {

uint16_t Crc16(const uint8_t* data, size_t n) {
  uint16_t crc = 0xFFFF;
  for (size_t i = 0; i < n; ++i) {
    crc = static_cast<uint16_t>(crc ^ (static_cast<uint16_t>(data[i]) << 8));
    for (int b = 0; b < 8; ++b) {
      crc = (crc & 0x8000) != 0 ? static_cast<uint16_t>((crc << 1) ^ 0x1021) : static_cast<uint16_t>(crc << 1);
    }
  }
  return crc;
}

namespace {
void Put16(std::vector<uint8_t>* b, uint16_t v) {
  b->push_back(static_cast<uint8_t>(v & 0xFF));
  b->push_back(static_cast<uint8_t>(v >> 8));
}
uint16_t Get16(const uint8_t* p) { return static_cast<uint16_t>(p[0] | (p[1] << 8)); }
}  // namespace

std::vector<uint8_t> Encode(const BoardFrame& f) {
  if (f.tips.empty() || f.tips.size() > kMaxTips) throw std::invalid_argument("tactile board frame: 1..30 tips");
  if (f.outer.size() > kMaxOuter) throw std::invalid_argument("tactile board frame: at most 10 outer channels");
  std::vector<uint8_t> b = {kSync0, kSync1, static_cast<uint8_t>(8 + 8 * f.tips.size() + 2 * f.outer.size())};
  Put16(&b, f.seq);
  for (int k = 0; k < 4; ++k) b.push_back(static_cast<uint8_t>((f.time_us >> (8 * k)) & 0xFF));
  b.push_back(static_cast<uint8_t>(f.tips.size()));
  b.push_back(static_cast<uint8_t>(f.outer.size()));
  for (const auto& t : f.tips)
    for (uint16_t q : t) Put16(&b, q);
  for (uint16_t o : f.outer) Put16(&b, o);
  Put16(&b, Crc16(b.data() + 2, b.size() - 2));
  return b;
}

void Parser::Feed(const uint8_t* data, size_t n, std::vector<BoardFrame>* out) {
  buffer_.insert(buffer_.end(), data, data + n);
  size_t pos = 0;
  while (true) {
    // Find the sync.
    while (pos + 1 < buffer_.size() && !(buffer_[pos] == kSync0 && buffer_[pos + 1] == kSync1)) {
      ++pos;
      ++stats_.skipped_bytes;
    }
    if (pos + 3 > buffer_.size()) break;  // need the length byte
    const size_t len = buffer_[pos + 2];
    if (pos + 3 + len + 2 > buffer_.size()) break;  // incomplete: wait for more
    const uint8_t* p = buffer_.data() + pos;
    const uint16_t crc = Get16(p + 3 + len);
    if (Crc16(p + 2, len + 1) != crc) {
      ++stats_.crc_errors;
      ++pos;  // resume just after this sync byte
      continue;
    }
    const size_t tips = len >= 8 ? p[9] : 0, outer = len >= 8 ? p[10] : 0;
    if (len < 8 || tips < 1 || tips > kMaxTips || outer > kMaxOuter || len != 8 + 8 * tips + 2 * outer) {
      ++stats_.malformed;
      ++pos;
      continue;
    }
    BoardFrame f;
    f.seq = Get16(p + 3);
    f.time_us = static_cast<uint32_t>(p[5]) | (static_cast<uint32_t>(p[6]) << 8) | (static_cast<uint32_t>(p[7]) << 16) |
                (static_cast<uint32_t>(p[8]) << 24);
    const uint8_t* q = p + 11;
    f.tips.resize(tips);
    for (size_t t = 0; t < tips; ++t)
      for (size_t k = 0; k < 4; ++k, q += 2) f.tips[t][k] = Get16(q);
    for (size_t o = 0; o < outer; ++o, q += 2) f.outer.push_back(Get16(q));
    out->push_back(std::move(f));
    ++stats_.frames;
    pos += 3 + len + 2;
  }
  buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(std::min(pos, buffer_.size())));
}

}  // namespace tb::tactile_board
