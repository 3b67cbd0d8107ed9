// Experiment metrics from a run's output directory (flight.csv, truth.csv,
// events.jsonl written by VehicleRuntime): the figures of the paper's
// evaluation (RMSE of p_r - p over the procedure, yz contact error, contact
// force mean/std, good-and-stable share, thickness vs truth, detach
// re-convergence) per target and overall, written as metrics.json.
//
//   auto m = aerondt::mission::writeMetrics(out_dir);   // after the run
//   if (!m.ok()) std::cerr << m.status.toString();
#pragma once

#include "aerondt/core/status.hpp"

#include <Eigen/Core>

#include <limits>
#include <string>
#include <vector>

namespace aerondt::mission {

struct MetricsOptions {
  double reconverge_threshold_m = 0.05;  ///< issue 4: "tracking error back under 5 cm"
};

/// One inspected target. NaN where a figure does not apply (no contact, no truth).
struct TargetMetrics {
  int index = -1;
  std::string id;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();
  std::string outcome;          ///< "measured" or a failure code (no_contact, stuck, ...)
  std::string outcome_detail;   ///< full failure reason
  double measure_duration_s = 0.0;
  double contact_yz_error_m = 0.0;      ///< mean tangent-plane error of the probe tip (odometry)
  double contact_yz_error_max_m = 0.0;
  double measure_force_mean_n = 0.0;    ///< force estimate along the normal, Measure state
  double measure_force_std_n = 0.0;
  double measure_force_p2p_n = 0.0;     ///< peak to peak: oscillation indicator
  double measure_force_truth_mean_n = 0.0;  ///< simulator's contact force along the normal
  double measure_force_truth_std_n = 0.0;   ///< ... its std: what the probe felt (NaN without truth)
  double good_stable_fraction = 0.0;    ///< share of the Measure state with a good+stable reading
  double thickness_mm = 0.0;
  double thickness_truth_mm = 0.0;
  double detach_reconverge_s = 0.0;     ///< magnet release (truth) -> |p_r - p| < threshold
  double detach_twist_deg = 0.0;        ///< largest |yaw - yaw at Detach start| flown in Detach (odometry)
  double max_force_n = 0.0;             ///< max |f_est| while this target was active
  double max_force_truth_n = 0.0;
};

struct ExperimentMetrics {
  /// Why the metrics could not be computed: IoError (a file is missing or
  /// unreadable), InvalidInput (a missing column, bad rows).
  Status status = Status::internal("not computed");
  [[nodiscard]] bool ok() const { return status.ok(); }
  Eigen::Vector3d rmse_m = Eigen::Vector3d::Zero();  ///< p_r - p over states 2..6
  double procedure_duration_s = 0.0;
  // Overall figures: the single target's, or means over measured targets.
  double contact_yz_error_m = 0.0;
  double measure_force_mean_n = 0.0;
  double measure_force_std_n = 0.0;
  double measure_force_p2p_n = 0.0;
  double measure_force_truth_std_n = 0.0;  ///< true contact force std (simulation only)
  double good_stable_fraction = 0.0;
  double thickness_mm = 0.0;
  double thickness_truth_mm = 0.0;
  double detach_reconverge_s = 0.0;
  double detach_twist_deg = 0.0;        ///< the twist actually flown (NaN: no Detach)
  double max_force_n = 0.0;
  double max_force_truth_n = 0.0;
  std::string outcome;                  ///< "success" or the first failure code
  std::vector<TargetMetrics> targets;
  /// The <Identify/> step's result (its last `identification` event; NaN /
  /// empty when the mission identified nothing).
  struct Identification {
    std::string message;
    double bandwidth_radps = std::numeric_limits<double>::quiet_NaN();
    double damping = std::numeric_limits<double>::quiet_NaN();
    double delay_s = std::numeric_limits<double>::quiet_NaN();
    double r2 = std::numeric_limits<double>::quiet_NaN();
    double gain_share = std::numeric_limits<double>::quiet_NaN();  ///< 1 Table I, 0 robust
    double phase_margin_deg = std::numeric_limits<double>::quiet_NaN();
    double gain_margin_db = std::numeric_limits<double>::quiet_NaN();
    bool pivot_compensation = false;
  } identification;
};

[[nodiscard]] ExperimentMetrics computeMetrics(const std::string& out_dir,
                                               const MetricsOptions& options = {});
[[nodiscard]] std::string metricsToJson(const ExperimentMetrics& m);
/// computeMetrics + out_dir/metrics.json. Never throws; see status.
ExperimentMetrics writeMetrics(const std::string& out_dir, const MetricsOptions& options = {});

}  // namespace aerondt::mission
