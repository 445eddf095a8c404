#pragma once
// log.csv: one header row with SI units in the column names, then one row per log sample.
// Numbers are written with std::to_chars (shortest round-trip form): fast and exact.

#include <charconv>
#include <string>
#include <vector>

namespace geoflight::io {

class CsvLog {
 public:
  explicit CsvLog(std::vector<std::string> columns) : columns_(std::move(columns)) {
    for (std::size_t i = 0; i < columns_.size(); ++i) text_ += (i ? "," : "") + columns_[i];
    text_ += '\n';
  }
  void reserve_rows(std::size_t rows) { text_.reserve(text_.size() + rows * columns_.size() * 14); }

  /// Appends one row; `values` must hold one number per column.
  void row(const double* values, std::size_t n) {
    char buf[32];
    for (std::size_t i = 0; i < n; ++i) {
      if (i) text_ += ',';
      const auto r = std::to_chars(buf, buf + sizeof buf, values[i]);
      text_.append(buf, r.ptr);
    }
    text_ += '\n';
    ++rows_;
  }

  const std::vector<std::string>& columns() const noexcept { return columns_; }
  const std::string& text() const noexcept { return text_; }
  std::size_t rows() const noexcept { return rows_; }

 private:
  std::vector<std::string> columns_;
  std::string text_;
  std::size_t rows_ = 0;
};

}  // namespace geoflight::io
