// User-supplied text (scenario and grasp names) on the console: one line, bounded length, so a
// pathological name (megabytes, newlines) cannot flood a progress line or an error message.
#pragma once

#include <string>

namespace tb {

// At most `max` bytes of `s` with control characters replaced by '?'; a longer text is cut (not
// inside a UTF-8 sequence) and gets "...(N bytes)" appended.
inline std::string ShortForDisplay(const std::string& s, size_t max = 64) {
  size_t cut = s.size() <= max ? s.size() : max;
  while (cut > 0 && cut < s.size() && (static_cast<unsigned char>(s[cut]) & 0xC0) == 0x80) --cut;
  std::string out = s.substr(0, cut);
  for (char& c : out) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  }
  if (cut < s.size()) out += "...(" + std::to_string(s.size()) + " bytes)";
  return out;
}

}  // namespace tb
