// The VARY file of a robustness campaign: which quantities of a mission's
// vehicle, world, targets and controller are drawn at random for each run,
// and from which distribution (format: the comment block at the top of
// missions/campaigns/robustness.xml). Run k draws from its own generator
// seeded with its run seed, so the same seed always gives the same draw.
//
//   VarySpec spec = loadVaryFile("missions/campaigns/robustness.xml");
//   Draw d = drawRun(spec, /*seed=*/7);     // d.values: column name -> value
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace aerondt::campaign {

/// What a variation acts on.
enum class On { Vehicle, Platform, World, Target, Controller };
/// How the drawn value acts on the base value of each parameter.
enum class Mode { Set, Scale, Add };
enum class Dist { Fixed, Uniform, Normal, Flag };

struct Variation {
  std::string name;                 ///< column of campaign.csv ("" for a <Set>)
  On on = On::Vehicle;
  std::vector<std::string> params;  ///< every parameter gets the same value
  Mode mode = Mode::Set;
  Dist dist = Dist::Fixed;
  double a = 0.0;                   ///< uniform: min; normal: mean; fixed: value
  double b = 0.0;                   ///< uniform: max; normal: std
  double probability = 0.5;         ///< flag: P(value = 1)
  double clamp_min = -1e300, clamp_max = 1e300;  ///< normal draws are clamped
  bool directional = false;         ///< also draws an azimuth (lateral offsets, tilts)
  std::string text;                 ///< fixed text value (<Set value="..."/> that is not a number)
  int line = 0;
};

struct VarySpec {
  std::string file;
  std::string name;
  std::vector<Variation> items;     ///< in file order: the order of the draws
};

/// One run's drawn values, in draw order: (column, value). A directional
/// variation adds "<name>_azimuth_deg" after its value.
struct Draw {
  std::uint64_t seed = 0;
  std::vector<std::pair<std::string, double>> values;
  [[nodiscard]] double value(const std::string& column) const;  ///< NaN if absent
};

/// Reads and checks a VARY file. Throws ConfigError(file, line, what).
[[nodiscard]] VarySpec loadVaryFile(const std::string& path);
[[nodiscard]] VarySpec parseVary(const std::string& xml, const std::string& source);

/// The column names a draw of `spec` produces, in order.
[[nodiscard]] std::vector<std::string> drawColumns(const VarySpec& spec);
/// Draws every variation of `spec` from std::mt19937_64(seed).
[[nodiscard]] Draw drawRun(const VarySpec& spec, std::uint64_t seed);

/// Parameter names a variation on `on` accepts besides free-form ones
/// (world and target variations have a fixed vocabulary).
[[nodiscard]] const std::vector<std::string>& worldParams();
[[nodiscard]] const std::vector<std::string>& targetParams();
[[nodiscard]] const char* toString(On on);

}  // namespace aerondt::campaign
