#include "reporting/markdown.h"

namespace tb::reporting {

std::string MarkdownCell(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (const char c : s) {
    if (c == '|')
      out += "\\|";
    else if (c == '\n' || c == '\r')
      out += ' ';
    else
      out += c;
  }
  return out;
}

std::string MarkdownTable::Render() const {
  std::string o = "|";
  for (const std::string& h : header) o += " " + h + " |";
  o += "\n|";
  for (size_t i = 0; i < header.size(); ++i) o += (i < align.size() && align[i] == Align::kRight) ? "--:|" : "---|";
  o += "\n";
  for (const auto& r : rows) {
    o += "|";
    for (size_t i = 0; i < header.size(); ++i) o += " " + (i < r.size() ? r[i] : std::string()) + " |";
    o += "\n";
  }
  return o;
}

}  // namespace tb::reporting
