#include "cml_csv.hpp"

#include "aerondt/core/error.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <string_view>

namespace aerondt::target_extractor {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

bool number(std::string_view s, double& v) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && p == s.data() + s.size() && std::isfinite(v);
}

}  // namespace

std::vector<CmlPoint> readCmlCsv(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw ConfigError(path, 0, "condition-monitoring CSV does not exist");
  if (fs::is_directory(path, ec))
    throw ConfigError(path, 0, "is a directory, not a condition-monitoring CSV");
  std::ifstream in(path);
  if (!in) throw ConfigError(path, 0, "cannot open condition-monitoring CSV");
  static const char* kCols[] = {"id", "x", "y", "z", "nx", "ny", "nz"};
  std::vector<CmlPoint> out;
  std::set<std::string> ids;
  std::string raw;
  int line = 0;
  bool first_data = true;
  while (std::getline(in, raw)) {
    ++line;
    std::string_view s = trim(raw);
    if (s.empty() || s.front() == '#') continue;
    std::vector<std::string_view> f;
    for (std::size_t pos = 0;;) {
      const std::size_t comma = s.find(',', pos);
      f.push_back(trim(s.substr(pos, comma == std::string_view::npos ? std::string_view::npos : comma - pos)));
      if (comma == std::string_view::npos) break;
      pos = comma + 1;
    }
    double probe = 0;
    if (first_data && f.size() >= 2 && !number(f[1], probe)) {  // header line
      first_data = false;
      continue;
    }
    first_data = false;
    if (f.size() != 4 && f.size() != 7) {
      throw ConfigError(path, line, "expected 4 fields (id,x,y,z) or 7 (id,x,y,z,nx,ny,nz), got " +
                                        std::to_string(f.size()) + ": \"" + std::string(s) + "\"");
    }
    CmlPoint c;
    c.line = line;
    c.id = std::string(f[0]);
    if (c.id.empty()) throw ConfigError(path, line, "column id is empty");
    if (!ids.insert(c.id).second) throw ConfigError(path, line, "id \"" + c.id + "\" appears twice");
    double v[6] = {};
    for (std::size_t k = 1; k < f.size(); ++k) {
      if (!number(f[k], v[k - 1])) {
        throw ConfigError(path, line, std::string("column ") + kCols[k] + " = \"" + std::string(f[k]) +
                                          "\" is not a finite number");
      }
    }
    // The location is searched for in the scan's float k-d tree (FLANN): a
    // double that is fine here (1e39) is infinite as a float there.
    for (std::size_t k = 0; k < 3; ++k) {
      if (!(std::abs(v[k]) <= kMaxCmlCoordM)) {
        throw ConfigError(path, line, std::string("column ") + kCols[k + 1] + " = \"" +
                                          std::string(f[k + 1]) + "\" is beyond +-" +
                                          std::to_string(static_cast<long>(kMaxCmlCoordM)) +
                                          " m, farther than any scan can reach");
      }
    }
    c.position = Eigen::Vector3d(v[0], v[1], v[2]);
    if (f.size() == 7) {
      Eigen::Vector3d n(v[3], v[4], v[5]);
      const double big = n.cwiseAbs().maxCoeff();  // scaled first: 1e200 squared overflows
      if (!(big > 0)) throw ConfigError(path, line, "normal (nx,ny,nz) is a zero vector");
      n /= big;
      c.normal = n.normalized();
    }
    out.push_back(std::move(c));
  }
  if (out.empty())
    throw ConfigError(path, line, "condition-monitoring CSV holds no location (empty file?)");
  return out;
}

}  // namespace aerondt::target_extractor
