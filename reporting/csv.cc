#include "reporting/csv.h"

#include <stdexcept>

#include "reporting/format.h"
#include "reporting/output_files.h"

namespace tb::reporting {

std::string CsvField(std::string_view s) {
  if (s.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(s);
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string CsvLine(const std::vector<std::string>& fields) {
  std::string line;
  for (size_t i = 0; i < fields.size(); ++i) {
    if (i > 0) line += ',';
    line += CsvField(fields[i]);
  }
  return line + "\n";
}

CsvTable::CsvTable(const std::vector<std::string>& header) : columns_(header.size()), text_(CsvLine(header)) {}

CsvTable& CsvTable::AddRow(const std::vector<std::string>& fields) {
  if (fields.size() != columns_) {
    throw std::logic_error("CSV row has " + std::to_string(fields.size()) + " fields, header has " +
                           std::to_string(columns_));
  }
  text_ += CsvLine(fields);
  ++rows_;
  return *this;
}

CsvFile::CsvFile(const std::string& path, const std::vector<std::string>& header) : path_(path), table_(header) {
  WriteFileAtomic(path_, table_.str());
}

void CsvFile::Row(const std::vector<std::string>& fields) {
  try {
    table_.AddRow(fields);
  } catch (const std::logic_error& e) {
    throw std::logic_error(path_ + ": " + e.what());
  }
  WriteFileAtomic(path_, table_.str());
}

void CsvFile::Row(const std::vector<double>& values) {
  std::vector<std::string> fields;
  fields.reserve(values.size());
  for (const double v : values) fields.push_back(General(v, 6));
  Row(fields);
}

}  // namespace tb::reporting
