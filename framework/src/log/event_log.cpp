// Event log: JSON lines, one object per event, flushed on every write so the
// last events before a crash are on disk.
#include "aerondt/log/flight_log.hpp"

#include "aerondt/core/error.hpp"

#include <nlohmann/json.hpp>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace aerondt {

namespace {
void writeLine(std::FILE* f, const nlohmann::ordered_json& j) {
  // replace: a message with invalid UTF-8 must not make logging throw.
  std::string line = j.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
  line += '\n';
  if (std::fwrite(line.data(), 1, line.size(), f) != line.size() || std::fflush(f) != 0) {
    throw std::runtime_error(std::string("event log write failed: ") + std::strerror(errno));
  }
}
}  // namespace

EventLog::EventLog(const std::string& path) {
  file_ = std::fopen(path.c_str(), "w");
  if (file_ == nullptr) {
    throw std::runtime_error("cannot open event log '" + path + "': " + std::strerror(errno));
  }
}

EventLog::~EventLog() {
  std::fclose(file_);
}

void EventLog::write(double t_s, const std::string& kind, const std::string& message) {
  nlohmann::ordered_json j;
  j["t_s"] = t_s;
  j["kind"] = kind;
  j["message"] = message;
  writeLine(file_, j);
}

void EventLog::writeJson(double t_s, const std::string& kind, const std::string& message,
                         const std::string& extra_json_object) {
  nlohmann::ordered_json j;
  j["t_s"] = t_s;
  j["kind"] = kind;
  j["message"] = message;
  if (!extra_json_object.empty()) {
    nlohmann::ordered_json extra = nlohmann::ordered_json::parse(extra_json_object, nullptr, false);
    AERONDT_THROW_UNLESS(!extra.is_discarded() && extra.is_object(),
                         "event log: extra fields are not a JSON object:", extra_json_object);
    // The standard fields win over extras of the same name.
    for (auto it = extra.begin(); it != extra.end(); ++it) {
      if (!j.contains(it.key())) j[it.key()] = it.value();
    }
  }
  writeLine(file_, j);
}

}  // namespace aerondt
