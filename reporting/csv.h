// CSV text: comma-separated, one header line, "\n" line ends, RFC 4180 quoting. Numbers are formatted by
// the caller (reporting/format.h) and handed over as text, so a table says in one place how each column
// prints.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace tb::reporting {

// One field: as it is, or in double quotes (inner quotes doubled) if it holds a comma, a double
// quote, CR or LF. CsvField("a,b") = "\"a,b\"", CsvField("say \"hi\"") = "\"say \"\"hi\"\"\"".
std::string CsvField(std::string_view s);
// The fields through CsvField, joined by commas, with the line end.
std::string CsvLine(const std::vector<std::string>& fields);

// A CSV table built in memory: the header, then rows of exactly as many fields.
class CsvTable {
 public:
  explicit CsvTable(const std::vector<std::string>& header);
  // Throws std::logic_error if the row's field count differs from the header's.
  CsvTable& AddRow(const std::vector<std::string>& fields);
  size_t columns() const { return columns_; }
  size_t rows() const { return rows_; }
  const std::string& str() const { return text_; }

 private:
  size_t columns_;
  size_t rows_ = 0;
  std::string text_;
};

// A CSV file that grows row by row: the file on disk always holds the header and every row added so
// far, complete (each row rewrites it through WriteFileAtomic, reporting/output_files.h), so an
// experiment stopped half-way leaves a valid, shorter table. Throws std::runtime_error naming the path
// if it cannot be written, std::logic_error on a row of the wrong length.
class CsvFile {
 public:
  CsvFile(const std::string& path, const std::vector<std::string>& header);
  void Row(const std::vector<std::string>& fields);
  void Row(const std::vector<double>& values);  // each value as General(v, 6)
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  CsvTable table_;
};

}  // namespace tb::reporting
