// Flight log: full-rate CSV with a leading `t_s` column, so PlotJuggler and
// pandas read it directly. Buffered; flushed on flush(), on every event of the
// event log that asks for it, and on destruction, so an error loses nothing.
// Optionally gzip-compressed as it is written (zlib streaming: the file is
// never held in memory; `zcat` or pandas read it, truncated or not).
#pragma once

#include <cstdio>
#include <string>
#include <vector>

namespace aerondt {

/// How a FlightLog is stored: plain CSV, or gzip (the same bytes, compressed).
enum class LogCompression { None, Gzip };

class FlightLog {
 public:
  /// Opens `path` and writes the header "t_s,<columns...>". Throws on failure.
  /// With Gzip every flush() ends a deflate block (Z_SYNC_FLUSH), so what was
  /// flushed reads back even if the process dies before the destructor.
  FlightLog(const std::string& path, std::vector<std::string> columns,
            LogCompression compression = LogCompression::None);
  ~FlightLog();
  FlightLog(const FlightLog&) = delete;
  FlightLog& operator=(const FlightLog&) = delete;

  /// values.size() must equal columns().size(); no allocation after warm-up.
  void row(double t_s, const std::vector<double>& values);
  void flush();
  [[nodiscard]] const std::vector<std::string>& columns() const { return columns_; }
  [[nodiscard]] std::size_t rows() const { return rows_; }

 private:
  /// Compressed: hands the buffer to zlib; `sync` ends a deflate block and
  /// writes it out (readable after a crash).
  void writeGz(bool sync);

  std::FILE* file_ = nullptr;  ///< plain
  void* gz_ = nullptr;         ///< gzFile when compressed
  std::vector<std::string> columns_;
  std::string buffer_;
  std::size_t rows_ = 0;
};

/// Event log: one JSON object per line {"t_s":..,"kind":..,"message":..}.
/// Flushed on every write (events are rare and must survive a crash).
class EventLog {
 public:
  explicit EventLog(const std::string& path);
  ~EventLog();
  EventLog(const EventLog&) = delete;
  EventLog& operator=(const EventLog&) = delete;

  void write(double t_s, const std::string& kind, const std::string& message);
  /// Extra fields as a JSON object text (already serialized), merged in.
  void writeJson(double t_s, const std::string& kind, const std::string& message,
                 const std::string& extra_json_object);

 private:
  std::FILE* file_ = nullptr;
};

}  // namespace aerondt
