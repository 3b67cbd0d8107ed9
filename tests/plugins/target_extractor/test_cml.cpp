// Condition-monitoring locations: snapped to the surface with its normal,
// flagged when moved too far, rejected when no surface is near, and bad CSVs
// named by line.
#include "aerondt/core/error.hpp"
#include "extractor_fixture.hpp"
#include "synthetic_scene.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace aerondt::test {
namespace {

namespace fs = std::filesystem;

std::string writeFile(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("aerondt_cml_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(p) << text;
  return p.string();
}

const Target* find(const ExtractionResult& r, const std::string& id) {
  for (const Target& t : r.targets) {
    if (t.id == id) return &t;
  }
  return nullptr;
}

ExtractionResult runCml(const std::string& csv, bool reject_flagged = false) {
  auto e = makeExtractor({{"sample_voxel_m", "0.03"},
                          {"normal_radius_m", "0.1"},
                          {"surface_targets", "false"},
                          {"reject_flagged", reject_flagged ? "true" : "false"},
                          {"cml_csv", csv}});
  return e->extract(*sharedDefaultScan(), Deadline::never(), {});
}

const char* kCsv =
    "id,x,y,z,nx,ny,nz\n"
    "# approximate locations from the inspection database\n"
    "W1, 2.96, -0.3, 1.5, -1, 0, 0\n"
    "W2, 2.75, -0.5, 2.0\n"
    "P1, 1.00, 0.8, 1.4\n"
    "\n"
    "AIR, 0.0, 0.0, 1.5\n"
    "CORNER, 2.95, 2.40, 1.5\n";

TEST(CmlSnapping, SnapsFlagsAndRejects) {
  const ExtractionResult r = runCml(writeFile("a.csv", kCsv));
  ASSERT_TRUE(r.ok()) << r.status.reason();
  const Scene scene = defaultScene();

  const Target* w1 = find(r, "W1");
  ASSERT_NE(w1, nullptr);
  EXPECT_EQ(w1->source, "cml");
  // Foot of the given point on the fitted wall plane: (3, -0.3, 1.5); 1 cm per the requirement.
  EXPECT_LT((w1->position - Eigen::Vector3d(3, -0.3, 1.5)).norm(), 0.01);
  EXPECT_LT(angleDeg(w1->normal, {-1, 0, 0}), 5.0);
  EXPECT_EQ(w1->surface, SurfaceType::Plane);
  EXPECT_EQ(w1->metadata.count("flags"), 0u) << w1->metadata.at("flags");
  EXPECT_NEAR(std::stod(w1->metadata.at("snap_m")), 0.04, 0.01);

  const Target* w2 = find(r, "W2");
  ASSERT_NE(w2, nullptr);
  EXPECT_LT((w2->position - Eigen::Vector3d(3, -0.5, 2.0)).norm(), 0.01);
  ASSERT_EQ(w2->metadata.count("flags"), 1u);
  EXPECT_NE(w2->metadata.at("flags").find("snap_too_far"), std::string::npos);

  const Target* p1 = find(r, "P1");
  ASSERT_NE(p1, nullptr);
  // The side of the pipe facing the scanners (its far side was never seen).
  EXPECT_LT((p1->position - Eigen::Vector3d(1.05, 0.8, 1.4)).norm(), 0.01);
  EXPECT_LT(angleDeg(p1->normal, {-1, 0, 0}), 5.0);
  ASSERT_EQ(p1->surface, SurfaceType::Cylinder);
  EXPECT_NEAR(p1->radius_m, 0.15, 0.015);

  EXPECT_EQ(find(r, "AIR"), nullptr);
  ASSERT_EQ(r.rejected_by_reason.count("no_surface"), 1u);
  EXPECT_EQ(r.rejected_by_reason.at("no_surface"), 1);

  const Target* corner = find(r, "CORNER");
  ASSERT_NE(corner, nullptr);
  EXPECT_LT(scene.distance(corner->position), 0.01);
  EXPECT_EQ(corner->metadata.count("flags"), 1u) << "a cage cannot stand off 10 cm from a corner";

  // reject_flagged turns flags into rejections with the first flag as reason.
  const ExtractionResult strict = runCml(writeFile("a.csv", kCsv), true);
  ASSERT_TRUE(strict.ok());
  EXPECT_NE(find(strict, "W1"), nullptr);
  EXPECT_EQ(find(strict, "W2"), nullptr);
  EXPECT_EQ(strict.rejected_by_reason.count("snap_too_far"), 1u);
}

TEST(CmlSnapping, BadCsvNamesTheLine) {
  auto expectLine = [](const std::string& text, int line, const std::string& needle) {
    const std::string p = writeFile("bad.csv", text);
    try {
      (void)makeExtractor({{"cml_csv", p}});
      ADD_FAILURE() << "no error for " << text;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.line(), line) << e.what();
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expectLine("id,x,y,z\nA,1,2,3\nB,1,2\n", 3, "expected 4 fields");
  expectLine("A,1,2,3\nB,1,zz,3\n", 2, "column y = \"zz\"");
  expectLine("A,1,2,3\n\nA,4,5,6\n", 3, "appears twice");
  expectLine("A,1,2,3,0,0,0\n", 1, "zero vector");
  expectLine("A,1,2,inf\n", 1, "column z");
  EXPECT_THROW((void)makeExtractor({{"cml_csv", "/nonexistent/cml.csv"}}), ConfigError);
}

}  // namespace
}  // namespace aerondt::test
