// Our own check of a PCD file's header against its size, before PCL reads it:
// PCL reports a truncated or corrupt file only on the console, so this gives
// the user a precise reason (what the header promises, what the file holds).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace aerondt::octomap_ingest {

struct PcdHeader {
  std::vector<std::string> fields;
  std::size_t points = 0;
  std::size_t point_bytes = 0;
  std::string data;  ///< ascii, binary or binary_compressed
};

struct PcdCheck {
  bool ok = false;
  std::string reason;  ///< cause only (the caller adds the file name)
  PcdHeader header;
};

/// Reads the header of `path` and checks the data that follows is complete.
[[nodiscard]] PcdCheck checkPcd(const std::string& path);

}  // namespace aerondt::octomap_ingest
