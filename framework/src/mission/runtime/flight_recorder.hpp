// The runtime's CSV logs: flight.csv (what the vehicle and the controller
// knew: odometry, p_d, p_r, force estimate and bias, setpoint, rotor speeds,
// state, NDT flags) and truth.csv (simulator ground truth, a separate file,
// never read by control). Column names are the contract with metrics.cpp and
// tools/plot_experiment.py.
#pragma once

#include "aerondt/core/types.hpp"
#include "aerondt/interfaces/interaction_controller.hpp"
#include "aerondt/log/flight_log.hpp"

#include <memory>
#include <string>
#include <vector>

namespace aerondt::mission::detail {

/// Everything one flight.csv row is made of.
struct FlightSample {
  int state = 1;
  int target_index = -1;
  const Telemetry* tel = nullptr;
  const ControllerState* ctrl = nullptr;
  const Setpoint* setpoint = nullptr;
  Eigen::Vector3d tip_world = Eigen::Vector3d::Zero();
  double force_normal_n = 0.0;  ///< NaN without a target
  bool ndt_valid = false;
  bool ndt_good_stable = false;
  double ndt_thickness_mm = 0.0;
};

/// A log that cannot be written stops on its own: the other goes on (a
/// failed flight.csv keeps truth.csv, and the reverse). Never throws after
/// construction; takeError() hands each failure over once.
class FlightRecorder {
 public:
  /// Opens dir/flight.csv (dir/flight.csv.gz if `compress_flight`, the same
  /// bytes gzip-compressed as they are written) and, if `with_truth`,
  /// dir/truth.csv (never compressed). The files are completed (a .gz's
  /// trailer written) by the destructor, also after a write failed.
  FlightRecorder(const std::string& dir, bool with_truth, bool compress_flight = false);
  /// The flight log's file name: "flight.csv" or "flight.csv.gz".
  [[nodiscard]] static const char* flightFileName(bool compressed);
  void flight(double t_s, const FlightSample& s);
  void truth(double t_s, int state, const GroundTruth& gt);
  void flush();
  /// The first failure not yet taken ("flight.csv: <why>", "flight.csv.gz:
  /// <why>"), or "".
  [[nodiscard]] std::string takeError();

  [[nodiscard]] static std::vector<std::string> flightColumns();
  [[nodiscard]] static std::vector<std::string> truthColumns();

 private:
  /// Runs `write` on `log` unless it failed before; a failure closes it.
  template <class F> void guarded(std::unique_ptr<FlightLog>& log, const char* name, F&& write);

  const char* flight_name_;
  std::unique_ptr<FlightLog> flight_;
  std::unique_ptr<FlightLog> truth_;
  std::string error_;
  std::vector<double> row_;
  std::vector<double> truth_row_;
};

/// Roll, pitch, yaw (ZYX) of a rotation.
[[nodiscard]] Eigen::Vector3d rollPitchYaw(const Eigen::Quaterniond& q);

}  // namespace aerondt::mission::detail
