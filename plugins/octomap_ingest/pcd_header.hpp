// Our own check of a PCD file's header against its size, before PCL reads it:
// PCL reports a truncated or corrupt file only on the console, so this gives
// the user a precise reason (what the header promises, what the file holds).
// It also rejects, with the line, what PCL reads silently wrong: ASCII rows
// with too few values (PCL makes them zeros) and a non-finite VIEWPOINT (PCL
// leaves the origin undefined); comments before the header are accepted.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace aerondt::octomap_ingest {

struct PcdHeader {
  std::vector<std::string> fields;
  std::size_t points = 0;
  std::size_t point_bytes = 0;
  std::string data;  ///< ascii, binary or binary_compressed
  /// VIEWPOINT tx ty tz qw qx qy qz as written (finite, |q| > 0); identity if absent.
  std::array<double, 7> viewpoint{0, 0, 0, 1, 0, 0, 0};
  bool has_viewpoint = false;
};

struct PcdCheck {
  bool ok = false;
  std::string reason;  ///< cause only, with the line where there is one (the caller adds the file)
  PcdHeader header;
};

/// Reads the header of `path` and checks the data that follows is complete.
[[nodiscard]] PcdCheck checkPcd(const std::string& path);

}  // namespace aerondt::octomap_ingest
