// Side files of surface_targets checked at the boundary in the type their
// values are used in (issue 14): a CML coordinate or a camera intrinsic that
// is a fine double but overflows the float k-d tree (FLANN asserted on it,
// ending the process) is a ConfigError / InvalidInput naming the value; a
// CML "file" that is a directory or empty is an error, not an empty list.
#include "aerondt/core/error.hpp"
#include "extractor_fixture.hpp"
#include "synthetic_scene.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace aerondt::test {
namespace {

namespace fs = std::filesystem;

class BadSideFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("aerondt_side_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
  static std::string configErrorOf(const std::string& cml) {
    try {
      (void)makeExtractor({{"cml_csv", cml}});
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

TEST_F(BadSideFiles, CmlCoordinateBeyondFloatRangeNamesLineAndColumn) {
  // 1e39 is a finite double and infinite as a float (FLT_MAX 3.4e38).
  const std::string f = write("far.csv", "id,x,y,z\nA,1,2,3\nB,1e39,0,1\n");
  const std::string e = configErrorOf(f);
  EXPECT_NE(e.find("far.csv"), std::string::npos) << e;
  EXPECT_NE(e.find("3"), std::string::npos) << e;  // line 3
  EXPECT_NE(e.find("column x"), std::string::npos) << e;
  EXPECT_NE(configErrorOf(write("far2.csv", "C,0,0,2e7\n")).find("column z"), std::string::npos);
}

TEST_F(BadSideFiles, CmlHugeNormalIsScaledNotOverflowed) {
  // 1e200 squared overflows a double: the normal is scaled before normalizing.
  const std::string f = write("n.csv", "A,2.96,-0.3,1.5,-1e200,0,0\n");
  const ExtractionResult r = makeExtractor({{"sample_voxel_m", "0.03"},
                                            {"normal_radius_m", "0.1"},
                                            {"surface_targets", "false"},
                                            {"cml_csv", f}})
                                 ->extract(*sharedDefaultScan(), Deadline::never(), {});
  ASSERT_TRUE(r.ok()) << r.status.reason();
  ASSERT_EQ(r.targets.size(), 1u);
  EXPECT_LT(angleDeg(r.targets[0].normal, Eigen::Vector3d(-1, 0, 0)), 5.0);
}

TEST_F(BadSideFiles, CmlDirectoryOrEmptyFileIsAnError) {
  EXPECT_NE(configErrorOf(dir_.string()).find("is a directory"), std::string::npos);
  EXPECT_NE(configErrorOf(write("empty.csv", "")).find("no location"), std::string::npos);
  EXPECT_NE(configErrorOf(write("header.csv", "id,x,y,z\n# nothing yet\n")).find("no location"),
            std::string::npos);
  EXPECT_NE(configErrorOf((dir_ / "missing.csv").string()).find("does not exist"), std::string::npos);
}

TEST_F(BadSideFiles, CameraIntrinsicOf1e300IsAReasonNamingTheField) {
  for (const char* field : {"fx", "fy", "cx", "cy", "width"}) {
    nlohmann::json cam = {{"image", "a.png"}, {"width", 800}, {"height", 600}, {"fx", 600},
                          {"fy", 600},        {"cx", 400},    {"cy", 300},
                          {"T_world_camera", {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}}};
    cam[field] = 1e300;
    write("cameras.json", nlohmann::json::array({cam}).dump());
    const ExtractionResult r = makeExtractor({{"sample_voxel_m", "0.03"},
                                              {"normal_radius_m", "0.1"},
                                              {"surface_targets", "false"},
                                              {"images_dir", dir_.string()}})
                                   ->extract(*sharedDefaultScan(), Deadline::never(), {});
    EXPECT_FALSE(r.ok()) << field;
    EXPECT_EQ(r.status.code(), StatusCode::InvalidInput) << r.status;
    EXPECT_NE(r.status.reason().find(std::string("\"") + field + "\""), std::string::npos)
        << r.status.reason();
  }
}

}  // namespace
}  // namespace aerondt::test
