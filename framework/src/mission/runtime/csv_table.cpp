#include "csv_table.hpp"

#include <zlib.h>

#include <cstdlib>
#include <filesystem>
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

namespace {

/// Lines of a plain or gzip file (zlib reads a plain file as it is).
class GzLines {
 public:
  explicit GzLines(const std::string& path) : gz_(gzopen(path.c_str(), "rb")) {
    if (gz_ != nullptr) gzbuffer(gz_, 1U << 17);
  }
  ~GzLines() {
    if (gz_ != nullptr) gzclose(gz_);
  }
  GzLines(const GzLines&) = delete;
  GzLines& operator=(const GzLines&) = delete;
  [[nodiscard]] bool ok() const { return gz_ != nullptr; }
  /// The next line without its '\n'; false at the end (or where a truncated
  /// file stops).
  bool next(std::string& line) {
    line.clear();
    for (;;) {
      if (gzgets(gz_, buf_, sizeof(buf_)) == nullptr) return !line.empty();
      line += buf_;
      if (!line.empty() && line.back() == '\n') {
        line.pop_back();
        return true;
      }
    }
  }

 private:
  gzFile gz_;
  char buf_[8192];
};

}  // namespace

std::string logPath(const std::string& dir, const std::string& name) {
  std::error_code ec;
  const std::string plain = dir + "/" + name;
  if (std::filesystem::exists(plain, ec)) return plain;
  if (std::filesystem::exists(plain + ".gz", ec)) return plain + ".gz";
  return plain;
}

CsvTable readCsv(const std::string& path) {
  CsvTable t;
  std::error_code ec;
  GzLines in(path);
  if (!std::filesystem::is_regular_file(path, ec) || !in.ok()) {
    t.reason = "cannot open " + path;
    return t;
  }
  std::string line;
  if (!in.next(line)) {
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
  while (in.next(line)) {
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
