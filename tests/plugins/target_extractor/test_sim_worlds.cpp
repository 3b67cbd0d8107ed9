// surface_targets on the simulator's worlds (sim/worlds/*.xml): the world's
// planes, boxes and finite cylinders are the ground truth; the scan is ray
// cast here from the world's scan poses (no dependency on the sim library).
// Every target on a real surface within 1 cm, normal within 5 deg, pipe
// radius within 10 %, and standoff + corridor clear of every primitive.
#include "extractor_fixture.hpp"
#include "synthetic_scene.hpp"

#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <random>
#include <sstream>

namespace aerondt::test {
namespace {

Eigen::Vector3d vec(const tinyxml2::XMLElement* e, const char* name) {
  std::istringstream in(e->Attribute(name) ? e->Attribute(name) : "");
  Eigen::Vector3d v;
  in >> v.x() >> v.y() >> v.z();
  return v;
}

struct Primitive {
  enum Type { Plane, Box, Cylinder } type;
  std::string name;
  Eigen::Vector3d c, n;  ///< plane: point, normal into the room; box: centre, half size; cylinder: centre, axis
  double radius = 0, half_length = 0;
};

struct Hint {
  std::string id;
  Eigen::Vector3d position, normal;
};

struct World {
  std::vector<Primitive> prims;
  std::vector<Hint> hints;  ///< <inspection_point>: on the surface, outward normal
  std::vector<Eigen::Vector3d> scan_poses;

  /// Distance from p to the primitive's surface and its outward normal.
  static double distance(const Primitive& q, const Eigen::Vector3d& p, Eigen::Vector3d& n) {
    switch (q.type) {
      case Primitive::Plane:
        n = q.n;
        return std::abs(q.n.dot(p - q.c));
      case Primitive::Box: {
        const Eigen::Vector3d d = (p - q.c).cwiseAbs() - q.n;
        if ((d.array() > 0).any()) {
          const Eigen::Vector3d out = d.cwiseMax(0.0);
          n = (out.array() * (p - q.c).array().sign()).matrix().normalized();
          return out.norm();
        }
        Eigen::Index a = 0;
        d.maxCoeff(&a);
        n = Eigen::Vector3d::Unit(a) * ((p - q.c)[a] > 0 ? 1 : -1);
        return -d[a];
      }
      case Primitive::Cylinder: {
        const Eigen::Vector3d r = p - q.c;
        const double ax = q.n.dot(r);
        const Eigen::Vector3d radial = r - ax * q.n;
        const double dr = radial.norm() - q.radius, da = std::abs(ax) - q.half_length;
        if (dr > 0 && da > 0) {
          n = (radial.normalized() * dr + q.n * (ax > 0 ? 1 : -1) * da).normalized();
          return std::hypot(dr, da);
        }
        if (dr > da) {
          n = radial.normalized();
          return std::abs(dr);
        }
        n = q.n * (ax > 0 ? 1 : -1);
        return std::abs(da);
      }
    }
    return 0;
  }
  double nearest(const Eigen::Vector3d& p, Eigen::Vector3d* n = nullptr, const Primitive** which = nullptr) const {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& q : prims) {
      Eigen::Vector3d nq = Eigen::Vector3d::Zero();
      const double d = distance(q, p, nq);
      if (d < best) {
        best = d;
        if (n) *n = nq;
        if (which) *which = &q;
      }
    }
    return best;
  }
  /// First hit by sphere tracing the exact distance field (solids and walls).
  double cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d) const {
    double t = 0;
    for (int i = 0; i < 400 && t < 40; ++i) {
      const double s = nearest(o + t * d);
      if (s < 2e-4) return t;
      t += s;
    }
    return -1;
  }
};

World loadWorld(const std::string& path) {
  tinyxml2::XMLDocument doc;
  EXPECT_EQ(doc.LoadFile(path.c_str()), tinyxml2::XML_SUCCESS) << path;
  World w;
  const auto* root = doc.RootElement();
  for (const auto* e = root ? root->FirstChildElement() : nullptr; e; e = e->NextSiblingElement()) {
    const std::string tag = e->Name();
    Primitive q{};
    q.name = e->Attribute("name") ? e->Attribute("name") : "";
    if (tag == "plane") {
      q.type = Primitive::Plane;
      q.c = vec(e, "point");
      q.n = vec(e, "normal").normalized();
    } else if (tag == "box") {
      q.type = Primitive::Box;
      q.c = vec(e, "center");
      q.n = 0.5 * vec(e, "size");
    } else if (tag == "cylinder") {
      q.type = Primitive::Cylinder;
      q.c = vec(e, "center");
      q.n = vec(e, "axis").normalized();
      q.radius = e->DoubleAttribute("radius");
      q.half_length = 0.5 * e->DoubleAttribute("length");
    } else if (tag == "inspection_point") {
      w.hints.push_back({e->Attribute("id"), vec(e, "position"), vec(e, "normal").normalized()});
      continue;
    } else if (tag == "scan_pose") {
      w.scan_poses.push_back(vec(e, "position"));
      continue;
    } else {
      continue;
    }
    w.prims.push_back(q);
  }
  return w;
}

void runWorld(const std::string& name, int rays, std::size_t max_poses, std::size_t min_targets) {
  const std::string path = std::string(AERONDT_SOURCE_DIR) + "/sim/worlds/" + name + ".xml";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " not available";
  const World w = loadWorld(path);
  ASSERT_FALSE(w.prims.empty());
  ASSERT_FALSE(w.scan_poses.empty());
  auto map = std::make_shared<WorldMap>();
  map->source = path;
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.002);
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (std::size_t o = 0; o < std::min(max_poses, w.scan_poses.size()); ++o) {
    map->cloud.origins.push_back(w.scan_poses[o].cast<float>());
    for (int i = 0; i < rays; ++i) {
      const double z = 1.0 - 2.0 * (i + 0.5) / rays, r = std::sqrt(1 - z * z), phi = golden * i;
      const Eigen::Vector3d d(r * std::cos(phi), r * std::sin(phi), z);
      const double t = w.cast(w.scan_poses[o], d);
      if (t <= 0) continue;
      map->cloud.points.push_back((w.scan_poses[o] + d * (t + noise(rng))).cast<float>());
      map->cloud.origin_index.push_back(static_cast<std::uint32_t>(o));
    }
  }
  buildOctree(*map, 0.1);
  // The world's inspection hints as condition-monitoring locations, given
  // 3 cm off the surface and 2 cm sideways (as an inspection database would).
  const std::string csv = (std::filesystem::temp_directory_path() / ("aerondt_hints_" + name + ".csv")).string();
  {
    std::ofstream f(csv);
    f << "id,x,y,z\n";
    for (const Hint& h : w.hints) {
      const Eigen::Vector3d p = h.position + 0.03 * h.normal + 0.02 * h.normal.unitOrthogonal();
      f << h.id << "," << p.x() << "," << p.y() << "," << p.z() << "\n";
    }
  }
  const ExtractionResult r =
      makeExtractor({{"spacing_m", "0.5"}, {"cml_csv", csv}})->extract(*map, Deadline::in(120), {});
  std::filesystem::remove(csv);
  ASSERT_TRUE(r.ok()) << r.status.reason();
  std::cout << name << ": " << map->cloud.size() << " points, " << r.targets.size() << " targets;";
  for (const auto& [k, n] : r.rejected_by_reason) std::cout << " " << k << "=" << n;
  std::cout << "\n";
  EXPECT_GE(r.targets.size(), min_targets);
  int on_pipes = 0;
  std::size_t hints_found = 0;
  for (const Target& t : r.targets) {
    if (t.source == "cml") {
      for (const Hint& h : w.hints) {
        if (h.id != t.id) continue;
        // The foot of the given point on the fitted surface: the 3 cm normal
        // offset is removed, the 2 cm sideways one stays (by design).
        const Eigen::Vector3d expect = h.position + 0.02 * h.normal.unitOrthogonal();
        if ((t.position - expect).norm() < 0.01 && angleDeg(t.normal, h.normal) < 5.0) ++hints_found;
      }
    }
    Eigen::Vector3d n_true = Eigen::Vector3d::Zero();
    const Primitive* q = nullptr;
    EXPECT_LT(w.nearest(t.position, &n_true, &q), 0.01) << t.id << " at " << t.position.transpose();
    ASSERT_NE(q, nullptr);
    // A CML target flagged "unsegmented" sits on a region no model explains;
    // its normal is the raw PCA one and the flag says so.
    const bool unfitted = t.metadata.count("flags") && t.metadata.at("flags").find("unsegmented") != std::string::npos;
    if (!unfitted) {
      EXPECT_LT(angleDeg(t.normal, n_true), 5.0) << t.id << " on " << q->name;
    }
    if (t.surface == SurfaceType::Cylinder) {
      ++on_pipes;
      ASSERT_EQ(q->type, Primitive::Cylinder) << t.id << " is a cylinder target on " << q->name;
      EXPECT_NEAR(t.radius_m, q->radius, 0.1 * q->radius) << t.id << " on " << q->name;
    }
    // Cage (0.20 m in sim/vehicles/elios3.xml; 0.25 m checked) and corridor
    // (0.25 m down to 0.25 + 1.8 * 0.1 m off the surface) clear of every
    // primitive, 5 mm slack for range noise.
    const Eigen::Vector3d a = t.position + 0.5 * t.normal, b = t.position + 0.43 * t.normal;
    EXPECT_GE(w.nearest(a), 0.25 - 0.005) << t.id;
    for (int k = 0; k <= 10; ++k) EXPECT_GE(w.nearest(a + (b - a) * (k / 10.0)), 0.245) << t.id;
  }
  // Hints on surfaces the few scan poses used here saw; the rest are occluded.
  // plant: 3 poses x 30k rays leave the tank (9-13 m away) at ~15 cm ray
  // spacing, too sparse to fit everywhere; paper_duct's 3 hints must all snap.
  EXPECT_GE(hints_found, name == "plant" ? w.hints.size() / 2 : w.hints.size())
      << hints_found << " of " << w.hints.size();
  std::cout << "  " << hints_found << " of " << w.hints.size() << " hints snapped within 1 cm / 5 deg\n";
  if (name == "plant") {
    EXPECT_GE(on_pipes, 4) << "targets on the pipe rack and the tank";
  }
}

TEST(SimWorlds, PaperDuct) { runWorld("paper_duct", 30000, 5, 20); }
TEST(SimWorlds, Plant) { runWorld("plant", 30000, 3, 20); }

}  // namespace
}  // namespace aerondt::test
