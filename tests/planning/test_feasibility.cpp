// checkFeasible on maps built in the test (5 cm voxels): the cage of an
// Elios-3-class vehicle (radius 0.20 m, probe tip 0.27 m ahead, 0.03 m
// stroke) at the contact pose, along the approach corridor and through the
// detach swing, against a wall, a pipe near the seat, a beam beside it, a
// narrow slot and a hole in the scan. Expected clearances from the geometry:
// on a flat wall the compressed cage keeps 0.27 - 0.03 - 0.20 = 0.04 m.
#include "aerondt/mission/feasibility.hpp"

#include "test_maps.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

namespace aerondt::mission {
namespace {

using test::Cell;
using Eigen::Vector3d;

constexpr double kRes = 0.05;
constexpr double kWallX = 3.0;  ///< wall face; the wall is x in [3.0, 3.2]

VehicleInfo elios() {
  VehicleInfo v;
  v.cage_radius_m = 0.20;
  v.probe_tip_body = Vector3d(0.27, 0, 0);
  return v;
}

/// Room x [0, 3.2], y [0, 4], z [0, 3] of free space, floor at z < 0.1, a
/// wall at x >= kWallX, plus `extra` occupied (or unknown) cells.
WorldMap room(const std::function<Cell(const Vector3d&)>& extra) {
  WorldMap m;
  m.resolution_m = kRes;
  const Eigen::AlignedBox3d b(Vector3d(0, 0, 0), Vector3d(3.2, 4.0, 3.0));
  m.octree = test::buildMap(b, kRes, [&](const Vector3d& p) {
    if (p.z() < 0.1 || p.x() >= kWallX) return Cell::Occupied;
    return extra(p);
  });
  m.bounds = b;
  return m;
}

Target wallTarget(double y = 2.0, double z = 1.5) {
  Target t;
  t.id = "w";
  t.position = Vector3d(kWallX, y, z);
  t.normal = -Vector3d::UnitX();
  t.surface = SurfaceType::Plane;
  return t;
}

Target cylinderTarget(const char* id, const Vector3d& position, const Vector3d& normal,
                      double radius_m, const Vector3d& axis) {
  Target t;
  t.id = id;
  t.position = position;
  t.normal = normal;
  t.surface = SurfaceType::Cylinder;
  t.radius_m = radius_m;
  t.axis = axis;
  return t;
}

Status check(const WorldMap& m, const Target& t, ContactManeuver mv = {},
             FeasibilityOptions o = {}) {
  return checkFeasible(m, t, elios(), mv, o);
}

TEST(Feasibility, FlatWallClearsAndTheMarginIsTheCompressedGeometry) {
  const WorldMap m = room([](const Vector3d&) { return Cell::Free; });
  EXPECT_TRUE(check(m, wallTarget()).ok()) << check(m, wallTarget()).reason();
  // 0.04 m of clearance at the compressed contact pose: a 0.03 m margin
  // passes, 0.05 m does not, and a 0.08 m stroke puts the cage on the wall.
  FeasibilityOptions o;
  o.cage_margin_m = 0.03;
  EXPECT_TRUE(check(m, wallTarget(), {}, o).ok());
  o.cage_margin_m = 0.05;
  const Status s = check(m, wallTarget(), {}, o);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.reason().rfind("infeasible: cage at the contact pose", 0), 0u) << s.reason();
  EXPECT_NE(s.reason().find("0.040 m from the target's own surface"), std::string::npos) << s.reason();
  o = {};
  o.probe_compression_m = 0.08;
  const Status deep = check(m, wallTarget(), {}, o);
  ASSERT_FALSE(deep.ok());
  EXPECT_NE(deep.reason().find("0.010 m into the target's own surface"), std::string::npos)
      << deep.reason();
}

// A target list 10 cm off the mapped wall (a map error within the
// envelope's 0.15 m, which PrepareContact senses and absorbs): behind the
// wall's face, its pressed contact pose would put the cage 0.1 m into the
// wall's front voxels, beyond the own-surface band. It is checked where the
// map has the surface, so it clears as the flat wall does; with
// target_error_m 0 (as the target says) it is refused on the wall's voxels.
// Off the wall by more than target_error_m plus a voxel (the map's face may
// be a voxel nearer than the surface) it is refused as before.
TEST(Feasibility, ATargetOffTheMappedSurfaceIsCheckedOnTheMap) {
  const WorldMap m = room([](const Vector3d&) { return Cell::Free; });
  Target behind = wallTarget();
  behind.position.x() += 0.10;
  EXPECT_TRUE(check(m, behind).ok()) << check(m, behind).reason();
  Target in_front = wallTarget();
  in_front.position.x() -= 0.10;
  EXPECT_TRUE(check(m, in_front).ok()) << check(m, in_front).reason();
  FeasibilityOptions as_given;
  as_given.target_error_m = 0.0;
  const Status s = check(m, behind, {}, as_given);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.reason().find("occupied space"), std::string::npos) << s.reason();
  Target deep = wallTarget();
  deep.position.x() += 0.22;
  EXPECT_FALSE(check(m, deep).ok());
}

// A target 5 cm behind the wall's face (within the map's own misfit band,
// 0.063 m at 5 cm voxels) beside a bump of scan noise on the wall (one voxel
// in front of the face, 7.5 cm to the side): checked 5 cm deep, the bump is
// 0.075 m off the target's plane, so not its own surface, and the pressed
// cage reaches into it. Moved out onto the face, the bump is the wall's.
TEST(Feasibility, ATargetJustBehindTheFaceOwnsTheFacesVoxels) {
  const WorldMap m = room([](const Vector3d& p) {
    const bool bump = p.x() >= kWallX - kRes && std::abs(p.y() - 2.075) < 0.5 * kRes &&
                      std::abs(p.z() - 1.525) < 0.5 * kRes;
    return bump ? Cell::Occupied : Cell::Free;
  });
  Target behind = wallTarget();
  behind.position.x() += 0.05;
  EXPECT_TRUE(check(m, behind).ok()) << check(m, behind).reason();
  FeasibilityOptions as_given;
  as_given.target_error_m = 0.0;
  const Status s = check(m, behind, {}, as_given);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.reason().find("occupied space at (2.98 2.08 1.53)"), std::string::npos) << s.reason();
}

// The scan puts points just in front of the wall (x in [2.95, 3.0): the
// voxel before its face is occupied), so the map's face is a voxel nearer
// than the wall. A target 0.13 m behind the wall (within the 0.15 m target
// error) is 0.18 m behind the map's face: it is still checked on the map's
// face (the voxels behind it the target's own), so it clears as on the exact
// map; as given it is refused on those voxels, and so is a target 0.22 m
// behind the face (0.15 m plus a voxel is the reach).
TEST(Feasibility, ATargetBehindAMapFaceAVoxelNearerThanTheWallIsCheckedOnTheMap) {
  const WorldMap m = room([](const Vector3d& p) {
    return p.x() >= kWallX - kRes ? Cell::Occupied : Cell::Free;
  });
  Target behind = wallTarget();
  behind.position.x() += 0.13;
  EXPECT_TRUE(check(m, behind).ok()) << check(m, behind).reason();
  FeasibilityOptions as_given;
  as_given.target_error_m = 0.0;
  EXPECT_FALSE(check(m, behind, {}, as_given).ok());
  Target deep = wallTarget();
  deep.position.x() += 0.22 - kRes;
  EXPECT_FALSE(check(m, deep).ok());
}

TEST(Feasibility, PipeAlongTheWallJustAboveTheSeatPutsTheCageOnIt) {
  // A 0.2 m pipe along y against the wall (axis x = 2.9). The compressed
  // cage centre is at (2.76, 1.5): 0.25 m below the axis it is
  // hypot(0.14, 0.25) - 0.1 - 0.2 = -0.013 m off the pipe, 0.40 m below it
  // hypot(0.14, 0.40) - 0.3 = +0.124 m.
  for (const double dz : {0.25, 0.40}) {
    const WorldMap m = room([dz](const Vector3d& p) {
      return std::hypot(p.x() - 2.9, p.z() - (1.5 + dz)) <= 0.1 ? Cell::Occupied : Cell::Free;
    });
    const Status s = check(m, wallTarget());
    if (dz < 0.3) {
      ASSERT_FALSE(s.ok());
      EXPECT_EQ(s.reason().rfind("infeasible: cage at the contact pose", 0), 0u) << s.reason();
      EXPECT_NE(s.reason().find("occupied space"), std::string::npos) << s.reason();
    } else {
      EXPECT_TRUE(s.ok()) << s.reason();
    }
  }
}

TEST(Feasibility, ACylinderTargetsNormalTiltedAlongItsAxisKeepsTheSeatOnTheCylinder) {
  // A 4 m tank, axis z through (6.3, 2.0): its face at x = 2.3 in front of
  // the target. The map's normal is 10 deg off, tilted down along the axis
  // (the robustness envelope's normal error). Its radial part still points
  // at the axis, so the model is the tank through the target point and the
  // level, compressed cage keeps 0.04 m. Built from the tilted normal
  // itself, the centre sat 4 (1 - cos 10 deg) = 0.06 m nearer: the point
  // inside its own model and the cage 0.02 m into it.
  const WorldMap m = room([](const Vector3d& p) {
    return std::hypot(p.x() - 6.3, p.y() - 2.0) <= 4.0 ? Cell::Occupied : Cell::Free;
  });
  const double a = 10.0 * M_PI / 180.0;
  const Target t = cylinderTarget("tank", Vector3d(2.3, 2.0, 1.5),
                                  Vector3d(-std::cos(a), 0.0, -std::sin(a)), 4.0, Vector3d::UnitZ());
  const Status s = check(m, t);
  EXPECT_TRUE(s.ok()) << s.reason();
}

TEST(Feasibility, SeatBelowTheCrestOfALargePipeFailsOnThePipeItself) {
  // A 0.8 m pipe along y, axis (2.4, *, 1.5), 0.2 m in front of the wall.
  // At the equator the cage keeps 0.04 m; a seat 5 cm below the crest, probe
  // horizontal, puts the cage centre at (1.966, 1.85): hypot(0.434, 0.35) -
  // 0.4 - 0.2 = -0.043 m, into the pipe.
  const WorldMap m = room([](const Vector3d& p) {
    return std::hypot(p.x() - 2.4, p.z() - 1.5) <= 0.4 ? Cell::Occupied : Cell::Free;
  });
  const Target eq =
      cylinderTarget("equator", Vector3d(2.0, 2.0, 1.5), -Vector3d::UnitX(), 0.4, Vector3d::UnitY());
  EXPECT_TRUE(check(m, eq).ok()) << check(m, eq).reason();

  const double dx = std::sqrt(0.4 * 0.4 - 0.35 * 0.35);
  Target crest = eq;
  crest.id = "crest";
  crest.position = Vector3d(2.4 - dx, 2.0, 1.85);
  crest.normal = Vector3d(-dx, 0, 0.35) / 0.4;  // radial: the model is the pipe
  const Status s = check(m, crest);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.reason().rfind("infeasible: cage at the contact pose", 0), 0u) << s.reason();
  EXPECT_NE(s.reason().find("0.043 m into the target's own surface (cylinder of radius 0.40 m)"),
            std::string::npos)
      << s.reason();
  // Typed as a flat target facing -x: the pipe in front of that plane is in
  // the map, and the map refuses it.
  Target typed = crest;
  typed.surface = SurfaceType::Plane;
  typed.normal = -Vector3d::UnitX();
  const Status t = check(m, typed);
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.reason().find("contact pose"), std::string::npos) << t.reason();
  EXPECT_NE(t.reason().find("occupied space"), std::string::npos) << t.reason();
}

TEST(Feasibility, BeamBesideTheSeatBlocksTheDetachSwingTowardsIt) {
  // A beam out of the wall 0.3 m at y in [1.65, 1.75], beside a seat at
  // y = 2: the cage (y >= 1.8 at contact) clears it by 0.05 m; a positive
  // twist (31.6 deg, the flat-surface cap for 0.03 m) swings the body
  // 0.27 sin(31.6 deg) = 0.14 m towards -y, onto it. Twisting the other way
  // is free.
  const WorldMap m = room([](const Vector3d& p) {
    return p.x() > 2.7 && p.y() > 1.65 && p.y() < 1.75 ? Cell::Occupied : Cell::Free;
  });
  ContactManeuver mv;
  mv.detach_yaw_deg = 60.0;
  const Status s = check(m, wallTarget(), mv);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.reason().rfind("infeasible: cage in the detach swing (31.6 deg", 0), 0u) << s.reason();
  mv.detach_yaw_deg = -60.0;
  EXPECT_TRUE(check(m, wallTarget(), mv).ok()) << check(m, wallTarget(), mv).reason();
  mv.detach = false;  // a procedure without <Detach>
  mv.detach_yaw_deg = 60.0;
  EXPECT_TRUE(check(m, wallTarget(), mv).ok());
}

TEST(Feasibility, NarrowSlotFitsTheCageOnlyWhenWideEnough) {
  // A slot 0.6 m deep into the room between two plates, centred on the seat.
  auto slot = [](double width) {
    return room([width](const Vector3d& p) {
      return p.x() > 2.4 && std::abs(p.y() - 2.0) > 0.5 * width ? Cell::Occupied : Cell::Free;
    });
  };
  ContactManeuver straight;
  straight.detach_yaw_deg = 0.0;  // no twist: straight back out of the slot
  // 0.50 m: 0.05 m each side of the cage.
  EXPECT_TRUE(check(slot(0.50), wallTarget(), straight).ok())
      << check(slot(0.50), wallTarget(), straight).reason();
  // The twist swings the cage 0.14 m sideways: not in a 0.50 m slot.
  const Status swing = check(slot(0.50), wallTarget());
  ASSERT_FALSE(swing.ok());
  EXPECT_NE(swing.reason().find("detach swing"), std::string::npos) << swing.reason();
  // 0.40 m (plate faces at y = 2 +- 0.20): the cage touches them at contact.
  const Status narrow = check(slot(0.40), wallTarget(), straight);
  ASSERT_FALSE(narrow.ok());
  EXPECT_NE(narrow.reason().find("contact pose"), std::string::npos) << narrow.reason();
}

TEST(Feasibility, BarAcrossTheCorridorFailsTheApproachNotTheContact) {
  // A bar along y at x [2.35, 2.45], z [1.70, 1.80]: 0.20 m above the
  // probe line where the body passes between the standoff (x = 2.23) and
  // the contact (x = 2.76), hypot(0.31, 0.20) - 0.2 = 0.17 m from the
  // contact pose.
  const WorldMap m = room([](const Vector3d& p) {
    return p.x() > 2.35 && p.x() < 2.45 && p.z() > 1.70 && p.z() < 1.80 ? Cell::Occupied
                                                                          : Cell::Free;
  });
  const Status s = check(m, wallTarget());
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.reason().rfind("infeasible: cage on the approach corridor (standoff 0.50 m", 0), 0u)
      << s.reason();
  // A standoff of 0.15 m (body at x = 2.58: hypot(0.13, 0.20) - 0.2 = 0.039
  // m) and a short detach pull-back (0.10 m) stay clear of it.
  ContactManeuver close;
  close.standoff_m = 0.15;
  close.detach_standoff_m = 0.15;
  close.detach_back_m = 0.10;
  EXPECT_TRUE(check(m, wallTarget(), close).ok()) << check(m, wallTarget(), close).reason();
}

TEST(Feasibility, UnknownSpaceInFrontOfTheSeatCountsAsOccupiedByDefault) {
  const WorldMap m = room([](const Vector3d& p) {
    return p.x() > 2.85 && std::abs(p.y() - 2.2) < 0.05 && std::abs(p.z() - 1.5) < 0.05
               ? Cell::Unknown
               : Cell::Free;
  });
  const Status s = check(m, wallTarget());
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.reason().find("unknown space"), std::string::npos) << s.reason();
  FeasibilityOptions o;
  o.unknown_is_occupied = false;
  EXPECT_TRUE(check(m, wallTarget(), {}, o).ok());
}

TEST(Feasibility, IsCheapAndNeedsAMap) {
  const WorldMap m = room([](const Vector3d&) { return Cell::Free; });
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < 20; ++i) EXPECT_TRUE(check(m, wallTarget(1.0 + 0.1 * i)).ok());
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / 20;
  EXPECT_LT(ms, 50.0);
  std::printf("checkFeasible: %.2f ms per target (5 cm voxels)\n", ms);
  EXPECT_TRUE(check(WorldMap{}, wallTarget()).ok());  // cloud only: nothing to check
}

}  // namespace
}  // namespace aerondt::mission
