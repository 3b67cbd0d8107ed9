// surface_targets on an analytic scene (room + pipes, ground truth exact):
// targets on real surfaces, true normals and radii, free standoffs and
// corridors, and every rejection with its reason.
#include "extractor_fixture.hpp"
#include "synthetic_scene.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>
#include <set>

namespace aerondt::test {
namespace {

// Test scale: 40k rays per origin, 3 cm sample voxels (the defaults are finer;
// this keeps the suite fast). Range noise 2 mm, OctoMap at 5 cm.
const std::map<std::string, std::string> kParams = {
    {"sample_voxel_m", "0.03"}, {"normal_radius_m", "0.1"}, {"spacing_m", "0.4"}};

class SurfaceTargetsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = new Scene(defaultScene());
    map_ = sharedDefaultScan();
    auto e = makeExtractor(kParams);
    result_ = new ExtractionResult(e->extract(*map_, Deadline::never(), {}));
    std::cout << "synthetic room: " << result_->targets.size() << " targets;";
    for (const auto& [k, n] : result_->rejected_by_reason) std::cout << " " << k << "=" << n;
    std::cout << "\n";
    if (std::getenv("AERONDT_TARGETS_DEBUG") != nullptr) {
      for (const auto& c : result_->rejected) {
        int which = -1;
        (void)scene_->distance(c.position, nullptr, &which);
        std::cout << "  rejected on surface " << which << " at " << c.position.transpose() << ": " << c.reason
                  << " (" << c.detail << ")\n";
      }
    }
  }
  static void TearDownTestSuite() {
    delete result_;
    map_.reset();
    delete scene_;
  }
  static Scene* scene_;
  static inline std::shared_ptr<const WorldMap> map_;
  static ExtractionResult* result_;
};
Scene* SurfaceTargetsTest::scene_ = nullptr;
ExtractionResult* SurfaceTargetsTest::result_ = nullptr;

// One test for what every target must satisfy (the fixture runs the
// extraction once per process; ctest starts one process per test).
TEST_F(SurfaceTargetsTest, TargetsOnTrueSurfacesWithFreeStandoffAndSpacing) {
  const ExtractionResult& r = *result_;
  ASSERT_TRUE(r.ok()) << r.status.reason();
  ASSERT_GE(r.targets.size(), 40u);  // ~70 m2 of reachable wall at 0.4 m spacing
  int on_pipes = 0;
  for (const Target& t : r.targets) {
    Eigen::Vector3d n_true;
    int which = -1;
    const double d = scene_->distance(t.position, &n_true, &which);
    // 1 cm: the requirement; the fitted model is far tighter (noise 2 mm).
    EXPECT_LT(d, 0.01) << t.id << " at " << t.position.transpose();
    EXPECT_LT(angleDeg(t.normal, n_true), 5.0) << t.id << " at " << t.position.transpose();
    EXPECT_EQ(t.source, "extractor");
    if (which >= 6) {
      ++on_pipes;
      const Pipe& p = scene_->pipes[static_cast<std::size_t>(which - 6)];
      ASSERT_EQ(t.surface, SurfaceType::Cylinder) << t.id;
      EXPECT_NEAR(t.radius_m, p.radius_m, 0.1 * p.radius_m) << t.id;
      EXPECT_GT(std::abs(t.axis.dot(p.axis)), std::cos(5.0 * M_PI / 180)) << t.id;
      EXPECT_GE(p.radius_m, 0.05) << "target on a pipe thinner than min_pipe_radius_m";
    } else {
      EXPECT_EQ(t.surface, SurfaceType::Plane) << t.id;
    }
  }
  EXPECT_GE(on_pipes, 3);

  // Against the analytic scene: the cage sphere (0.25 m) at the 0.5 m standoff,
  // and the 0.25 m corridor down to 0.25 + max(0.08, 1.8 * 0.1 m voxels) off
  // the surface. 5 mm slack for range noise (2.5 sigma) on the surfaces the
  // map was built from.
  for (const Target& t : result_->targets) {
    const Eigen::Vector3d a = t.position + 0.5 * t.normal;
    EXPECT_GE(scene_->distance(a), 0.25 - 0.005) << t.id;
    const Eigen::Vector3d b = t.position + 0.43 * t.normal;
    for (int k = 0; k <= 20; ++k) {
      EXPECT_GE(scene_->distance(a + (b - a) * (k / 20.0)), 0.25 - 0.005) << t.id << " step " << k;
    }
  }

  std::set<std::string> ids;
  for (std::size_t i = 0; i < result_->targets.size(); ++i) {
    EXPECT_TRUE(ids.insert(result_->targets[i].id).second);
    for (std::size_t j = i + 1; j < result_->targets.size(); ++j) {
      // Candidates are >= spacing apart; projection onto the model moves each < 2 cm.
      EXPECT_GT((result_->targets[i].position - result_->targets[j].position).norm(), 0.4 - 0.04);
    }
  }
}

TEST_F(SurfaceTargetsTest, RejectionsCarryReasons) {
  const ExtractionResult& r = *result_;
  int total = 0;
  for (const auto& [reason, n] : r.rejected_by_reason) total += n;
  EXPECT_EQ(total, static_cast<int>(r.rejected.size()));
  for (const auto& c : r.rejected) {
    EXPECT_FALSE(c.reason.empty());
    EXPECT_FALSE(c.detail.empty()) << c.reason;
  }
  // Floor and ceiling (30 m2 each) are out of the probe's inclination range.
  ASSERT_TRUE(r.rejected_by_reason.count("inclination"));
  EXPECT_GE(r.rejected_by_reason.at("inclination"), 100);
  for (const auto& c : r.rejected) {
    if (c.reason == "inclination") {
      EXPECT_GT(std::abs(c.normal.z()), 0.5);
    }
  }
  // Wall strips near corners and behind pipes cannot hold the cage.
  EXPECT_GT(r.rejected_by_reason.count("standoff_blocked") + r.rejected_by_reason.count("corridor_blocked"), 0u);
  // Nothing on the 3 cm pipe (below min_pipe_radius_m = 5 cm).
  for (const Target& t : r.targets) {
    EXPECT_GT((t.position - Eigen::Vector3d(-2.0, 1.5, t.position.z())).norm(), 0.1) << t.id;
  }
}

TEST_F(SurfaceTargetsTest, CountModeSpreadsExactlyN) {
  auto params = kParams;
  params["count"] = "12";
  params["collision_backend"] = "octree";
  auto e = makeExtractor(params);
  const ExtractionResult r = e->extract(*map_, Deadline::never(), {});
  ASSERT_TRUE(r.ok()) << r.status.reason();
  ASSERT_EQ(r.targets.size(), 12u) << r.note;
  double min_d = 1e9;
  for (std::size_t i = 0; i < r.targets.size(); ++i) {
    EXPECT_LT(scene_->distance(r.targets[i].position), 0.01);
    EXPECT_GE(scene_->distance(r.targets[i].position + 0.5 * r.targets[i].normal), 0.245);
    for (std::size_t j = i + 1; j < r.targets.size(); ++j) {
      min_d = std::min(min_d, (r.targets[i].position - r.targets[j].position).norm());
    }
  }
  // 12 points spread over ~70 m2 of feasible wall: farthest-point selection keeps them > 1 m apart.
  EXPECT_GT(min_d, 1.0);
}

TEST_F(SurfaceTargetsTest, DeadlineAndProgress) {
  auto e = makeExtractor(kParams);
  const ExtractionResult late = e->extract(*map_, Deadline::in(0.0), {});
  EXPECT_FALSE(late.ok());
  EXPECT_EQ(late.status.code(), StatusCode::Timeout);
  EXPECT_NE(late.status.reason().find("deadline"), std::string::npos) << late.status.reason();

  // Progress is monotone in [0, 1] and ends at 1; a cloud-only map (no
  // OctoMap) uses the cloud backend.
  WorldMap cloud_only = *map_;
  cloud_only.octree.reset();
  std::vector<double> fractions;
  auto params = kParams;
  params["count"] = "5";
  const ExtractionResult r = makeExtractor(params)->extract(
      cloud_only, Deadline::never(), [&](double f, const std::string& phase) {
        EXPECT_FALSE(phase.empty());
        fractions.push_back(f);
      });
  ASSERT_TRUE(r.ok()) << r.status.reason();
  EXPECT_EQ(r.targets.size(), 5u);
  ASSERT_FALSE(fractions.empty());
  for (std::size_t i = 1; i < fractions.size(); ++i) EXPECT_GE(fractions[i], fractions[i - 1]);
  EXPECT_DOUBLE_EQ(fractions.back(), 1.0);
}

TEST(SurfaceTargetsBadInput, EmptyAndNanCloudsAreReasonsNotCrashes) {
  auto e = makeExtractor({});
  WorldMap empty;
  const ExtractionResult r0 = e->extract(empty, Deadline::never(), {});
  EXPECT_FALSE(r0.ok());
  EXPECT_NE(r0.status.reason().find("too few"), std::string::npos) << r0.status.reason();
  WorldMap nan;
  nan.cloud.points.assign(1000, Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
  const ExtractionResult r1 = e->extract(nan, Deadline::never(), {});
  EXPECT_FALSE(r1.ok());
  // Requesting the FCL backend for a map without an OctoMap is a reason too.
  Scene s = defaultScene();
  auto m = scan(s, {{0, 0, 1.5}}, 3000, 0.0, 0.0, 1);
  const ExtractionResult r2 = makeExtractor({{"collision_backend", "fcl"}, {"sample_voxel_m", "0.05"},
                                             {"normal_radius_m", "0.2"}})
                                  ->extract(*m, Deadline::never(), {});
  EXPECT_FALSE(r2.ok());
  EXPECT_EQ(r2.status.code(), StatusCode::InvalidInput);
  EXPECT_NE(r2.status.reason().find("OctoMap"), std::string::npos) << r2.status.reason();
}

TEST(SurfaceTargetsParams, InconsistentParamsThrowAtConstruction) {
  EXPECT_THROW(makeExtractor({{"sample_voxel_m", "0.1"}, {"normal_radius_m", "0.05"}}), std::invalid_argument);
  EXPECT_THROW(makeExtractor({{"min_normal_elevation_rad", "0.5"}, {"max_normal_elevation_rad", "0.1"}}),
               std::invalid_argument);
}

}  // namespace
}  // namespace aerondt::test
