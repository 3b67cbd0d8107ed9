// Targets file: round trip, and bad files give ConfigErrors naming the line.
#include "aerondt/core/error.hpp"
#include "aerondt/map/targets_file.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace aerondt {
namespace {

namespace fs = std::filesystem;

class TargetsFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("aerondt_targets_file_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& text) {
    const std::string p = (dir_ / "t.xml").string();
    std::ofstream(p) << text;
    return p;
  }
  /// Reads `text`, expects a ConfigError on `line` whose message contains `needle`.
  void expectError(const std::string& text, int line, const std::string& needle) {
    const std::string p = write(text);
    try {
      (void)readTargetsFile(p);
      ADD_FAILURE() << "no error for:\n" << text;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.line(), line) << e.what();
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
    }
  }

  fs::path dir_;
};

TEST_F(TargetsFileTest, RoundTripKeepsEveryField) {
  Target a;
  a.id = "T001";
  a.position = {1.0 / 3.0, -2.5, 1e-7};
  a.normal = Eigen::Vector3d(0.3, -0.4, 0.5).normalized();
  a.surface = SurfaceType::Cylinder;
  a.radius_m = 0.1523;
  a.axis = Eigen::Vector3d(0, 0, 1);
  a.source = "extractor";
  a.metadata = {{"curvature", "0.0012"}, {"note", "a <quoted> \"value\" & more"}};
  Target b;
  b.id = "cml-7";
  b.position = {4, 5, 6};
  b.normal = {0, 0, 1};
  b.surface = SurfaceType::Plane;
  b.source = "cml";
  Target c;
  c.id = "x";
  c.normal = {-1, 0, 0};
  const std::string p = (dir_ / "out.xml").string();
  writeTargetsFile(p, {a, b, c}, "maps/plant.pcd");
  const auto r = readTargetsFile(p);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[0].id, a.id);
  EXPECT_EQ(r[0].position, a.position);  // shortest round-trip formatting: exact
  EXPECT_NEAR((r[0].normal - a.normal).norm(), 0.0, 1e-15);
  EXPECT_EQ(r[0].surface, SurfaceType::Cylinder);
  EXPECT_DOUBLE_EQ(r[0].radius_m, a.radius_m);
  EXPECT_EQ(r[0].axis, a.axis);
  EXPECT_EQ(r[0].source, "extractor");
  EXPECT_EQ(r[0].metadata, a.metadata);
  EXPECT_EQ(r[1].surface, SurfaceType::Plane);
  EXPECT_EQ(r[1].source, "cml");
  EXPECT_TRUE(r[1].metadata.empty());
  EXPECT_EQ(r[2].surface, SurfaceType::Unknown);
  EXPECT_EQ(r[2].normal, Eigen::Vector3d(-1, 0, 0));
  // No temp file left behind.
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir_)) ++files;
  EXPECT_EQ(files, 1);
}

TEST_F(TargetsFileTest, WriteReplacesExistingFileAtomically) {
  const std::string p = write("old content that is not XML");
  Target t;
  t.id = "A";
  writeTargetsFile(p, {t}, "s");
  EXPECT_EQ(readTargetsFile(p).size(), 1u);
}

TEST_F(TargetsFileTest, WriteRejectsDuplicateIdsAndBadVectors) {
  Target t;
  t.id = "A";
  const std::string p = (dir_ / "o.xml").string();
  EXPECT_THROW(writeTargetsFile(p, {t, t}, "s"), std::invalid_argument);
  t.normal = Eigen::Vector3d::Zero();
  EXPECT_THROW(writeTargetsFile(p, {t}, "s"), std::invalid_argument);
  EXPECT_FALSE(fs::exists(p));
  EXPECT_THROW(writeTargetsFile((dir_ / "no_such_dir" / "o.xml").string(), {}, "s"),
               std::runtime_error);
}

TEST_F(TargetsFileTest, DefaultsAndNormalization) {
  const auto r = readTargetsFile(write(
      "<targets>\n  <target id=\"a\" position=\"1, 2, 3\" normal=\"0 0 2\"/>\n</targets>\n"));
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].source, "file");
  EXPECT_EQ(r[0].surface, SurfaceType::Unknown);
  EXPECT_EQ(r[0].position, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(r[0].normal, Eigen::Vector3d(0, 0, 1));
  EXPECT_TRUE(readTargetsFile(write("<targets version=\"1\"/>")).empty());
}

TEST_F(TargetsFileTest, MissingFile) {
  EXPECT_THROW((void)readTargetsFile((dir_ / "absent.xml").string()), ConfigError);
}

TEST_F(TargetsFileTest, BadFilesNameTheLine) {
  const std::string head = "<targets version=\"1\">\n";
  expectError("<targets>\n<target id=\"a\"\n", 2, "malformed XML");  // unterminated element opened on line 2
  expectError("<?xml version=\"1.0\"?>\n<points/>\n", 2, "expected <targets>");
  expectError("<targets version=\"2\"/>", 1, "version=\"2\"");
  expectError("<targets frame=\"body\"/>", 1, "frame=\"body\"");
  expectError(head + "<target position=\"0 0 0\" normal=\"1 0 0\"/>\n</targets>", 2,
              "missing attribute id");
  expectError(head + "\n<target id=\"a\" normal=\"1 0 0\"/>\n</targets>", 3,
              "missing attribute position");
  expectError(head + "<target id=\"a\" position=\"1 2\" normal=\"1 0 0\"/>\n</targets>", 2,
              "position=\"1 2\"");
  expectError(head + "<target id=\"a\" position=\"1 2 nan\" normal=\"1 0 0\"/>\n</targets>", 2,
              "position=\"1 2 nan\"");
  expectError(head + "<target id=\"a\" position=\"1 2 3x\" normal=\"1 0 0\"/>\n</targets>", 2,
              "1 2 3x");
  expectError(head + "<target id=\"a\" position=\"1 2 3\" normal=\"0 0 0\"/>\n</targets>", 2,
              "zero vector");
  expectError(head + "<target id=\"a\" position=\"1 2 3\" normal=\"1 0 0\" surface=\"cone\"/>\n</targets>",
              2, "surface=\"cone\"");
  expectError(head + "<target id=\"a\" position=\"1 2 3\" normal=\"1 0 0\" surface=\"cylinder\" axis=\"0 0 1\"/>\n</targets>",
              2, "missing attribute radius_m");
  expectError(head + "<target id=\"a\" position=\"1 2 3\" normal=\"1 0 0\" surface=\"cylinder\" radius_m=\"-0.1\" axis=\"0 0 1\"/>\n</targets>",
              2, "radius_m=\"-0.1\"");
  expectError(head + "<target id=\"a\" position=\"1 2 3\" normal=\"1 0 0\" surface=\"plane\" radius_m=\"0.1\"/>\n</targets>",
              2, "not \"cylinder\"");
  expectError(head + "<target id=\"a\" position=\"1 2 3\" normal=\"1 0 0\" nromal=\"1 0 0\"/>\n</targets>",
              2, "unknown attribute nromal");
  expectError(head + "<target id=\"a\" position=\"1 2 3\" normal=\"1 0 0\"/>\n<target id=\"a\" position=\"1 2 3\" normal=\"1 0 0\"/>\n</targets>",
              3, "id=\"a\" is used more than once");
  expectError(head + "<target id=\"a\" position=\"1 2 3\" normal=\"1 0 0\">\n  <meta key=\"k\"/>\n</target>\n</targets>",
              3, "missing attribute value");
  expectError(head + "<target id=\"a\" position=\"1 2 3\" normal=\"1 0 0\">\n  <meta key=\"k\" value=\"1\"/>\n  <meta key=\"k\" value=\"2\"/>\n</target>\n</targets>",
              4, "key=\"k\" appears twice");
  expectError(head + "\n\n<waypoint/>\n</targets>", 4, "unknown element <waypoint>");
}

}  // namespace
}  // namespace aerondt
