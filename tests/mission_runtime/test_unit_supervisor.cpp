// Safety supervisor detectors, stepped by hand (as PX4 tests its failsafe
// state machine): each trips on its fault just past its threshold and stays
// quiet just below it. The scenario tests (test_scenario_supervisor_*) inject
// the same faults in the simulator.
#include "supervisor/response_table.hpp"
#include "supervisor/supervisor.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

namespace aerondt::mission::supervisor {
namespace {

constexpr double kDt = 0.005;  // the 200 Hz control tick the runtime feeds

VehicleInfo vehicle() {
  VehicleInfo v;
  v.mass_kg = 2.3;
  v.thrust_coefficient = 1e-5;
  return v;
}

/// A hovering vehicle: rotor speeds for m g, the IMU reading +g, tiny noise
/// in the pose so it is not frozen.
struct Hover {
  Telemetry tel;
  Sample s;
  int k = 0;
  explicit Hover(const VehicleInfo& v) {
    const double w = std::sqrt(v.mass_kg * kGravity / (4.0 * v.thrust_coefficient));
    tel.rotor_speed_radps = {w, w, w, w};
    tel.imu_specific_force_body = Eigen::Vector3d(0, 0, kGravity);
    tel.pose.position = Eigen::Vector3d(1, 0, 1.4);
    s.tel = &tel;
    s.p_reference = tel.pose.position;
    s.p_nominal = tel.pose.position;
  }
  Sample& next() {
    ++k;
    s.t_s = k * kDt;
    tel.t_s = s.t_s;
    tel.pose.position.z() = 1.4 + 1e-4 * ((k % 7) - 3);
    return s;
  }
};

template <class D>
int ticksUntilTrip(D& d, Hover& h, int max_ticks, const std::function<void(Hover&)>& set) {
  for (int i = 0; i < max_ticks; ++i) {
    Sample& s = h.next();
    set(h);
    if (d.update(s)) return i + 1;
  }
  return -1;
}

TEST(SupervisorOscillation, GrowingRollOscillationTrips) {
  OscillationDetector d(0.6);
  Hover h(vehicle());
  // 3 Hz roll-rate oscillation growing 30 % per period from 0.3 rad/s.
  const int n = ticksUntilTrip(d, h, 2000, [](Hover& x) {
    const double t = x.k * kDt;
    x.tel.twist.angular_body.x() = 0.3 * std::pow(1.3, 3.0 * t) * std::sin(2 * M_PI * 3.0 * t);
  });
  ASSERT_GT(n, 0);
  EXPECT_LT(n * kDt, 3.0);  // before it reaches 2.5 rad/s (at ~2.7 s)
}

TEST(SupervisorOscillation, SteadyOscillationBelowTheLimitIsQuiet) {
  OscillationDetector d(0.6);
  Hover h(vehicle());
  EXPECT_EQ(ticksUntilTrip(d, h, 4000, [](Hover& x) {
              x.tel.twist.angular_body.y() = 0.5 * std::sin(2 * M_PI * 3.0 * x.k * kDt);
            }),
            -1);
}

TEST(SupervisorOscillation, RingDownAfterAReleaseIsQuiet) {
  // The magnet letting go: a 1.5 rad/s kick ringing down at 3 Hz.
  OscillationDetector d(0.6);
  Hover h(vehicle());
  EXPECT_EQ(ticksUntilTrip(d, h, 1000, [](Hover& x) {
              const double t = x.k * kDt;
              x.tel.twist.angular_body.y() = 1.5 * std::exp(-2.0 * t) * std::sin(2 * M_PI * 3.0 * t);
            }),
            -1);
}

TEST(SupervisorOscillation, ThreeGrowingPeaksOfABounceAreQuietAFourthTrips) {
  // A probe bouncing on touch-down in turbulence: the pitch rate's peaks grow
  // three half-cycles in a row to 0.68 rad/s and ring down (paper campaign
  // seed 9). A fourth growing half-cycle is an oscillation building up.
  const auto fly = [](std::vector<double> peaks) {
    OscillationDetector d(0.6);
    Hover h(vehicle());
    const double half = 1.0 / 6.0;  // 3 Hz
    return ticksUntilTrip(d, h, static_cast<int>(peaks.size() * half / kDt) + 40, [&](Hover& x) {
      const double t = x.k * kDt;
      const auto i = std::min(peaks.size() - 1, static_cast<std::size_t>(t / half));
      x.tel.twist.angular_body.y() = peaks[i] * std::sin(2 * M_PI * 3.0 * t);
    });
  };
  EXPECT_EQ(fly({0.45, 0.52, 0.6, 0.68, 0.5, 0.35, 0.25, 0.2}), -1);
  EXPECT_GT(fly({0.45, 0.52, 0.6, 0.68, 0.78, 0.6, 0.4, 0.3}), 0);
}

TEST(SupervisorOscillation, PressingOnTheWallAFourthGrowingPeakIsQuietAFifthTrips) {
  // A stiff, fast vehicle bouncing on the wall in turbulence rang up four
  // growing peaks by chance (paper campaign seeds 1 and 1001); the wall holds
  // a pressing vehicle, so there it takes five. The probe pressed 1.5 N at
  // first and leaves the wall for good from t = 0.6 s: the hold keeps the
  // count at five for kPressingHoldS after the last press.
  const auto fly = [](std::vector<double> peaks, bool contact_phase) {
    OscillationDetector d(0.6);
    Hover h(vehicle());
    h.s.state = contact_phase ? InspectionState::Measure : InspectionState::Approach;
    h.s.has_target = true;
    h.s.target_normal = -Eigen::Vector3d::UnitX();
    const double half = 1.0 / 6.0;  // 3 Hz
    return ticksUntilTrip(d, h, static_cast<int>(peaks.size() * half / kDt) + 40, [&](Hover& x) {
      const double t = x.k * kDt;
      const auto i = std::min(peaks.size() - 1, static_cast<std::size_t>(t / half));
      x.tel.twist.angular_body.y() = peaks[i] * std::sin(2 * M_PI * 3.0 * t);
      x.s.force_est_world = t < 0.6 ? Eigen::Vector3d(-1.5, 0, 0) : Eigen::Vector3d::Zero();  // along the outward normal
    });
  };
  const std::vector<double> four{0.45, 0.52, 0.6, 0.68, 0.78, 0.6, 0.4, 0.3};
  const std::vector<double> five{0.45, 0.52, 0.6, 0.68, 0.78, 0.9, 0.6, 0.4};
  EXPECT_EQ(fly(four, true), -1);
  EXPECT_GT(fly(five, true), 0);
  // The same force outside a contact phase counts four, as in free flight.
  EXPECT_GT(fly(four, false), 0);
}

TEST(SupervisorOscillation, SlowRampIsNoOscillation) {
  // A rate rising steadily over 2 s (a manoeuvre) never closes a half-cycle.
  OscillationDetector d(0.6);
  Hover h(vehicle());
  EXPECT_EQ(ticksUntilTrip(d, h, 400, [](Hover& x) { x.tel.twist.angular_body.x() = 0.5 * x.k * kDt; }), -1);
}

TEST(SupervisorOscillation, RateBeyondUnstableTripsAtOnce) {
  OscillationDetector d(0.6);
  Hover h(vehicle());
  EXPECT_EQ(ticksUntilTrip(d, h, 10,
                           [](Hover& x) {
                             x.tel.twist.angular_body.x() =
                                 OscillationDetector::kUnstableRateRadps + 0.1;
                           }),
            1);
}

TEST(SupervisorCollision, StrikeSpikeTripsAndHoverIsQuiet) {
  const VehicleInfo v = vehicle();
  CollisionDetector d(v);
  Hover h(v);
  EXPECT_EQ(ticksUntilTrip(d, h, 400, [](Hover&) {}), -1);
  // A 30 N cage strike along -x for 20 ms.
  int n = ticksUntilTrip(d, h, 4, [&](Hover& x) {
    x.tel.imu_specific_force_body = Eigen::Vector3d(-30.0 / v.mass_kg, 0, kGravity);
  });
  EXPECT_EQ(n, CollisionDetector::kSamples);
}

TEST(SupervisorCollision, LandingTheGroundPushingUpIsNoStrikeASideStrikeIs) {
  // A sortie landing read 9.9 m/s^2 upward as the cage met the floor (plant
  // scan survey, seed 3) and ended the survey. Landing, the ground pushing up
  // is the touchdown; a strike from the side still trips, and outside Land
  // the same upward spike does.
  const VehicleInfo v = vehicle();
  const auto spike = [&](InspectionState st, const Eigen::Vector3d& f_n) {
    CollisionDetector d(v);
    Hover h(v);
    h.s.state = st;
    (void)ticksUntilTrip(d, h, 400, [](Hover&) {});
    return ticksUntilTrip(d, h, 4, [&](Hover& x) {
      x.tel.imu_specific_force_body = Eigen::Vector3d(0, 0, kGravity) + f_n / v.mass_kg;
      x.s.force_est_world = f_n;
    });
  };
  EXPECT_EQ(spike(InspectionState::Land, {0, 0, 30.0}), -1);
  EXPECT_EQ(spike(InspectionState::Land, {-30.0, 0, 0}), CollisionDetector::kSamples);
  EXPECT_EQ(spike(InspectionState::ReturnHome, {0, 0, 30.0}), CollisionDetector::kSamples);
}

TEST(SupervisorCollision, ThrustCoefficientErrorIsNoStrike) {
  // 10 % less thrust than the nominal c_f says: a constant residual of ~1 m/s^2
  // that the high-pass removes.
  const VehicleInfo v = vehicle();
  CollisionDetector d(v);
  Hover h(v);
  h.tel.imu_specific_force_body = Eigen::Vector3d(0, 0, 0.9 * kGravity);
  EXPECT_EQ(ticksUntilTrip(d, h, 2000, [](Hover&) {}), -1);
}

TEST(SupervisorCollision, ForceEstimateJumpTrips) {
  const VehicleInfo v = vehicle();
  CollisionDetector d(v);
  Hover h(v);
  (void)ticksUntilTrip(d, h, 100, [](Hover&) {});
  EXPECT_GT(ticksUntilTrip(d, h, 100,
                           [](Hover& x) {
                             x.s.force_est_world = Eigen::Vector3d(CollisionDetector::kJumpN + 1, 0, 0);
                           }),
            0);
}

TEST(SupervisorOverforce, SustainedAboveTheLimitTrips) {
  OverforceDetector d;
  Hover h(vehicle());
  h.s.force_limit_n = 8.0;
  // A 30 ms excursion is tolerated, a sustained one is not.
  EXPECT_EQ(ticksUntilTrip(d, h, 6, [](Hover& x) { x.s.force_est_world = Eigen::Vector3d(9, 0, 0); }), -1);
  EXPECT_EQ(ticksUntilTrip(d, h, 1, [](Hover& x) { x.s.force_est_world = Eigen::Vector3d(7, 0, 0); }), -1);
  const int n = ticksUntilTrip(d, h, 100, [](Hover& x) { x.s.force_est_world = Eigen::Vector3d(9, 0, 0); });
  EXPECT_NEAR(n * kDt, OverforceDetector::kSustainS, 1.5 * kDt);
}

TEST(SupervisorTelemetry, StaleAndFrozenTrip) {
  {
    TelemetryWatchdog d;
    Hover h(vehicle());
    (void)d.update(h.next());
    const double t0 = h.tel.t_s;
    const int n = ticksUntilTrip(d, h, 100, [t0](Hover& x) { x.tel.t_s = t0 - kDt; });
    EXPECT_NEAR(n * kDt, TelemetryWatchdog::kStaleS, 2 * kDt);
  }
  {
    TelemetryWatchdog d;
    Hover h(vehicle());
    EXPECT_EQ(ticksUntilTrip(d, h, 400, [](Hover&) {}), -1);  // live: noisy pose
    Telemetry frozen = h.tel;
    // The stamp advances, the pose repeats: holding still (a kinematic
    // vehicle at rest) is not frozen...
    EXPECT_EQ(ticksUntilTrip(d, h, 200, [&](Hover& x) {
                const double t = x.tel.t_s;
                x.tel = frozen;
                x.tel.t_s = t + kDt;
              }),
              -1);
    // ...while the reference moves away (0.5 m/s) it is: the trip comes
    // once the reference has left by kFrozenMoveM.
    const Eigen::Vector3d ref0 = h.s.p_reference;
    int k = 0;
    const int n = ticksUntilTrip(d, h, 200, [&](Hover& x) {
      const double t = x.tel.t_s;
      x.tel = frozen;
      x.tel.t_s = t + kDt;
      x.s.p_reference = ref0 + Eigen::Vector3d(0.5 * kDt * ++k, 0, 0);
    });
    ASSERT_GT(n, 0);
    EXPECT_NEAR(n * kDt, TelemetryWatchdog::kFrozenMoveM / 0.5, 2 * kDt);
  }
  {
    TelemetryWatchdog d;
    Hover h(vehicle());
    Sample& s = h.next();
    h.tel.pose.position.y() = std::nan("");
    EXPECT_TRUE(d.update(s));
  }
}

TEST(SupervisorTracking, RunawayTripsAndShortExcursionDoesNot) {
  TrackingDetector d;
  Hover h(vehicle());
  const Eigen::Vector3d ref = h.s.p_reference;
  EXPECT_EQ(ticksUntilTrip(d, h, 150, [&](Hover& x) { x.s.p_reference = ref + Eigen::Vector3d(0, 0.35, 0); }), -1);
  EXPECT_EQ(ticksUntilTrip(d, h, 10, [&](Hover& x) { x.s.p_reference = ref; }), -1);
  const int n = ticksUntilTrip(d, h, 400, [&](Hover& x) { x.s.p_reference = ref + Eigen::Vector3d(0, 0.35, 0); });
  EXPECT_NEAR(n * kDt, TrackingDetector::kSustainS, 3 * kDt);
  EXPECT_EQ(ticksUntilTrip(d, h, 1, [&](Hover& x) { x.s.p_reference = ref + Eigen::Vector3d(0, 0.7, 0); }), 1);
}

/// The vehicle facing a wall at x = 2 (normal -x), its probe tip on it.
void onWall(Hover& h, const VehicleInfo& v) {
  h.s.has_target = true;
  h.s.target_position = Eigen::Vector3d(2, 0, 1.4);
  h.s.target_normal = Eigen::Vector3d(-1, 0, 0);
  h.tel.pose.position = Eigen::Vector3d(2 - v.probe_tip_body.x(), 0, 1.4);
  h.s.p_nominal = h.tel.pose.position;
}

/// The tip held on that wall while the reference has left it 0.3 m and the
/// estimate pulls toward the wall (+x): a hood that did not let go.
std::function<void(Hover&)> heldOnWall(const VehicleInfo& v) {
  return [tip_x = v.probe_tip_body.x()](Hover& x) {
    x.tel.pose.position.x() = 2 - tip_x;
    x.s.p_nominal = x.tel.pose.position + Eigen::Vector3d(-0.3, 0, 0);
    x.s.force_est_world = Eigen::Vector3d(3.0, 0, 0);
  };
}

TEST(SupervisorHeldProbe, PullAwayWithoutReleaseTrips) {
  const VehicleInfo v = vehicle();
  HeldProbeDetector d(v);
  Hover h(v);
  onWall(h, v);
  const auto held = heldOnWall(v);
  // Contact wanted: never judged.
  h.s.state = InspectionState::Measure;
  EXPECT_EQ(ticksUntilTrip(d, h, 800, held), -1);
  h.s.state = InspectionState::SafeStop;
  const int n = ticksUntilTrip(d, h, 800, held);
  EXPECT_NEAR(n * kDt, HeldProbeDetector::kSustainS, 2 * kDt);
}

// A contact step's own back-off (MoveForward's no_contact, Measure's
// failure) wants no contact any more: a hood holding the probe there is
// judged like in a safe stop (plant campaign seed 17: 9 N of pull for 20 s,
// unseen, then the cage swung into the pipe when it let go).
TEST(SupervisorHeldProbe, JudgedInAContactStepsOwnBackOff) {
  const VehicleInfo v = vehicle();
  HeldProbeDetector d(v);
  Hover h(v);
  onWall(h, v);
  const auto held = heldOnWall(v);
  h.s.state = InspectionState::MoveForward;
  EXPECT_EQ(ticksUntilTrip(d, h, 800, held), -1);
  h.s.backing_off = true;
  const int n = ticksUntilTrip(d, h, 800, held);
  EXPECT_NEAR(n * kDt, HeldProbeDetector::kSustainS, 2 * kDt);
}

TEST(SupervisorHeldProbe, ReleasedProbeIsQuiet) {
  const VehicleInfo v = vehicle();
  HeldProbeDetector d(v);
  Hover h(v);
  onWall(h, v);
  h.s.state = InspectionState::Detach;
  // The body follows the reference: no lag, no pull.
  EXPECT_EQ(ticksUntilTrip(d, h, 800, [](Hover& x) { x.s.p_nominal = x.tel.pose.position; }), -1);
}

/// Pressing the wall (facing -x) with `f` N, as the force estimate reads it.
std::function<void(Hover&)> pressing(double f) {
  return [f](Hover& x) { x.s.force_est_world = Eigen::Vector3d(-f, 0, 0); };
}

TEST(SupervisorContactLoss, LostWhileMeasuringTripsBounceAndHeldPullDoNot) {
  const VehicleInfo v = vehicle();
  ContactLossDetector d(v);
  Hover h(v);
  onWall(h, v);
  h.s.state = InspectionState::Measure;
  const Eigen::Vector3d seat = h.tel.pose.position;
  const auto off = [&seat](double f, double out_m) {  // the tip out_m off its seat (the wall is at +x)
    return [&seat, f, out_m](Hover& x) {
      x.tel.pose.position = seat - Eigen::Vector3d(out_m, 0, 0);
      x.s.force_est_world = Eigen::Vector3d(-f, 0, 0);
    };
  };
  EXPECT_EQ(ticksUntilTrip(d, h, 100, pressing(2.0)), -1);
  EXPECT_EQ(ticksUntilTrip(d, h, 200, off(0.0, 0.03)), -1);  // a 1 s bounce
  EXPECT_EQ(ticksUntilTrip(d, h, 100, off(2.0, 0.0)), -1);
  // The hood holds the probe on the wall while the vehicle pulls 2 N: 4 s, no loss.
  EXPECT_EQ(ticksUntilTrip(d, h, 800, off(-2.0, 0.005)), -1);
  EXPECT_EQ(ticksUntilTrip(d, h, 100, off(2.0, 0.0)), -1);
  const int n = ticksUntilTrip(d, h, 800, off(0.0, 0.03));
  EXPECT_NEAR(n * kDt, ContactLossDetector::kSustainS, 2 * kDt);
}

TEST(SupervisorContactLoss, MeasuresOwnBackOffIsNoLoss) {
  // Measure failed (slipped) and backs off: the force falls as it should.
  const VehicleInfo v = vehicle();
  ContactLossDetector d(v);
  Hover h(v);
  onWall(h, v);
  h.s.state = InspectionState::Measure;
  EXPECT_EQ(ticksUntilTrip(d, h, 100, pressing(2.0)), -1);
  h.s.backing_off = true;
  EXPECT_EQ(ticksUntilTrip(d, h, 1000, pressing(0.0)), -1);  // 5 s off the surface
}

TEST(SupervisorContactRunaway, TiltWhilePressingTripsNotOffTheSurface) {
  const VehicleInfo v = vehicle();
  ContactRunawayDetector d;
  Hover h(v);
  onWall(h, v);
  h.s.state = InspectionState::Measure;
  const auto pose = [](double pitch_deg, double f) {
    return [pitch_deg, f](Hover& x) {
      x.tel.pose.orientation = Eigen::Quaterniond(
          Eigen::AngleAxisd(pitch_deg * M_PI / 180.0, Eigen::Vector3d::UnitY()));
      x.s.force_est_world = Eigen::Vector3d(-f, 0, 0);
    };
  };
  // Pressing at the tilts the measured runs of the envelope reach (up to 12 deg).
  EXPECT_EQ(ticksUntilTrip(d, h, 400, pose(12.0, 2.0)), -1);
  // Tilted as much, the probe off the surface (a gust in PrepareContact).
  EXPECT_EQ(ticksUntilTrip(d, h, 400, pose(20.0, 0.5)), -1);
  // The detach twist tilts as it pries, pulling on the hood: no runaway.
  h.s.state = InspectionState::Detach;
  EXPECT_EQ(ticksUntilTrip(d, h, 400, pose(20.0, -4.0)), -1);
  // Detach pressing and tilting is one (campaign seed 7089: 2 -> 9 N, 21 deg).
  d.reset();
  EXPECT_GT(ticksUntilTrip(d, h, 400, pose(14.0, 5.0)), 0);
  d.reset();
  h.s.state = InspectionState::Measure;
  const int n = ticksUntilTrip(d, h, 400, pose(13.0, 6.0));
  ASSERT_GT(n, 0);
  EXPECT_NEAR(n * kDt, ContactRunawayDetector::kSustainS, 2 * kDt);
  // Roll counts as much as pitch (the vehicle also yaws and rolls about the tip).
  d.reset();
  const int m = ticksUntilTrip(d, h, 400, [](Hover& x) {
    x.tel.pose.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()));
    x.s.force_est_world = Eigen::Vector3d(-3.0, 0, 0);
  });
  EXPECT_GT(m, 0);
}

TEST(SupervisorContactRunaway, YawAboutThePinnedProbeTripsItsReferencesTwistDoesNot) {
  // Pressing level, the body yawed off its reference (facing +x, yaw 0).
  const VehicleInfo v = vehicle();
  ContactRunawayDetector d;
  Hover h(v);
  onWall(h, v);
  h.s.state = InspectionState::Measure;
  const auto yawed = [](double yaw_deg, double ref_deg, double f) {
    return [=](Hover& x) {
      x.tel.pose.orientation =
          Eigen::Quaterniond(Eigen::AngleAxisd(yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()));
      x.s.nominal_yaw_rad = ref_deg * M_PI / 180.0;
      x.s.force_est_world = Eigen::Vector3d(-f, 0, 0);
    };
  };
  // The yaw wander of measured runs in turbulence x2.5 (up to 12 deg).
  EXPECT_EQ(ticksUntilTrip(d, h, 400, yawed(-12.0, 0.0, 5.0)), -1);
  // Yawed as much off the surface (the probe not pressed): no runaway.
  EXPECT_EQ(ticksUntilTrip(d, h, 400, yawed(-30.0, 0.0, 0.5)), -1);
  // The detach twist: 40 deg of yaw its reference asks for.
  h.s.state = InspectionState::Detach;
  EXPECT_EQ(ticksUntilTrip(d, h, 400, yawed(-40.0, -38.0, 3.0)), -1);
  // 16 deg off the reference while pressing 4 N (seed 7151 went on to 45).
  h.s.state = InspectionState::MoveForward;
  d.reset();
  const int n = ticksUntilTrip(d, h, 400, yawed(-16.0, 0.0, 4.0));
  ASSERT_GT(n, 0);
  EXPECT_NEAR(n * kDt, ContactRunawayDetector::kSustainS, 2 * kDt);
}

TEST(SupervisorTable, EveryDetectorHasAResponseAndTheLadderClimbs) {
  for (Detector d : {Detector::Oscillation, Detector::Collision, Detector::Overforce,
                     Detector::Telemetry, Detector::Tracking, Detector::HeldProbe,
                     Detector::ContactLoss, Detector::ContactRunaway, Detector::Software}) {
    const Response r = responseFor(d);
    EXPECT_LE(static_cast<int>(r.first), static_cast<int>(r.last)) << toString(d);
  }
  EXPECT_EQ(responseFor(Detector::Telemetry).first, Rung::Land);  // nothing to hold on
  EXPECT_FALSE(responseFor(Detector::ContactLoss).ends_mission);
  EXPECT_TRUE(responseFor(Detector::Collision).ends_mission);
  EXPECT_TRUE(responseFor(Detector::ContactRunaway).ends_mission);
}

TEST(Supervisor, NominalHoverIsQuietAndTelemetryIsJudgedFirst) {
  const VehicleInfo v = vehicle();
  Supervisor sup(v);
  Hover h(v);
  for (int i = 0; i < 2000; ++i) ASSERT_FALSE(sup.update(h.next())) << i;
  h.tel.pose.position.y() = std::nan("");
  h.s.p_reference.y() = 100.0;  // tracking would trip too
  const auto f = sup.update(h.next());
  ASSERT_TRUE(f);
  EXPECT_EQ(f->detector, Detector::Telemetry);
}

}  // namespace
}  // namespace aerondt::mission::supervisor
