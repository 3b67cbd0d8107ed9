// The only OpenCV user of the simulator: ArUco marker patterns from OpenCV's
// own generator (so detection tests see exactly the dictionary's bits) and
// PNG encoding.
#include "aerondt/sim/camera.hpp"

#include "aerondt/core/error.hpp"

#include <opencv2/aruco.hpp>
#include <opencv2/imgcodecs.hpp>

#include <map>
#include <stdexcept>

namespace aerondt::sim {

namespace {
cv::aruco::PREDEFINED_DICTIONARY_NAME dictionaryByName(const std::string& n) {
  static const std::map<std::string, cv::aruco::PREDEFINED_DICTIONARY_NAME> names = {
      {"DICT_4X4_50", cv::aruco::DICT_4X4_50},     {"DICT_4X4_100", cv::aruco::DICT_4X4_100},
      {"DICT_4X4_250", cv::aruco::DICT_4X4_250},   {"DICT_4X4_1000", cv::aruco::DICT_4X4_1000},
      {"DICT_5X5_50", cv::aruco::DICT_5X5_50},     {"DICT_5X5_100", cv::aruco::DICT_5X5_100},
      {"DICT_5X5_250", cv::aruco::DICT_5X5_250},   {"DICT_5X5_1000", cv::aruco::DICT_5X5_1000},
      {"DICT_6X6_50", cv::aruco::DICT_6X6_50},     {"DICT_6X6_100", cv::aruco::DICT_6X6_100},
      {"DICT_6X6_250", cv::aruco::DICT_6X6_250},   {"DICT_6X6_1000", cv::aruco::DICT_6X6_1000},
      {"DICT_ARUCO_ORIGINAL", cv::aruco::DICT_ARUCO_ORIGINAL}};
  auto it = names.find(n);
  AERONDT_THROW_UNLESS(it != names.end(), "unknown ArUco dictionary", n);
  return it->second;
}
}  // namespace

MarkerTexture markerTexture(const std::string& dictionary, int id) {
  const cv::Ptr<cv::aruco::Dictionary> dict =
      cv::aruco::getPredefinedDictionary(dictionaryByName(dictionary));
  const int bits = dict->markerSize;
  cv::Mat m;
  // One pixel per module: bits + 2 border modules.
  cv::aruco::drawMarker(dict, id, bits + 2, m, 1);
  MarkerTexture t;
  t.modules = bits + 4;  // plus a one-module white quiet zone
  t.values.assign(static_cast<std::size_t>(t.modules * t.modules), 255);
  for (int r = 0; r < bits + 2; ++r) {
    for (int c = 0; c < bits + 2; ++c) {
      t.values[static_cast<std::size_t>((r + 1) * t.modules + c + 1)] = m.at<std::uint8_t>(r, c);
    }
  }
  return t;
}

void writePng(const GrayImage& img, const std::string& path) {
  cv::Mat m(img.height, img.width, CV_8UC1, const_cast<std::uint8_t*>(img.pixels.data()));
  if (!cv::imwrite(path, m)) throw std::runtime_error("cannot write PNG '" + path + "'");
}

}  // namespace aerondt::sim
