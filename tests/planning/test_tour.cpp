// Survey ordering: Held-Karp against brute force, the heuristic against the
// exact optimum, never worse than nearest neighbour, start/end legs, cost
// refinement, bad input and deadlines.
#include "aerondt/planning/tour.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

namespace aerondt::planning {
namespace {

std::vector<Eigen::Vector3d> randomPoints(std::size_t n, unsigned seed, double size = 10.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, size), uz(0.0, size / 4);
  std::vector<Eigen::Vector3d> p(n);
  for (auto& x : p) x = Eigen::Vector3d(u(rng), u(rng), uz(rng));
  return p;
}

bool isPermutation(std::vector<std::size_t> order, std::size_t n) {
  std::sort(order.begin(), order.end());
  std::vector<std::size_t> id(n);
  std::iota(id.begin(), id.end(), 0);
  return order == id;
}

double bruteForce(const std::vector<Eigen::Vector3d>& p, const TourOptions& o) {
  std::vector<std::size_t> perm(p.size());
  std::iota(perm.begin(), perm.end(), 0);
  double best = 1e300;
  do {
    best = std::min(best, tourLength(p, perm, o));
  } while (std::next_permutation(perm.begin(), perm.end()));
  return best;
}

TEST(Tour, HeldKarpMatchesBruteForce) {
  const Eigen::Vector3d start(-1, 2, 0.5), home(11, 5, 0.5);
  int cases = 0;
  for (unsigned seed = 1; seed <= 6; ++seed) {
    const auto p = randomPoints(7, seed);
    for (int mode = 0; mode < 4; ++mode) {
      TourOptions o;
      if (mode & 1) o.start = start;
      if (mode & 2) o.end = home;
      const TourResult r = exactTour(p, o);
      ASSERT_TRUE(isPermutation(r.order, p.size()));
      EXPECT_NEAR(r.length_m, tourLength(p, r.order, o), 1e-9);
      EXPECT_NEAR(r.length_m, bruteForce(p, o), 1e-9) << "seed " << seed << " mode " << mode;
      ++cases;
    }
  }
  EXPECT_EQ(cases, 24);
}

TEST(Tour, SmallSetsAreSolvedExactly) {
  for (unsigned seed = 10; seed < 15; ++seed) {
    const auto p = randomPoints(12, seed);
    TourOptions o;
    o.start = Eigen::Vector3d(0, 0, 0);
    o.end = Eigen::Vector3d(0, 0, 0);
    const TourResult r = orderTour(p, o);
    EXPECT_EQ(r.method, TourMethod::Exact);
    EXPECT_NEAR(r.length_m, exactTour(p, o).length_m, 1e-9);
    EXPECT_LE(r.length_m, r.nearest_neighbour_length_m + 1e-9);
  }
}

TEST(Tour, LocalSearchIsNearOptimalOnSmallSets) {
  // The target: within 2 % of the optimum where it can be computed.
  double worst = 0.0;
  for (unsigned seed = 20; seed < 40; ++seed) {
    const auto p = randomPoints(12, seed);
    TourOptions o;
    o.start = Eigen::Vector3d(5, 5, 0);
    o.exact_max_n = 0;  // force the heuristic
    const TourResult h = orderTour(p, o);
    ASSERT_EQ(h.method, TourMethod::LocalSearch);
    ASSERT_TRUE(isPermutation(h.order, p.size()));
    EXPECT_NEAR(h.length_m, tourLength(p, h.order, o), 1e-9);
    const double opt = exactTour(p, o).length_m;
    EXPECT_GE(h.length_m, opt - 1e-9);
    worst = std::max(worst, h.length_m / opt - 1.0);
  }
  EXPECT_LE(worst, 0.02);
}

TEST(Tour, NeverWorseThanNearestNeighbourAndDeterministic) {
  for (std::size_t n : {30u, 100u, 200u}) {
    const auto p = randomPoints(n, static_cast<unsigned>(n));
    TourOptions o;
    o.start = Eigen::Vector3d(0, 0, 0);
    o.max_kicks = 300;  // iteration bound, not the clock: reproducible
    const TourResult r = orderTour(p, o);
    ASSERT_TRUE(isPermutation(r.order, n));
    const TourResult nn = nearestNeighbourTour(p, o);
    EXPECT_NEAR(nn.length_m, r.nearest_neighbour_length_m, 1e-9);
    EXPECT_LT(r.length_m, nn.length_m);
    EXPECT_EQ(orderTour(p, o).order, r.order);
  }
}

TEST(Tour, RefinedCostsSteerAroundWalls) {
  // Left column x = 0 and right column x = 2; a wall along x = 1 makes every
  // horizontal crossing cost 10 m more except near y = 3 (a door).
  std::vector<Eigen::Vector3d> p;
  for (int y = 0; y < 4; ++y) {
    p.emplace_back(0, y, 0);
    p.emplace_back(2, y, 0);
  }
  TourOptions o;
  o.start = Eigen::Vector3d(0, -1, 0);
  o.exact_max_n = 0;
  int calls = 0;
  o.refine = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) -> std::optional<double> {
    ++calls;
    const double d = (a - b).norm();
    const bool crosses = (a.x() < 1) != (b.x() < 1);
    if (!crosses) return d;
    const bool through_door = a.y() > 2.5 && b.y() > 2.5;
    return through_door ? d : d + 10.0;
  };
  const TourResult r = orderTour(p, o);
  ASSERT_TRUE(isPermutation(r.order, p.size()));
  EXPECT_GT(r.refined_edges, 0);
  EXPECT_EQ(r.refined_edges, calls);
  // Optimum: up the left column, through the door, down the right: 3 + 2 + 3 + 1.
  EXPECT_NEAR(r.length_m, 9.0, 1e-9);
  int crossings = 0;
  for (std::size_t k = 1; k < r.order.size(); ++k) {
    if ((p[r.order[k]].x() < 1) != (p[r.order[k - 1]].x() < 1)) ++crossings;
  }
  EXPECT_EQ(crossings, 1);
}

TEST(Tour, BadInputAndDeadlines) {
  auto p = randomPoints(40, 3);
  p[5] = Eigen::Vector3d(std::nan(""), 0, 0);
  TourOptions o;
  o.start = Eigen::Vector3d(std::nan(""), 0, 0);  // ignored, said in no crash
  const TourResult r = orderTour(p, o, Deadline::in(0.0));
  ASSERT_TRUE(isPermutation(r.order, p.size()));
  EXPECT_EQ(r.order.back(), 5u);
  EXPECT_NE(r.reason.find("non-finite"), std::string::npos);
  EXPECT_TRUE(r.deadline_hit);
  EXPECT_TRUE(orderTour({}, o).order.empty());
  EXPECT_EQ(orderTour({Eigen::Vector3d(1, 2, 3)}, o).order, std::vector<std::size_t>{0});
  EXPECT_FALSE(exactTour(randomPoints(17, 1)).reason.empty());
}

}  // namespace
}  // namespace aerondt::planning
