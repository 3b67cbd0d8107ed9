#include "pcd_header.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace aerondt::octomap_ingest {
namespace {

bool parseCount(const std::string& s, std::size_t& out) {
  if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos) return false;
  if (s.size() > 15) return false;  // > 1e15 points is not a point cloud
  out = static_cast<std::size_t>(std::stoull(s));
  return true;
}

PcdCheck fail(std::string why) {
  PcdCheck c;
  c.reason = std::move(why);
  return c;
}

}  // namespace

PcdCheck checkPcd(const std::string& path) {
  std::error_code ec;
  const auto file_bytes = std::filesystem::file_size(path, ec);
  if (ec) return fail("cannot read its size (" + ec.message() + ")");
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail("cannot be opened");

  PcdCheck c;
  PcdHeader& h = c.header;
  std::vector<std::size_t> sizes, counts;
  std::size_t width = 0, height = 1;
  bool have_points = false, have_width = false;
  std::string line;
  std::size_t header_lines = 0;
  while (std::getline(in, line)) {
    if (++header_lines > 64) return fail("no DATA line in the first 64 lines: not a PCD header");
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    std::vector<std::string> values;
    for (std::string v; ls >> v;) values.push_back(v);
    auto counts_of = [&](std::vector<std::size_t>& out) {
      out.clear();
      for (const auto& v : values) {
        std::size_t n = 0;
        if (!parseCount(v, n)) return false;
        out.push_back(n);
      }
      return true;
    };
    if (key == "FIELDS") {
      h.fields = values;
    } else if (key == "SIZE") {
      if (!counts_of(sizes)) return fail("corrupt header: bad SIZE line '" + line + "'");
    } else if (key == "COUNT") {
      if (!counts_of(counts)) return fail("corrupt header: bad COUNT line '" + line + "'");
    } else if (key == "WIDTH") {
      if (values.size() != 1 || !parseCount(values[0], width))
        return fail("corrupt header: bad WIDTH line '" + line + "'");
      have_width = true;
    } else if (key == "HEIGHT") {
      if (values.size() != 1 || !parseCount(values[0], height))
        return fail("corrupt header: bad HEIGHT line '" + line + "'");
    } else if (key == "POINTS") {
      if (values.size() != 1 || !parseCount(values[0], h.points))
        return fail("corrupt header: bad POINTS line '" + line + "'");
      have_points = true;
    } else if (key == "DATA") {
      if (values.size() != 1) return fail("corrupt header: bad DATA line '" + line + "'");
      h.data = values[0];
      break;
    } else if (key != "VERSION" && key != "TYPE" && key != "VIEWPOINT") {
      return fail("corrupt header: unknown line '" + line.substr(0, 60) + "'");
    }
  }
  if (h.data.empty()) return fail("no DATA line: not a PCD file or header truncated");
  if (h.fields.empty()) return fail("corrupt header: no FIELDS line");
  if (sizes.size() != h.fields.size())
    return fail("corrupt header: " + std::to_string(h.fields.size()) + " FIELDS but " +
                std::to_string(sizes.size()) + " SIZE entries");
  if (counts.empty()) counts.assign(h.fields.size(), 1);
  if (counts.size() != h.fields.size()) return fail("corrupt header: COUNT does not match FIELDS");
  for (const char* f : {"x", "y", "z"}) {
    if (std::find(h.fields.begin(), h.fields.end(), f) == h.fields.end())
      return fail(std::string("has no '") + f + "' field (fields: " + [&] {
        std::string s;
        for (const auto& x : h.fields) s += (s.empty() ? "" : " ") + x;
        return s;
      }() + ")");
  }
  if (!have_points) {
    if (!have_width) return fail("corrupt header: neither POINTS nor WIDTH");
    h.points = width * height;
  }
  if (have_width && width * height != h.points)
    return fail("corrupt header: WIDTH*HEIGHT = " + std::to_string(width * height) +
                " but POINTS = " + std::to_string(h.points));
  for (std::size_t i = 0; i < sizes.size(); ++i) h.point_bytes += sizes[i] * counts[i];
  if (h.points == 0) return fail("is empty: the header declares 0 points");

  const auto data_offset = static_cast<std::uint64_t>(in.tellg());
  const std::uint64_t data_bytes = file_bytes > data_offset ? file_bytes - data_offset : 0;
  const std::uint64_t expected = std::uint64_t(h.points) * h.point_bytes;
  if (h.data == "binary") {
    if (data_bytes < expected)
      return fail("is truncated: the header declares " + std::to_string(h.points) + " points (" +
                  std::to_string(expected) + " bytes of binary data) but only " +
                  std::to_string(data_bytes) + " bytes follow the header");
  } else if (h.data == "binary_compressed") {
    std::uint32_t sz[2] = {0, 0};
    if (data_bytes < 8 || !in.read(reinterpret_cast<char*>(sz), 8))
      return fail("is truncated: no compressed block after the header");
    if (sz[1] != expected)
      return fail("is corrupt: the compressed block unpacks to " + std::to_string(sz[1]) +
                  " bytes but the header declares " + std::to_string(h.points) + " points (" +
                  std::to_string(expected) + " bytes)");
    if (data_bytes - 8 < sz[0])
      return fail("is truncated: the compressed block has " + std::to_string(sz[0]) +
                  " bytes but only " + std::to_string(data_bytes - 8) + " follow");
  } else if (h.data == "ascii") {
    std::size_t lines = 0;
    bool in_line = false;
    char buf[1 << 16];
    while (in.read(buf, sizeof buf) || in.gcount() > 0) {
      const auto n = static_cast<std::size_t>(in.gcount());
      for (std::size_t i = 0; i < n; ++i) {
        const char ch = buf[i];
        if (ch == '\n') {
          if (in_line) ++lines;
          in_line = false;
        } else if (ch != ' ' && ch != '\t' && ch != '\r') {
          in_line = true;
        }
      }
      if (n < sizeof buf) break;
    }
    if (in_line) ++lines;
    if (lines < h.points)
      return fail("is truncated: the header declares " + std::to_string(h.points) +
                  " points but only " + std::to_string(lines) + " data lines follow");
  } else {
    return fail("has an unknown DATA encoding '" + h.data + "'");
  }
  c.ok = true;
  return c;
}

}  // namespace aerondt::octomap_ingest
