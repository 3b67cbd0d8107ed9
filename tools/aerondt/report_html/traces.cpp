// Per-target traces from the flight log. The log is large (136 MB for the
// plant survey at 200 Hz), so it is streamed once: only t_s is parsed on a
// row outside every target's window. truth.csv (simulation) is read
// alongside, matched by time: at the default rate it has a row for every
// flight.csv row; a flight log at another rate (`aerondt run --log-rate`)
// takes the newest truth row at or before each of its rows (truth is kept at
// 200 Hz). It is dropped if it runs out or goes back in time.
#include "report_html/report_html.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>

#if AERONDT_REPORT_HTML_ZLIB
#include <zlib.h>
#endif

namespace aerondt::report_html {

namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Lines of a text file, plain or (with zlib) gzip-compressed.
class LineReader {
 public:
  explicit LineReader(const std::string& path) {
#if AERONDT_REPORT_HTML_ZLIB
    gz_ = gzopen(path.c_str(), "rb");  // reads plain files as they are
    if (gz_ != nullptr) gzbuffer(gz_, 1 << 17);
#else
    f_ = std::fopen(path.c_str(), "rb");
#endif
  }
  ~LineReader() {
#if AERONDT_REPORT_HTML_ZLIB
    if (gz_ != nullptr) gzclose(gz_);
#else
    if (f_ != nullptr) std::fclose(f_);
#endif
  }
  LineReader(const LineReader&) = delete;
  LineReader& operator=(const LineReader&) = delete;
  [[nodiscard]] bool ok() const {
#if AERONDT_REPORT_HTML_ZLIB
    return gz_ != nullptr;
#else
    return f_ != nullptr;
#endif
  }
  /// The next line without its end; false at the end of the file.
  bool next(std::string_view& line) {
    for (;;) {
      const char* nl = static_cast<const char*>(
          std::memchr(buf_.data() + pos_, '\n', end_ - pos_));
      if (nl != nullptr) {
        line = std::string_view(buf_.data() + pos_, nl - (buf_.data() + pos_));
        pos_ = static_cast<std::size_t>(nl - buf_.data()) + 1;
        return true;
      }
      if (eof_) {
        if (pos_ < end_) {
          line = std::string_view(buf_.data() + pos_, end_ - pos_);
          pos_ = end_;
          return true;
        }
        return false;
      }
      // Keep the partial line, refill behind it.
      std::memmove(buf_.data(), buf_.data() + pos_, end_ - pos_);
      end_ -= pos_;
      pos_ = 0;
      if (end_ == buf_.size()) buf_.resize(buf_.size() * 2);
      const std::size_t want = buf_.size() - end_;
#if AERONDT_REPORT_HTML_ZLIB
      const int got = gzread(gz_, buf_.data() + end_, static_cast<unsigned>(want));
      if (got <= 0) eof_ = true;
      else end_ += static_cast<std::size_t>(got);
#else
      const std::size_t got = std::fread(buf_.data() + end_, 1, want, f_);
      if (got == 0) eof_ = true;
      end_ += got;
#endif
    }
  }

 private:
#if AERONDT_REPORT_HTML_ZLIB
  gzFile gz_ = nullptr;
#else
  std::FILE* f_ = nullptr;
#endif
  std::vector<char> buf_ = std::vector<char>(1 << 20);
  std::size_t pos_ = 0, end_ = 0;
  bool eof_ = false;
};

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= line.size(); ++i) {
    if (i == line.size() || line[i] == ',') {
      std::string_view f = line.substr(start, i - start);
      if (!f.empty() && f.back() == '\r') f.remove_suffix(1);
      out.push_back(f);
      start = i + 1;
    }
  }
  return out;
}

int column(const std::vector<std::string_view>& header, std::string_view name) {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  return -1;
}

double num(const std::vector<std::string_view>& f, int col) {
  if (col < 0 || static_cast<std::size_t>(col) >= f.size() || f[col].empty()) return kNaN;
  // Fields are short; copy to a terminated buffer for strtod.
  char tmp[64];
  const std::size_t n = std::min(f[col].size(), sizeof(tmp) - 1);
  std::memcpy(tmp, f[col].data(), n);
  tmp[n] = '\0';
  char* endp = nullptr;
  const double v = std::strtod(tmp, &endp);
  return endp == tmp ? kNaN : v;
}

double leadingTime(std::string_view line) {
  char tmp[40];
  const std::size_t comma = line.find(',');
  const std::size_t n = std::min(comma == std::string_view::npos ? line.size() : comma, sizeof(tmp) - 1);
  std::memcpy(tmp, line.data(), n);
  tmp[n] = '\0';
  char* endp = nullptr;
  const double v = std::strtod(tmp, &endp);
  return endp == tmp ? kNaN : v;
}

template <class T>
void keepIndices(std::vector<T>& v, const std::vector<std::size_t>& idx) {
  if (v.empty()) return;
  std::vector<T> out;
  out.reserve(idx.size());
  for (std::size_t i : idx) out.push_back(v[i]);
  v = std::move(out);
}

void decimate(Trace& tr, std::size_t max_points) {
  const std::size_t n = tr.t_s.size();
  tr.rows_in = n;
  if (n <= max_points || max_points < 2) return;
  std::vector<std::size_t> idx;
  idx.reserve(max_points);
  for (std::size_t i = 0; i < max_points; ++i)
    idx.push_back(static_cast<std::size_t>(std::llround(static_cast<double>(i) * (n - 1) / (max_points - 1))));
  keepIndices(tr.t_s, idx);
  keepIndices(tr.force_n, idx);
  keepIndices(tr.force_truth_n, idx);
  keepIndices(tr.state, idx);
  keepIndices(tr.ndt_mm, idx);
  keepIndices(tr.good_stable, idx);
}

std::string findLog(const std::string& dir, const char* name) {
  const fs::path plain = fs::path(dir) / name;
  std::error_code ec;
  if (fs::is_regular_file(plain, ec)) return plain.string();
#if AERONDT_REPORT_HTML_ZLIB
  const fs::path gz = fs::path(dir) / (std::string(name) + ".gz");
  if (fs::is_regular_file(gz, ec)) return gz.string();
#endif
  return {};
}

}  // namespace

double readTraces(const std::string& log_dir, const std::map<std::string, Window>& windows,
                  std::size_t max_points, std::map<std::string, Trace>& traces,
                  std::string& error) {
  const std::string flight_path = findLog(log_dir, "flight.csv");
  if (flight_path.empty()) {
    error = "no flight.csv in " + log_dir;
    return -1.0;
  }
  LineReader flight(flight_path);
  if (!flight.ok()) {
    error = "cannot read " + flight_path;
    return -1.0;
  }
  std::string_view line;
  if (!flight.next(line)) {
    error = flight_path + " is empty";
    return -1.0;
  }
  const std::string header_text(line);
  const auto header = split(header_text);
  const int c_t = column(header, "t_s"), c_state = column(header, "state"),
            c_f = column(header, "f_normal"), c_valid = column(header, "ndt_valid"),
            c_good = column(header, "ndt_good_stable"), c_ndt = column(header, "ndt_thickness_mm");
  if (c_t != 0) {
    error = flight_path + ": the first column is not t_s";
    return -1.0;
  }

  // Simulator truth beside it, row for row.
  std::unique_ptr<LineReader> truth;
  int tc_fx = -1, tc_fy = -1, tc_fz = -1;
  if (const std::string tp = findLog(log_dir, "truth.csv"); !tp.empty()) {
    truth = std::make_unique<LineReader>(tp);
    std::string_view th;
    if (truth->ok() && truth->next(th)) {
      const std::string tht(th);
      const auto thh = split(tht);
      tc_fx = column(thh, "fx"), tc_fy = column(thh, "fy"), tc_fz = column(thh, "fz");
      if (column(thh, "t_s") != 0 || tc_fx < 0 || tc_fy < 0 || tc_fz < 0) truth.reset();
    } else {
      truth.reset();
    }
  }

  struct Win {
    double start, end;
    Eigen::Vector3d n;
    Trace* trace;
  };
  std::vector<Win> wins;
  for (const auto& [id, w] : windows) {
    if (!(w.end_s >= w.start_s)) continue;
    Trace& tr = traces[id];
    tr = Trace{};
    wins.push_back({w.start_s, w.end_s, w.normal.normalized(), &tr});
  }
  std::sort(wins.begin(), wins.end(), [](const Win& a, const Win& b) { return a.start < b.start; });
  std::vector<const Win*> active;
  std::size_t next = 0;
  bool truth_ok = truth != nullptr;

  double last_t = -1.0;
  // The newest truth row read (`held`, at held_t) and the one after it
  // (`ahead`, at ahead_t), read but not yet reached by the flight log.
  std::string held, ahead;
  double held_t = kNaN, ahead_t = kNaN;
  bool have_ahead = false;
  const auto readAhead = [&]() {
    std::string_view tl;
    while (truth->next(tl)) {
      if (tl.empty()) continue;
      ahead.assign(tl);
      ahead_t = leadingTime(tl);
      if (!std::isfinite(ahead_t) || (std::isfinite(held_t) && ahead_t < held_t)) return false;
      have_ahead = true;
      return true;
    }
    have_ahead = false;
    return true;  // its end: the last row is held
  };
  while (flight.next(line)) {
    if (line.empty()) continue;
    const double t = leadingTime(line);
    if (!std::isfinite(t)) continue;
    bool have_truth = false;
    if (truth_ok) {
      if (!have_ahead && !std::isfinite(held_t) && !readAhead()) truth_ok = false;
      while (truth_ok && have_ahead && ahead_t <= t + 1e-9) {
        held.swap(ahead);
        held_t = ahead_t;
        if (!readAhead()) truth_ok = false;
      }
      // Truth of this instant, or at most 5 ms (one 200 Hz row) older.
      have_truth = truth_ok && std::isfinite(held_t) && t - held_t <= 5e-3 + 1e-9;
      if (truth_ok && !have_truth && std::isfinite(held_t) && !have_ahead) truth_ok = false;  // ran out
    }
    last_t = t;
    while (next < wins.size() && wins[next].start <= t) active.push_back(&wins[next++]);
    active.erase(std::remove_if(active.begin(), active.end(), [t](const Win* w) { return w->end < t; }),
                 active.end());
    if (active.empty()) continue;
    const auto f = split(line);
    std::vector<std::string_view> tf;
    if (have_truth && truth_ok) tf = split(held);
    const double valid = num(f, c_valid);
    for (const Win* w : active) {
      Trace& tr = *w->trace;
      tr.t_s.push_back(t);
      tr.force_n.push_back(num(f, c_f));
      tr.state.push_back(static_cast<int>(std::lround(std::isfinite(num(f, c_state)) ? num(f, c_state) : 0.0)));
      tr.ndt_mm.push_back(valid > 0.5 ? num(f, c_ndt) : kNaN);
      tr.good_stable.push_back(num(f, c_good) > 0.5 ? 1 : 0);
      if (truth_ok && !tf.empty()) {
        const Eigen::Vector3d ft(num(tf, tc_fx), num(tf, tc_fy), num(tf, tc_fz));
        tr.force_truth_n.push_back(ft.dot(w->n));
      }
    }
  }
  for (auto& w : wins) {
    Trace& tr = *w.trace;
    if (!truth_ok || tr.force_truth_n.size() != tr.t_s.size()) tr.force_truth_n.clear();
    decimate(tr, max_points);
  }
  return last_t;
}

}  // namespace aerondt::report_html
