#include "flight_recorder.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace aerondt::mission::detail {

namespace {
void put3(std::vector<double>& row, std::size_t& i, const Eigen::Vector3d& v) {
  row[i++] = v.x();
  row[i++] = v.y();
  row[i++] = v.z();
}
}  // namespace

Eigen::Vector3d rollPitchYaw(const Eigen::Quaterniond& qin) {
  const Eigen::Quaterniond q = qin.normalized();
  const double w = q.w(), x = q.x(), y = q.y(), z = q.z();
  const double roll = std::atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y));
  const double s = std::clamp(2.0 * (w * y - z * x), -1.0, 1.0);
  const double pitch = std::asin(s);
  const double yaw = std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
  return {roll, pitch, yaw};
}

std::vector<std::string> FlightRecorder::flightColumns() {
  return {"state",     "target_index", "px",          "py",          "pz",
          "vx",        "vy",           "vz",          "roll",        "pitch",
          "yaw",       "pd_x",         "pd_y",        "pd_z",        "pd_yaw",
          "pr_x",      "pr_y",         "pr_z",        "pr_yaw",      "fx",
          "fy",        "fz",           "bias_x",      "bias_y",      "bias_z",
          "f_normal",  "admittance",   "sp_ax",       "sp_ay",       "sp_az",
          "sp_yaw_rate", "w1",         "w2",          "w3",          "w4",
          "tip_x",     "tip_y",        "tip_z",       "ndt_valid",   "ndt_good_stable",
          "ndt_thickness_mm", "battery"};
}

std::vector<std::string> FlightRecorder::truthColumns() {
  return {"state", "px",         "py",    "pz",    "vx",       "vy",           "vz",
          "roll",  "pitch",      "yaw",   "fx",    "fy",       "fz",           "in_contact",
          "magnet_attached", "cage_collision", "thickness_truth_mm", "tip_x", "tip_y", "tip_z",
          "cage_fx", "cage_fy", "cage_fz", "cage_on_floor"};
}

const char* FlightRecorder::flightFileName(bool compressed) {
  return compressed ? "flight.csv.gz" : "flight.csv";
}

FlightRecorder::FlightRecorder(const std::string& dir, bool with_truth, bool compress_flight)
    : flight_name_(flightFileName(compress_flight)),
      flight_(std::make_unique<FlightLog>(dir + "/" + flight_name_, flightColumns(),
                                          compress_flight ? LogCompression::Gzip
                                                          : LogCompression::None)),
      row_(flightColumns().size(), 0.0) {
  if (with_truth) {
    truth_ = std::make_unique<FlightLog>(dir + "/truth.csv", truthColumns());
    truth_row_.assign(truthColumns().size(), 0.0);
  }
}

template <class F>
void FlightRecorder::guarded(std::unique_ptr<FlightLog>& log, const char* name, F&& write) {
  if (!log) return;
  try {
    write(*log);
  } catch (const std::exception& e) {
    if (error_.empty()) error_ = std::string(name) + ": " + e.what();
    log.reset();  // closed; its destructor swallows a last failed flush
  }
}

std::string FlightRecorder::takeError() { return std::exchange(error_, {}); }

void FlightRecorder::flight(double t_s, const FlightSample& s) {
  if (!flight_) return;
  std::size_t i = 0;
  const Telemetry& tel = *s.tel;
  const ControllerState& c = *s.ctrl;
  row_[i++] = s.state;
  row_[i++] = s.target_index;
  put3(row_, i, tel.pose.position);
  put3(row_, i, tel.twist.linear_world);
  put3(row_, i, rollPitchYaw(tel.pose.orientation));
  put3(row_, i, c.nominal.position);
  row_[i++] = c.nominal.yaw_rad;
  put3(row_, i, c.reference.position);
  row_[i++] = c.reference.yaw_rad;
  put3(row_, i, c.force_estimate_world);
  put3(row_, i, c.force_bias_world);
  row_[i++] = s.force_normal_n;
  row_[i++] = c.admittance_enabled ? 1.0 : 0.0;
  put3(row_, i, s.setpoint->thrust_acceleration_world);
  row_[i++] = s.setpoint->yaw_rate_radps;
  for (double w : tel.rotor_speed_radps) row_[i++] = w;
  put3(row_, i, s.tip_world);
  row_[i++] = s.ndt_valid ? 1.0 : 0.0;
  row_[i++] = s.ndt_good_stable ? 1.0 : 0.0;
  row_[i++] = s.ndt_thickness_mm;
  row_[i++] = tel.battery_fraction;
  guarded(flight_, flight_name_, [&](FlightLog& l) { l.row(t_s, row_); });
}

void FlightRecorder::truth(double t_s, int state, const GroundTruth& gt) {
  if (!truth_) return;
  std::size_t i = 0;
  truth_row_[i++] = state;
  put3(truth_row_, i, gt.pose.position);
  put3(truth_row_, i, gt.twist.linear_world);
  put3(truth_row_, i, rollPitchYaw(gt.pose.orientation));
  put3(truth_row_, i, gt.contact_force_world_n);
  truth_row_[i++] = gt.probe_in_contact ? 1.0 : 0.0;
  truth_row_[i++] = gt.magnet_attached ? 1.0 : 0.0;
  truth_row_[i++] = gt.cage_collision ? 1.0 : 0.0;
  truth_row_[i++] = gt.thickness_truth_mm;
  put3(truth_row_, i, gt.probe_tip_world);
  put3(truth_row_, i, gt.cage_force_world_n);
  truth_row_[i++] = gt.cage_on_floor ? 1.0 : 0.0;
  guarded(truth_, "truth.csv", [&](FlightLog& l) { l.row(t_s, truth_row_); });
}

void FlightRecorder::flush() {
  guarded(flight_, flight_name_, [](FlightLog& l) { l.flush(); });
  guarded(truth_, "truth.csv", [](FlightLog& l) { l.flush(); });
}

}  // namespace aerondt::mission::detail
