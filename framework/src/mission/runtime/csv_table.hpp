// A numeric CSV file with a header line, read column-wise (flight.csv,
// truth.csv), plain or gzip-compressed (flight.csv.gz). Missing or malformed
// files give ok = false with a reason.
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

/// Reads `path`; a gzip file (any name) is decompressed as it is read, and a
/// truncated one (the run was killed) gives the rows before the cut.
[[nodiscard]] CsvTable readCsv(const std::string& path);

/// dir/name if it exists, else dir/name.gz if that exists (`aerondt run
/// --log-compress`), else dir/name (for readCsv's "cannot open").
[[nodiscard]] std::string logPath(const std::string& dir, const std::string& name);

}  // namespace aerondt::mission::detail
