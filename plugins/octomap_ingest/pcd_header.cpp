#include "pcd_header.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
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
  std::size_t header_lines = 0;  // keyword lines: comments do not count
  std::size_t line_no = 0;       // of the file, for messages
  while (std::getline(in, line)) {
    ++line_no;
    if (line.size() > 4096) return fail("line " + std::to_string(line_no) + " is " +
                                        std::to_string(line.size()) +
                                        " bytes long before any DATA line: not a PCD header");
    if (!line.empty() && line.back() == '\r') line.pop_back();
    // PCL skips comment and blank lines however many there are; a bound on
    // them keeps a binary file without newlines from being read as a header.
    if (line.empty() || line[0] == '#') {
      if (line_no > 100000) return fail("no DATA line in the first 100000 lines: not a PCD header");
      continue;
    }
    if (++header_lines > 64) return fail("no DATA line in the first 64 header lines: not a PCD header");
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
    } else if (key == "VIEWPOINT") {
      const std::string at = "line " + std::to_string(line_no) + ": ";
      if (values.size() != 7)
        return fail(at + "VIEWPOINT needs 7 numbers (tx ty tz qw qx qy qz), got " +
                    std::to_string(values.size()) + ": '" + line.substr(0, 80) + "'");
      for (std::size_t k = 0; k < 7; ++k) {
        const char* b = values[k].c_str();
        char* e = nullptr;
        const double v = std::strtod(b, &e);
        if (e == b || *e != '\0' || !std::isfinite(v))
          return fail(at + "VIEWPOINT value " + std::to_string(k + 1) + " '" + values[k] +
                      "' is not a finite number");
        h.viewpoint[k] = v;
      }
      const double qn = std::sqrt(h.viewpoint[3] * h.viewpoint[3] + h.viewpoint[4] * h.viewpoint[4] +
                                  h.viewpoint[5] * h.viewpoint[5] + h.viewpoint[6] * h.viewpoint[6]);
      if (!(qn > 1e-6) || !std::isfinite(qn))
        return fail(at + "VIEWPOINT orientation quaternion is zero");
      h.has_viewpoint = true;
    } else if (key != "VERSION" && key != "TYPE") {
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
    // Every row needs a value per field element: PCL turns missing ones into
    // zeros without a word, so a short row would become a point at 0.
    std::size_t values_per_row = 0;
    for (std::size_t n : counts) values_per_row += n;
    std::size_t rows = 0, tokens = 0;
    bool in_token = false;
    char buf[1 << 16];
    // A line of the file ended (line_no is its number): false if it is a short row.
    auto row_ok = [&] {
      if (tokens == 0) return true;  // blank line
      ++rows;
      const bool ok = rows > h.points || tokens >= values_per_row;
      if (ok) tokens = 0;
      return ok;
    };
    auto short_row = [&] {
      std::string fields;
      for (const auto& x : h.fields) fields += " " + x;
      return fail("line " + std::to_string(line_no) + ": ASCII row " + std::to_string(rows) +
                  " has " + std::to_string(tokens) + " values but the header declares " +
                  std::to_string(values_per_row) + " per point (FIELDS" + fields + ")");
    };
    while (in.read(buf, sizeof buf) || in.gcount() > 0) {
      const auto n = static_cast<std::size_t>(in.gcount());
      for (std::size_t i = 0; i < n; ++i) {
        const char ch = buf[i];
        if (ch == '\n') {
          if (in_token) ++tokens;
          in_token = false;
          ++line_no;
          if (!row_ok()) return short_row();
        } else if (ch == ' ' || ch == '\t' || ch == '\r') {
          if (in_token) ++tokens;
          in_token = false;
        } else {
          in_token = true;
        }
      }
      if (n < sizeof buf) break;
    }
    if (in_token) ++tokens;
    if (tokens > 0) {  // the file ends inside a row: cut off, not short
      ++line_no;
      if (!row_ok())
        return fail("is truncated: it ends inside row " + std::to_string(rows) + " (line " +
                    std::to_string(line_no) + ", " + std::to_string(tokens) + " of " +
                    std::to_string(values_per_row) + " values) of the " +
                    std::to_string(h.points) + " points the header declares");
    }
    if (rows < h.points)
      return fail("is truncated: the header declares " + std::to_string(h.points) +
                  " points but only " + std::to_string(rows) + " data lines follow");
  } else {
    return fail("has an unknown DATA encoding '" + h.data + "'");
  }
  c.ok = true;
  return c;
}

}  // namespace aerondt::octomap_ingest
