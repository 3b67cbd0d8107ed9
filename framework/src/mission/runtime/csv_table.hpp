// A numeric CSV file with a header line, read column-wise (flight.csv,
// truth.csv). Missing or malformed files give ok = false with a reason.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace aerondt::mission::detail {

struct CsvTable {
  bool ok = false;
  std::string reason;
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;

  [[nodiscard]] std::size_t rows() const { return columns.empty() ? 0 : columns.front().size(); }
  [[nodiscard]] bool has(const std::string& name) const;
  /// The column or an empty vector.
  [[nodiscard]] const std::vector<double>& col(const std::string& name) const;
};

[[nodiscard]] CsvTable readCsv(const std::string& path);

}  // namespace aerondt::mission::detail
