#pragma once
// A flight's log.csv read back into numbers, for tests: column by name, value by row.

#include <Eigen/Core>
#include <cstddef>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "geoflight/io/csv_log.hpp"

namespace geoflight::test {

class LogTable {
 public:
  explicit LogTable(const io::CsvLog& log) : columns_(log.columns()) {
    std::istringstream in{std::string(log.text())};
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
      std::stringstream ss(line);
      // strtod, not stod: a subnormal number is a valid entry (stod throws out_of_range on it).
      for (std::string cell; std::getline(ss, cell, ',');) values_.push_back(std::strtod(cell.c_str(), nullptr));
    }
  }

  std::size_t rows() const noexcept { return columns_.empty() ? 0 : values_.size() / columns_.size(); }
  std::size_t column(const std::string& name) const {
    for (std::size_t i = 0; i < columns_.size(); ++i)
      if (columns_[i] == name) return i;
    throw std::out_of_range("log has no column " + name);
  }
  double at(std::size_t row, std::size_t col) const { return values_.at(row * columns_.size() + col); }
  double at(std::size_t row, const std::string& name) const { return at(row, column(name)); }
  bool has(const std::string& name) const {
    for (const std::string& c : columns_)
      if (c == name) return true;
    return false;
  }
  /// The 3-vector in columns prefix + x|y|z + suffix (e.g. "p_", "_m": p_x_m, p_y_m, p_z_m).
  Eigen::Vector3d vec(std::size_t row, const std::string& prefix, const std::string& suffix) const {
    return {at(row, prefix + "x" + suffix), at(row, prefix + "y" + suffix), at(row, prefix + "z" + suffix)};
  }

 private:
  std::vector<std::string> columns_;
  std::vector<double> values_;
};

}  // namespace geoflight::test
