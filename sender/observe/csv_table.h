// CsvTable: a numeric CSV file read by column name, for the per-frame logs
// the fidelity report compares (mimic-observe's and mimic-send --csv's).
// The first line names the columns; every later line is a row. A field
// that is empty or not a number (e.g. mimic-send's "0.9;0.8" view-score
// lists) reads as NaN; a row with fewer fields than the header is padded
// with NaN, one with more is kCorrupt (the file is not what it claims).
//
// Thread-safety: a value; const methods are safe from any thread.
#pragma once

#include <string>
#include <vector>

#include "common/base/status.h"

namespace mimic {

class CsvTable {
 public:
  static StatusOr<CsvTable> Parse(const std::string& text, const std::string& origin);
  static StatusOr<CsvTable> Read(const std::string& path);

  const std::vector<std::string>& names() const { return names_; }
  size_t rows() const { return rows_; }
  // The column called `name`, or nullptr.
  const std::vector<double>* Column(const std::string& name) const;
  // As Column, but a missing column is kCorrupt naming `origin` and it.
  StatusOr<const std::vector<double>*> Require(const std::string& name) const;

 private:
  std::string origin_;
  std::vector<std::string> names_;
  std::vector<std::vector<double>> columns_;
  size_t rows_ = 0;
};

}  // namespace mimic
