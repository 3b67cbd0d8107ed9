// The survey report: one row per target, written after every target as
// report.csv and report.json (temp file + rename, so a crash never leaves a
// half-written report), and read back to resume a stopped survey.
#pragma once

#include <Eigen/Core>

#include <limits>
#include <string>
#include <vector>

namespace aerondt::mission {

enum class TargetStatus { Measured, Failed, Skipped, Unreachable };
[[nodiscard]] const char* toString(TargetStatus s);
/// Throws std::invalid_argument for an unknown name.
[[nodiscard]] TargetStatus targetStatusFromString(const std::string& s);

struct ReportRow {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::string target_id;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();
  TargetStatus status = TargetStatus::Skipped;
  std::string reason;
  double thickness_mm = kNaN;
  double quality = kNaN;
  double force_mean_n = kNaN;
  double force_std_n = kNaN;
  double contact_yz_error_m = kNaN;
  int attempts = 0;
  double start_s = kNaN;  ///< mission time (simulated or wall) of the first attempt
  double end_s = kNaN;
  double thickness_truth_mm = kNaN;  ///< simulation only
  /// Sortie (1-based, one battery each) the target was flown in; 0: not flown.
  int sortie = 0;
  /// Where the target came from: inline, file, extractor (<Extract>/<Extractor>),
  /// cml, aruco (Target::source).
  std::string source;
  /// Material hints (<Extract><Region material thickness_mm>, a targets
  /// file's <meta>): empty / NaN when none.
  std::string material;
  double nominal_thickness_mm = kNaN;
  // Not in the CSV (kept in the JSON for metrics):
  double max_force_n = kNaN;
  double good_stable_fraction = kNaN;
};

struct SurveyReport {
  std::string mission;
  bool simulated = false;
  bool complete = false;  ///< every target has its final row
  std::vector<ReportRow> rows;
};

/// CSV columns, in order.
[[nodiscard]] const std::vector<std::string>& reportCsvColumns();
[[nodiscard]] std::string reportCsv(const SurveyReport& r);
[[nodiscard]] std::string reportJson(const SurveyReport& r);
/// Writes dir/report.csv and dir/report.json atomically. Throws std::runtime_error.
void writeReport(const std::string& dir, const SurveyReport& r);
/// Reads dir/report.json. Throws ConfigError naming the file.
[[nodiscard]] SurveyReport readReport(const std::string& dir);

/// Writes `content` to `path` via a temp file in the same folder and rename().
void writeFileAtomic(const std::string& path, const std::string& content);

}  // namespace aerondt::mission
