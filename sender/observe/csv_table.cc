#include "sender/observe/csv_table.h"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <string_view>

#include "common/base/file.h"

namespace mimic {
namespace {

std::vector<std::string_view> SplitFields(std::string_view line) {
  std::vector<std::string_view> out;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    out.push_back(line.substr(start, comma == std::string_view::npos ? comma : comma - start));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

double ToNumber(std::string_view field) {
  while (!field.empty() && (field.back() == ' ' || field.back() == '\r')) field.remove_suffix(1);
  while (!field.empty() && field.front() == ' ') field.remove_prefix(1);
  if (field.empty()) return std::numeric_limits<double>::quiet_NaN();
  const std::string s(field);
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size()) return std::numeric_limits<double>::quiet_NaN();
  return v;
}

}  // namespace

StatusOr<CsvTable> CsvTable::Parse(const std::string& text, const std::string& origin) {
  CsvTable t;
  t.origin_ = origin;
  size_t pos = 0, line_number = 0;
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string_view line(text.data() + pos, end - pos);
    pos = end + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty()) continue;
    const std::vector<std::string_view> fields = SplitFields(line);
    if (t.names_.empty()) {
      for (std::string_view f : fields) t.names_.emplace_back(f);
      t.columns_.resize(t.names_.size());
      continue;
    }
    if (fields.size() > t.names_.size()) {
      return Corrupt(origin + ":" + std::to_string(line_number) + ": " +
                     std::to_string(fields.size()) + " fields, header has " +
                     std::to_string(t.names_.size()));
    }
    for (size_t c = 0; c < t.names_.size(); ++c) {
      t.columns_[c].push_back(c < fields.size() ? ToNumber(fields[c])
                                                : std::numeric_limits<double>::quiet_NaN());
    }
    ++t.rows_;
  }
  if (t.names_.empty()) return Corrupt(origin + ": empty (no header line)");
  return t;
}

StatusOr<CsvTable> CsvTable::Read(const std::string& path) {
  MIMIC_ASSIGN_OR_RETURN(std::string text, ReadFile(path));
  return Parse(text, path);
}

const std::vector<double>* CsvTable::Column(const std::string& name) const {
  for (size_t c = 0; c < names_.size(); ++c)
    if (names_[c] == name) return &columns_[c];
  return nullptr;
}

StatusOr<const std::vector<double>*> CsvTable::Require(const std::string& name) const {
  const std::vector<double>* c = Column(name);
  if (c == nullptr) return Corrupt(origin_ + ": no column '" + name + "'");
  return c;
}

}  // namespace mimic
