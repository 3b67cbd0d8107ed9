#include "aruco_markers.hpp"

#include "aerondt/core/error.hpp"

#include <nlohmann/json.hpp>
#include <opencv2/aruco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <Eigen/Geometry>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <utility>

namespace aerondt::target_extractor {
namespace {

const std::vector<std::pair<std::string, cv::aruco::PREDEFINED_DICTIONARY_NAME>>& dictionaries() {
  using namespace cv::aruco;
  static const std::vector<std::pair<std::string, PREDEFINED_DICTIONARY_NAME>> d = {
      {"DICT_4X4_50", DICT_4X4_50},     {"DICT_4X4_100", DICT_4X4_100},
      {"DICT_4X4_250", DICT_4X4_250},   {"DICT_4X4_1000", DICT_4X4_1000},
      {"DICT_5X5_50", DICT_5X5_50},     {"DICT_5X5_100", DICT_5X5_100},
      {"DICT_5X5_250", DICT_5X5_250},   {"DICT_5X5_1000", DICT_5X5_1000},
      {"DICT_6X6_50", DICT_6X6_50},     {"DICT_6X6_100", DICT_6X6_100},
      {"DICT_6X6_250", DICT_6X6_250},   {"DICT_6X6_1000", DICT_6X6_1000},
      {"DICT_7X7_50", DICT_7X7_50},     {"DICT_7X7_100", DICT_7X7_100},
      {"DICT_7X7_250", DICT_7X7_250},   {"DICT_7X7_1000", DICT_7X7_1000},
      {"DICT_ARUCO_ORIGINAL", DICT_ARUCO_ORIGINAL}};
  return d;
}

constexpr double kMaxImageSidePx = 100000;  // no camera image is wider
constexpr double kMaxFocalPx = 1e6;         // a 0.02 deg field of view on 4k pixels
constexpr double kMaxCameraCoordM = 1e7;    // as the CML locations' bound

struct Camera {
  std::string image;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  int width = 0, height = 0;
  Eigen::Matrix4d T_world_camera = Eigen::Matrix4d::Identity();
};

std::vector<Camera> readCameras(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw ConfigError(file, 0, "cannot open cameras.json");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw ConfigError(file, 0, std::string("malformed JSON: ") + e.what());
  }
  if (!j.is_array()) throw ConfigError(file, 0, "expected a JSON array of cameras");
  std::vector<Camera> cams;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const auto& e = j[i];
    const std::string where = "camera [" + std::to_string(i) + "]";
    auto num = [&](const char* key) {
      if (!e.contains(key) || !e[key].is_number() || !std::isfinite(e[key].get<double>())) {
        throw ConfigError(file, 0, where + ": field \"" + key + "\" missing or not a finite number");
      }
      return e[key].get<double>();
    };
    Camera c;
    if (!e.is_object() || !e.contains("image") || !e["image"].is_string()) {
      throw ConfigError(file, 0, where + ": field \"image\" missing or not a string");
    }
    c.image = e["image"].get<std::string>();
    // Bounded here, in the types OpenCV and the float k-d tree get them in: a
    // focal length of 1e300 px is finite but puts a marker at 1e300 m.
    auto bounded = [&](const char* key, double lo, double hi, const char* unit) {
      const double v = num(key);
      if (!(v >= lo && v <= hi)) {
        throw ConfigError(file, 0, where + ": field \"" + key + "\" = " + std::to_string(v) +
                                       " is outside [" + std::to_string(lo) + ", " +
                                       std::to_string(hi) + "] " + unit);
      }
      return v;
    };
    c.fx = num("fx");
    c.fy = num("fy");
    if (c.fx <= 0 || c.fy <= 0) throw ConfigError(file, 0, where + ": fx and fy must be > 0");
    c.fx = bounded("fx", 1e-3, kMaxFocalPx, "px");
    c.fy = bounded("fy", 1e-3, kMaxFocalPx, "px");
    c.cx = bounded("cx", -kMaxImageSidePx, 2 * kMaxImageSidePx, "px");
    c.cy = bounded("cy", -kMaxImageSidePx, 2 * kMaxImageSidePx, "px");
    c.width = static_cast<int>(bounded("width", 1, kMaxImageSidePx, "px"));  // checked before the cast
    c.height = static_cast<int>(bounded("height", 1, kMaxImageSidePx, "px"));
    const auto& T = e.contains("T_world_camera") ? e["T_world_camera"] : nlohmann::json();
    if (!T.is_array() || T.size() != 16) {
      throw ConfigError(file, 0, where + ": \"T_world_camera\" must be 16 numbers (row-major 4x4)");
    }
    for (int k = 0; k < 16; ++k) {
      if (!T[static_cast<std::size_t>(k)].is_number()) {
        throw ConfigError(file, 0, where + ": \"T_world_camera\"[" + std::to_string(k) + "] is not a number");
      }
      c.T_world_camera(k / 4, k % 4) = T[static_cast<std::size_t>(k)].get<double>();
    }
    const Eigen::Matrix3d R = c.T_world_camera.topLeftCorner<3, 3>();
    if (!c.T_world_camera.allFinite() || (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-3) {
      throw ConfigError(file, 0, where + ": \"T_world_camera\" rotation is not orthonormal");
    }
    if (!(c.T_world_camera.topRightCorner<3, 1>().cwiseAbs().maxCoeff() <= kMaxCameraCoordM)) {
      throw ConfigError(file, 0, where + ": \"T_world_camera\" translation is beyond +-" +
                                     std::to_string(kMaxCameraCoordM) + " m");
    }
    cams.push_back(std::move(c));
  }
  return cams;
}

struct View {
  Eigen::Vector3d position;
  Eigen::Vector3d normal;
  double weight;
};

}  // namespace

std::vector<std::string> arucoDictionaryNames() {
  std::vector<std::string> n;
  for (const auto& d : dictionaries()) n.push_back(d.first);
  return n;
}

MarkerScan detectMarkers(const std::string& images_dir, const std::string& dictionary,
                         double marker_length_m) {
  namespace fs = std::filesystem;
  int dict_id = -1;
  for (const auto& d : dictionaries()) {
    if (d.first == dictionary) dict_id = d.second;
  }
  if (dict_id < 0) throw ConfigError("", 0, "unknown ArUco dictionary \"" + dictionary + "\"");
  const std::string cams_file = (fs::path(images_dir) / "cameras.json").string();
  const std::vector<Camera> cams = readCameras(cams_file);

  const cv::Ptr<cv::aruco::Dictionary> dict = cv::aruco::getPredefinedDictionary(dict_id);
  const cv::Ptr<cv::aruco::DetectorParameters> params = cv::aruco::DetectorParameters::create();
  params->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;

  MarkerScan scan;
  std::map<int, std::vector<View>> views;
  for (const Camera& c : cams) {
    const std::string path = (fs::path(images_dir) / c.image).string();
    const cv::Mat img = cv::imread(path, cv::IMREAD_GRAYSCALE);
    if (img.empty()) {
      scan.warnings.push_back("cannot read image " + path);
      continue;
    }
    ++scan.images;
    std::vector<std::vector<cv::Point2f>> corners;
    std::vector<int> ids;
    cv::aruco::detectMarkers(img, dict, corners, ids, params);
    if (ids.empty()) continue;
    const cv::Matx33d K(c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
    std::vector<cv::Vec3d> rvecs, tvecs;
    cv::aruco::estimatePoseSingleMarkers(corners, static_cast<float>(marker_length_m), K, cv::noArray(),
                                         rvecs, tvecs);
    const Eigen::Matrix3d R_wc = c.T_world_camera.topLeftCorner<3, 3>();
    const Eigen::Vector3d t_wc = c.T_world_camera.topRightCorner<3, 1>();
    for (std::size_t k = 0; k < ids.size(); ++k) {
      cv::Matx33d Rcm;
      cv::Rodrigues(rvecs[k], Rcm);
      Eigen::Vector3d z_cam(Rcm(0, 2), Rcm(1, 2), Rcm(2, 2));
      const Eigen::Vector3d t_cam(tvecs[k][0], tvecs[k][1], tvecs[k][2]);
      if (z_cam.dot(t_cam) > 0) z_cam = -z_cam;  // the face looks at the camera
      // Nearer, more frontal views measure the pose better: weight by pixel area.
      const double area = std::abs(cv::contourArea(corners[k]));
      const Eigen::Vector3d p_world = R_wc * t_cam + t_wc;
      // OpenCV's pose is the boundary's output: checked before it reaches the scan's float index.
      if (!p_world.allFinite() || !z_cam.allFinite() || p_world.cwiseAbs().maxCoeff() > kMaxCameraCoordM ||
          !std::isfinite(area)) {
        scan.warnings.push_back("marker " + std::to_string(ids[k]) + " in " + path +
                                ": pose estimate is not finite or absurdly far, skipped");
        continue;
      }
      views[ids[k]].push_back({p_world, (R_wc * z_cam).normalized(), std::max(area, 1.0)});
    }
  }
  for (const auto& [id, vs] : views) {
    MarkerSighting m;
    m.id = id;
    double w = 0;
    Eigen::Vector3d p = Eigen::Vector3d::Zero(), n = Eigen::Vector3d::Zero();
    for (const View& v : vs) {
      p += v.weight * v.position;
      n += v.weight * v.normal;
      w += v.weight;
    }
    m.position = p / w;
    m.normal = n.normalized();
    m.views = static_cast<int>(vs.size());
    for (const View& v : vs) m.spread_m = std::max(m.spread_m, (v.position - m.position).norm());
    scan.markers.push_back(m);
  }
  return scan;
}

}  // namespace aerondt::target_extractor
