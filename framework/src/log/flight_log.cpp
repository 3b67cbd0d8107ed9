// Flight log: CSV rows formatted into one reserved buffer (no allocation per
// row once it has grown to its working size) and written out in large
// chunks; flush() and the destructor push everything to the OS. Compressed,
// the same chunks go through zlib's gzwrite (streaming, level 1: a quarter
// of level 6's CPU for 11% more bytes; the log is written in the control loop).
#include "aerondt/log/flight_log.hpp"

#include "aerondt/core/error.hpp"

#include <fmt/format.h>
#include <zlib.h>

#include <cerrno>
#include <cstring>
#include <iterator>
#include <set>
#include <stdexcept>

namespace aerondt {

namespace {
constexpr std::size_t kFlushBytes = 64 * 1024;

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + '"';
}
}  // namespace

FlightLog::FlightLog(const std::string& path, std::vector<std::string> columns,
                     LogCompression compression)
    : columns_(std::move(columns)) {
  std::set<std::string> seen{"t_s"};
  for (const auto& c : columns_) {
    AERONDT_THROW_UNLESS(!c.empty(), "flight log", path, "has an empty column name");
    AERONDT_THROW_UNLESS(seen.insert(c).second, "flight log", path, "duplicate column", c);
  }
  if (compression == LogCompression::Gzip) {
    errno = 0;
    gzFile gz = gzopen(path.c_str(), "wb1");
    if (gz == nullptr) {
      throw std::runtime_error("cannot open flight log '" + path + "': " +
                               (errno != 0 ? std::strerror(errno) : "zlib could not start"));
    }
    gzbuffer(gz, 1U << 17);
    gz_ = gz;
  } else {
    file_ = std::fopen(path.c_str(), "w");
    if (file_ == nullptr) {
      throw std::runtime_error("cannot open flight log '" + path + "': " + std::strerror(errno));
    }
  }
  // Room for a full chunk plus one worst-case row (25 chars per number).
  buffer_.reserve(kFlushBytes + 32 * (columns_.size() + 1) + 64);
  buffer_ += "t_s";
  for (const auto& c : columns_) {
    buffer_ += ',';
    buffer_ += csvField(c);
  }
  buffer_ += '\n';
  flush();
}

FlightLog::~FlightLog() {
  try {
    flush();
  } catch (...) {
    // Nothing sensible to do in a destructor; the file is closed anyway.
  }
  if (gz_ != nullptr) gzclose(static_cast<gzFile>(gz_));  // writes the gzip trailer
  if (file_ != nullptr) std::fclose(file_);
}

void FlightLog::row(double t_s, const std::vector<double>& values) {
  AERONDT_THROW_UNLESS(values.size() == columns_.size(), "flight log row values", values.size(),
                       "columns", columns_.size());
  // Shortest representation that reads back to the same double.
  auto out = std::back_inserter(buffer_);
  fmt::format_to(out, "{}", t_s);
  for (double v : values) fmt::format_to(out, ",{}", v);
  buffer_ += '\n';
  ++rows_;
  if (buffer_.size() >= kFlushBytes) {
    if (gz_ != nullptr) writeGz(false);  // compressed: a block ends only on flush()
    else flush();
  }
}

namespace {
std::string gzWhy(gzFile gz) {
  int code = Z_OK;
  const char* msg = gzerror(gz, &code);
  if (code == Z_ERRNO) return std::strerror(errno);
  return msg != nullptr && *msg != '\0' ? msg : "zlib error";
}
}  // namespace

void FlightLog::writeGz(bool sync) {
  auto* gz = static_cast<gzFile>(gz_);
  if (!buffer_.empty()) {
    const int n = gzwrite(gz, buffer_.data(), static_cast<unsigned>(buffer_.size()));
    if (n > 0) buffer_.erase(0, static_cast<std::size_t>(n));  // keeps capacity
    if (n <= 0 || !buffer_.empty()) throw std::runtime_error("flight log write failed: " + gzWhy(gz));
  }
  if (sync && gzflush(gz, Z_SYNC_FLUSH) != Z_OK) {
    throw std::runtime_error("flight log flush failed: " + gzWhy(gz));
  }
}

void FlightLog::flush() {
  if (gz_ != nullptr) {
    writeGz(true);
    return;
  }
  if (file_ == nullptr) return;
  if (!buffer_.empty()) {
    const std::size_t n = std::fwrite(buffer_.data(), 1, buffer_.size(), file_);
    if (n != buffer_.size()) {
      buffer_.erase(0, n);  // keep what did not make it, so a retry can write it
      throw std::runtime_error(std::string("flight log write failed: ") + std::strerror(errno));
    }
    buffer_.clear();  // keeps capacity
  }
  if (std::fflush(file_) != 0) {
    throw std::runtime_error(std::string("flight log flush failed: ") + std::strerror(errno));
  }
}

}  // namespace aerondt
