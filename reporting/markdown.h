// Markdown tables (GitHub pipe tables) as every report page writes them:
//   | a | b |
//   |---|--:|
//   | 1 | 2 |
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace tb::reporting {

// Text made safe for one table cell: '|' escaped as "\|", CR and LF replaced by a space.
std::string MarkdownCell(std::string_view s);

enum class Align { kNone, kRight };  // "---" or "--:"

// Cells are written as given (escape text from outside with MarkdownCell). A row shorter than the
// header is padded with empty cells; extra cells are dropped.
struct MarkdownTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<Align> align;  // per column; missing entries are kNone
  std::string Render() const;
};

}  // namespace tb::reporting
