// CsvTable line reading and strict field parsing.
#include "dualheading/io/csv/csv_table.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <system_error>

namespace dualheading::io {
namespace {

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    out.push_back(Trim(line.substr(start, comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

bool Skippable(const std::string& line) {
  const std::string t = Trim(line);
  return t.empty() || t[0] == '#';
}

}  // namespace

CsvTable::CsvTable(const std::string& path, WarningLog* warnings)
    : path_(path), file_(path, std::ios::binary), lines_(&file_, path, warnings) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw ParseError(path, 0, "is a directory, not a CSV file");
  if (!file_) throw ParseError(path, 0, "cannot open file");
  ReadHeader();
}

CsvTable::CsvTable(std::istream* in, const std::string& name, WarningLog* warnings)
    : path_(name), lines_(in, name, warnings) {
  ReadHeader();
}

void CsvTable::ReadHeader() {
  const std::string& path = path_;
  std::string line;
  while (lines_.Next(&line)) {
    line_ = lines_.line();
    if (Skippable(line)) {
      if (line_ >= kMaxHeaderLines)
        throw ParseError(path, line_,
                         "no header line in the first " + std::to_string(kMaxHeaderLines) +
                             " lines: not a CSV file");
      continue;
    }
    // Column names are printable text: control bytes mean a binary file.
    for (const char c : line)
      if ((static_cast<unsigned char>(c) < 0x20 && c != '\t') || c == 0x7F)
        throw ParseError(path, line_, "binary data in the header line: not a CSV file");
    header_line_ = line_;
    columns_ = Split(line);
    std::set<std::string> seen;
    for (const auto& c : columns_) {
      if (c.empty()) throw ParseError(path, line_, "empty column name in header");
      if (!seen.insert(c).second) throw ParseError(path, line_, "column repeated: " + c);
    }
    return;
  }
  throw ParseError(path, std::max(line_, 1L), "no header line");
}

std::vector<std::size_t> CsvTable::RequireColumns(const std::vector<std::string>& names,
                                                  bool allow_extra_columns,
                                                  const std::vector<std::string>& ignored) const {
  std::vector<std::size_t> indices;
  for (const auto& name : names) {
    const int c = Find(name);
    if (c < 0) throw ParseError(path_, header_line_, "missing column " + name);
    indices.push_back(static_cast<std::size_t>(c));
  }
  if (!allow_extra_columns)
    for (const auto& c : columns_)
      if (std::find(names.begin(), names.end(), c) == names.end() &&
          std::find(ignored.begin(), ignored.end(), c) == ignored.end())
        throw ParseError(path_, header_line_, "unknown column " + c);
  return indices;
}

int CsvTable::Find(const std::string& name) const {
  for (std::size_t i = 0; i < columns_.size(); ++i)
    if (columns_[i] == name) return static_cast<int>(i);
  return -1;
}

bool CsvTable::Next(CsvRow* row) {
  std::string line;
  while (lines_.Next(&line)) {
    line_ = lines_.line();
    if (Skippable(line)) continue;
    row->line = line_;
    row->fields = Split(line);
    return true;
  }
  return false;
}

bool ParseFiniteDouble(const std::string& field, double* value) {
  if (field.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(field.c_str(), &end);
  if (end != field.c_str() + field.size() || errno == ERANGE || !std::isfinite(v)) return false;
  *value = v;
  return true;
}

bool ParseInt64(const std::string& field, long long* value) {
  if (field.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(field.c_str(), &end, 10);
  if (end != field.c_str() + field.size() || errno == ERANGE) return false;
  *value = v;
  return true;
}

}  // namespace dualheading::io
