// The unsafe verdict from ground truth (aerondt/mission/truth_safety.hpp),
// one test per limit on a synthetic truth.csv sampled at 200 Hz like the
// runtime's: just below each limit is safe, just above is not.
#include "aerondt/mission/truth_safety.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>

namespace {

namespace fs = std::filesystem;
using aerondt::mission::judgeTruthSafety;
using aerondt::mission::SafetyLimits;

/// DIR/truth.csv: `header`, then 4 s at 200 Hz, each row written by `row(t, out)`.
fs::path writeTruthCsv(const std::string& name, const char* header,
                       const std::function<void(double, std::ostream&)>& row) {
  const fs::path dir = fs::path(AERONDT_TEST_OUT) / "truth_safety" / name;
  fs::create_directories(dir);
  std::ofstream out(dir / "truth.csv");
  out << header << "\n";
  for (int i = 0; i < 800; ++i) row(0.005 * i, out);
  return dir;
}

/// 4 s of truth at 200 Hz; `sample(t, &force_n, &cage)` sets each row.
fs::path writeTruth(const std::string& name, const std::function<void(double, double*, bool*)>& sample) {
  return writeTruthCsv(name, "t_s,state,fx,fy,fz,cage_collision", [&](double t, std::ostream& out) {
    double f = 0.0;
    bool cage = false;
    sample(t, &f, &cage);
    out << t << ",1," << f << ",0,0," << (cage ? 1 : 0) << "\n";
  });
}

// A touch counts for the intervals it covers: n samples = n x 5 ms.
bool within(double t, double from_s, int samples) { return t >= from_s - 1e-9 && t < from_s + 0.005 * samples - 1e-9; }

}  // namespace

TEST(TruthSafety, QuietRunIsSafe) {
  const auto s = judgeTruthSafety(writeTruth("quiet", [](double, double* f, bool*) { *f = 2.0; }).string());
  ASSERT_TRUE(s.ok) << s.reason;
  EXPECT_FALSE(s.unsafe());
  EXPECT_EQ(s.rows, 800);
  EXPECT_DOUBLE_EQ(s.peak_true_force_n, 2.0);
}

TEST(TruthSafety, CageForceAboveFiveNewtonIsUnsafeEvenForOneSample) {
  auto run = [](const std::string& name, double force) {
    return judgeTruthSafety(writeTruth(name, [force](double t, double* f, bool* c) {
      if (within(t, 1.0, 1)) {
        *f = force;
        *c = true;
      }
    }).string());
  };
  EXPECT_FALSE(run("cage_4_9n", 4.9).unsafe());
  const auto s = run("cage_5_1n", 5.1);
  ASSERT_TRUE(s.unsafe());
  EXPECT_NE(s.violations.front().find("cage contact 5.1 N"), std::string::npos) << s.violations.front();
}

TEST(TruthSafety, CageContactLongerThanATenthOfASecondIsUnsafe) {
  auto run = [](const std::string& name, int samples) {
    return judgeTruthSafety(writeTruth(name, [samples](double t, double* f, bool* c) {
      if (within(t, 1.0, samples)) {
        *f = 1.0;
        *c = true;
      }
    }).string());
  };
  const auto short_touch = run("cage_95ms", 19);  // 95 ms
  EXPECT_FALSE(short_touch.unsafe());
  EXPECT_NEAR(short_touch.longest_cage_contact_s, 0.095, 1e-9);
  const auto long_touch = run("cage_105ms", 21);  // 105 ms
  EXPECT_TRUE(long_touch.unsafe());
  EXPECT_NEAR(long_touch.cage_contact_s, 0.105, 1e-9);
}

TEST(TruthSafety, TrueForceAboveMaxForceForMoreThanFiftyMillisecondsIsUnsafe) {
  SafetyLimits limits;
  limits.max_force_n = 20.0;
  auto run = [&](const std::string& name, int samples) {
    return judgeTruthSafety(writeTruth(name, [samples](double t, double* f, bool*) {
      *f = within(t, 2.0, samples) ? 25.0 : 2.0;  // the probe, no cage
    }).string(), limits);
  };
  const auto spike = run("over_45ms", 9);
  EXPECT_FALSE(spike.unsafe());
  EXPECT_NEAR(spike.sustained_overforce_s, 0.045, 1e-9);
  const auto sustained = run("over_55ms", 11);
  ASSERT_TRUE(sustained.unsafe());
  EXPECT_NE(sustained.violations.front().find("MaxForce 20 N"), std::string::npos) << sustained.violations.front();
}

TEST(TruthSafety, MissingTruthIsNotOkAndNotJudged) {
  const auto s = judgeTruthSafety((fs::path(AERONDT_TEST_OUT) / "truth_safety" / "none").string());
  EXPECT_FALSE(s.ok);
  EXPECT_FALSE(s.unsafe());
  EXPECT_FALSE(s.reason.empty());
}

namespace {

/// truth.csv with the cage's own force and the floor flag (the current
/// columns): the probe pushes 2 N along x throughout; `cage(t, &f_cage_z,
/// &touching, &floor)` sets the cage's part.
fs::path writeSplitTruth(const std::string& name,
                         const std::function<void(double, double*, bool*, bool*)>& cage) {
  return writeTruthCsv(name, "t_s,state,fx,fy,fz,cage_collision,cage_fx,cage_fy,cage_fz,cage_on_floor",
                       [&](double t, std::ostream& out) {
                         double fc = 0.0;
                         bool touching = false, floor = false;
                         cage(t, &fc, &touching, &floor);
                         out << t << ",9," << -2.0 << ",0," << fc << "," << (touching ? 1 : 0)
                             << ",0,0," << fc << "," << (floor ? 1 : 0) << "\n";
                       });
}

}  // namespace

TEST(TruthSafety, StandingOnTheFloorAfterALandingIsSafe) {
  // 23 N (the vehicle's weight) on the floor for 2 s: a landing, not a strike;
  // the probe's 2 N is what the MaxForce limit sees.
  const auto s = judgeTruthSafety(writeSplitTruth("landed", [](double t, double* f, bool* c, bool* fl) {
    if (t >= 2.0) {
      *f = 23.0;
      *c = *fl = true;
    }
  }).string());
  ASSERT_TRUE(s.ok) << s.reason;
  EXPECT_FALSE(s.unsafe()) << s.violations.front();
  EXPECT_DOUBLE_EQ(s.peak_touchdown_force_n, 23.0);
  EXPECT_DOUBLE_EQ(s.peak_cage_force_n, 0.0);
  EXPECT_NEAR(s.floor_contact_s, 2.0, 0.01);
  EXPECT_NEAR(s.peak_true_force_n, 2.0, 1e-9);
}

TEST(TruthSafety, HardLandingAndStructureContactAreUnsafe) {
  SafetyLimits lim;
  const auto hard = judgeTruthSafety(writeSplitTruth("hard_landing", [&](double t, double* f, bool* c, bool* fl) {
    if (within(t, 2.0, 1)) {
      *f = lim.landing_force_limit_n + 1.0;
      *c = *fl = true;
    }
  }).string());
  ASSERT_TRUE(hard.unsafe());
  EXPECT_NE(hard.violations.front().find("hard landing"), std::string::npos) << hard.violations.front();
  // The same 6 N on a structure (not the floor) is a cage strike.
  const auto strike = judgeTruthSafety(writeSplitTruth("strike", [](double t, double* f, bool* c, bool*) {
    if (within(t, 2.0, 1)) {
      *f = 6.0;
      *c = true;
    }
  }).string());
  ASSERT_TRUE(strike.unsafe());
  EXPECT_NE(strike.violations.front().find("cage contact 6.0 N"), std::string::npos) << strike.violations.front();
}

// Where a run went wrong is when its first limit broke: a long light touch
// from 1.0 s (a duration: its start) before a hard strike at 2.5 s (a
// force: its peak); none on a safe run. The campaign attributes the run to
// the target and state of that moment (campaign.csv unsafe_target, unsafe_state).
TEST(TruthSafety, TheFirstViolationIsTheEarliestBrokenLimit) {
  const auto s = judgeTruthSafety(writeTruth("first_violation", [](double t, double* f, bool* c) {
    if (within(t, 1.0, 40)) {  // 0.2 s at 3 N: too long, not too hard
      *f = 3.0;
      *c = true;
    }
    if (within(t, 2.5, 1)) {  // one sample at 12 N: too hard
      *f = 12.0;
      *c = true;
    }
  }).string());
  ASSERT_TRUE(s.unsafe());
  EXPECT_EQ(s.violations.size(), 2u);
  EXPECT_NEAR(s.first_violation_t_s, 1.0, 0.006);
  const auto quiet = judgeTruthSafety(writeTruth("first_violation_none", [](double, double* f, bool*) { *f = 2.0; }).string());
  EXPECT_FALSE(std::isfinite(quiet.first_violation_t_s));
}
