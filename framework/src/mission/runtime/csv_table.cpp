#include "csv_table.hpp"

#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>

namespace aerondt::mission::detail {

bool CsvTable::has(const std::string& name) const {
  for (const auto& n : names)
    if (n == name) return true;
  return false;
}

const std::vector<double>& CsvTable::col(const std::string& name) const {
  static const std::vector<double> empty;
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return columns[i];
  return empty;
}

CsvTable readCsv(const std::string& path) {
  CsvTable t;
  std::ifstream in(path);
  if (!in) {
    t.reason = "cannot open " + path;
    return t;
  }
  std::string line;
  if (!std::getline(in, line)) {
    t.reason = path + ": empty file";
    return t;
  }
  {
    std::stringstream s(line);
    std::string name;
    while (std::getline(s, name, ',')) {
      if (!name.empty() && name.back() == '\r') name.pop_back();
      t.names.push_back(name);
    }
  }
  t.columns.assign(t.names.size(), {});
  std::size_t lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty()) continue;
    const char* p = line.c_str();
    for (std::size_t c = 0; c < t.names.size(); ++c) {
      char* end = nullptr;
      double v = std::strtod(p, &end);
      if (end == p) v = std::numeric_limits<double>::quiet_NaN();  // empty field
      t.columns[c].push_back(v);
      p = end;
      while (*p && *p != ',') ++p;
      if (*p == ',') ++p;
      else if (c + 1 < t.names.size()) {
        // Short last line (the run died mid-write): drop it.
        for (std::size_t k = 0; k <= c; ++k) t.columns[k].pop_back();
        break;
      }
    }
  }
  t.ok = true;
  return t;
}

}  // namespace aerondt::mission::detail
