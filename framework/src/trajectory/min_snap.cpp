// Minimum-snap trajectories, closed form (Richter, Bry, Roy 2016, the
// "unconstrained" formulation): each degree-9 segment is fully determined by
// the derivatives 0..4 (position..snap) at its two ends, so sharing those
// values between neighbouring segments makes the trajectory continuous up to
// snap by construction. Positions are fixed, rest-to-rest ends fix 1..3 to
// zero (or the given velocity), and the free inner derivatives minimize the
// integral of squared snap: one symmetric positive-definite solve per
// dimension. Segments use normalized time tau = t / T in [0, 1], which keeps
// the matrices well conditioned for segment times from milliseconds to minutes.
#include "aerondt/trajectory/min_snap.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include <algorithm>
#include <array>
#include <cmath>

namespace aerondt::trajectory {
namespace {

constexpr int kN = PiecewisePolynomial::kCoefficients;  // 10 coefficients, degree 9
constexpr int kHalf = kN / 2;                            // derivatives 0..4 per end
constexpr int kDims = 4;                                 // x, y, z, yaw
constexpr double kMaxDurationS = 3600.0;
constexpr double kMinSegmentS = 0.2;

using Mat10 = Eigen::Matrix<double, kN, kN>;

double falling(int k, int r) {
  double f = 1.0;
  for (int j = 0; j < r; ++j) f *= static_cast<double>(k - j);
  return f;
}

/// Maps normalized coefficients to [d^r p/dtau^r at 0 (r=0..4); at 1 (r=0..4)].
const Mat10& inverseBoundaryMap() {
  static const Mat10 inv = [] {
    Mat10 A = Mat10::Zero();
    for (int r = 0; r < kHalf; ++r) {
      A(r, r) = falling(r, r);
      for (int k = r; k < kN; ++k) A(kHalf + r, k) = falling(k, r);
    }
    return Mat10(A.fullPivLu().inverse());
  }();
  return inv;
}

/// Integral over tau in [0, 1] of (d^4 p / dtau^4)^2 as c^T Q c.
const Mat10& snapCost() {
  static const Mat10 Q = [] {
    Mat10 q = Mat10::Zero();
    for (int i = 4; i < kN; ++i) {
      for (int j = 4; j < kN; ++j) {
        q(i, j) = falling(i, 4) * falling(j, 4) / static_cast<double>(i + j - 7);
      }
    }
    return q;
  }();
  return Q;
}

/// Rest-to-rest time for distance d under speed and acceleration limits.
double trapezoidTime(double d, double vmax, double amax) {
  if (d <= 0.0) return 0.0;
  if (d >= vmax * vmax / amax) return d / vmax + vmax / amax;
  return 2.0 * std::sqrt(d / amax);
}

struct Problem {
  std::vector<Eigen::Vector4d> points;             // x, y, z, unwrapped yaw
  std::vector<std::optional<Eigen::Vector3d>> velocity;
};

/// Solves all dimensions for the given segment times. False if singular.
bool solve(const Problem& pb, const std::vector<double>& T, PiecewisePolynomial& out) {
  const int S = static_cast<int>(T.size());
  const int V = (S + 1) * kHalf;  // all boundary derivatives
  const Mat10& Ainv = inverseBoundaryMap();
  const Mat10& Q = snapCost();

  // Global cost Hessian over the shared boundary derivatives (physical units).
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(V, V);
  std::vector<Mat10> toCoeffs(static_cast<std::size_t>(S));  // physical d -> normalized c
  for (int s = 0; s < S; ++s) {
    Eigen::Matrix<double, kN, 1> scale;
    for (int r = 0; r < kHalf; ++r) {
      scale(r) = scale(kHalf + r) = std::pow(T[static_cast<std::size_t>(s)], r);
    }
    const Mat10 M = Ainv * scale.asDiagonal();
    toCoeffs[static_cast<std::size_t>(s)] = M;
    const Mat10 Hs = M.transpose() * Q * M / std::pow(T[static_cast<std::size_t>(s)], 7);
    H.block(s * kHalf, s * kHalf, kN, kN) += Hs;
  }

  out.segment_times_s = T;
  out.segments.assign(static_cast<std::size_t>(S), PiecewisePolynomial::Coefficients::Zero());

  for (int dim = 0; dim < kDims; ++dim) {
    // Fixed values: positions everywhere, 1..4 at the ends, optional velocities.
    std::vector<int> fixed_idx, free_idx;
    std::vector<double> fixed_val;
    for (int i = 0; i <= S; ++i) {
      const bool end = (i == 0 || i == S);
      const auto& vel = pb.velocity[static_cast<std::size_t>(i)];
      for (int r = 0; r < kHalf; ++r) {
        const int idx = i * kHalf + r;
        if (r == 0) {
          fixed_idx.push_back(idx);
          fixed_val.push_back(pb.points[static_cast<std::size_t>(i)](dim));
        } else if (r == 1 && vel && dim < 3) {
          fixed_idx.push_back(idx);
          fixed_val.push_back((*vel)(dim));
        } else if (end && r < 4) {
          // Rest: velocity, acceleration and jerk zero. Snap stays free: fixing it
          // too would over-constrain the optimum (the minimizer of the snap
          // functional is degree 7 and C^6 at inner waypoints, see the tests).
          fixed_idx.push_back(idx);
          fixed_val.push_back(0.0);
        } else {
          free_idx.push_back(idx);
        }
      }
    }
    Eigen::VectorXd d = Eigen::VectorXd::Zero(V);
    for (std::size_t j = 0; j < fixed_idx.size(); ++j) d(fixed_idx[j]) = fixed_val[j];
    if (!free_idx.empty()) {
      const auto nf = static_cast<Eigen::Index>(free_idx.size());
      Eigen::MatrixXd Hpp(nf, nf);
      Eigen::VectorXd rhs = Eigen::VectorXd::Zero(nf);
      for (Eigen::Index a = 0; a < nf; ++a) {
        for (Eigen::Index b = 0; b < nf; ++b) Hpp(a, b) = H(free_idx[a], free_idx[b]);
        for (std::size_t j = 0; j < fixed_idx.size(); ++j) {
          rhs(a) -= H(free_idx[a], fixed_idx[j]) * fixed_val[j];
        }
      }
      const Eigen::LDLT<Eigen::MatrixXd> ldlt(Hpp);
      if (ldlt.info() != Eigen::Success) return false;
      const Eigen::VectorXd dp = ldlt.solve(rhs);
      if (!dp.allFinite()) return false;
      for (Eigen::Index a = 0; a < nf; ++a) d(free_idx[a]) = dp(a);
    }
    for (int s = 0; s < S; ++s) {
      const Eigen::Matrix<double, kN, 1> c =
          toCoeffs[static_cast<std::size_t>(s)] * d.segment<kN>(s * kHalf);
      const double Ts = T[static_cast<std::size_t>(s)];
      for (int k = 0; k < kN; ++k) {
        out.segments[static_cast<std::size_t>(s)](k, dim) = c(k) / std::pow(Ts, k);
      }
    }
  }
  return true;
}

struct Maxima {
  double speed = 0.0, acc = 0.0, yaw_rate = 0.0;
};

/// Maxima on a grid much finer than the 50 Hz samples (and at least 200 per segment).
Maxima sampledMaxima(const PiecewisePolynomial& poly, double dt_s) {
  Maxima m;
  double t0 = 0.0;
  for (double Ts : poly.segment_times_s) {
    const int n = std::max(200, static_cast<int>(std::ceil(4.0 * Ts / dt_s)));
    for (int i = 0; i <= n; ++i) {
      const double t = t0 + Ts * static_cast<double>(i) / n;
      const Eigen::Vector4d v = poly.evaluate(t, 1);
      const Eigen::Vector4d a = poly.evaluate(t, 2);
      m.speed = std::max(m.speed, v.head<3>().norm());
      m.acc = std::max(m.acc, a.head<3>().norm());
      m.yaw_rate = std::max(m.yaw_rate, std::abs(v(3)));
    }
    t0 += Ts;
  }
  return m;
}

MinSnapResult fail(Status why) {
  MinSnapResult r;
  r.status = std::move(why);
  return r;
}

bool finite(const Waypoint& w) {
  return w.position.allFinite() && std::isfinite(w.yaw_rad) &&
         (!w.velocity || w.velocity->allFinite());
}

}  // namespace

MinSnapResult generateMinSnap(const std::vector<Waypoint>& waypoints,
                              const MinSnapOptions& o) {
  try {
    if (waypoints.size() < 2) return fail(Status::invalidInput("need at least two waypoints"));
    if (!(o.max_vel_mps > 0) || !(o.max_acc_mps2 > 0) || !(o.max_yaw_rate_radps > 0) ||
        !(o.sample_dt_s > 0) || !std::isfinite(o.max_vel_mps) || !std::isfinite(o.max_acc_mps2) ||
        !std::isfinite(o.max_yaw_rate_radps) || !std::isfinite(o.sample_dt_s) ||
        o.max_rescale_iterations < 1) {
      return fail(Status::invalidInput(
          "invalid options: limits and sample period must be positive and finite"));
    }
    for (std::size_t i = 0; i < waypoints.size(); ++i) {
      if (!finite(waypoints[i])) {
        return fail(Status::invalidInput("waypoint " + std::to_string(i) + " is not finite"));
      }
    }

    // Merge consecutive duplicates; unwrap yaw so each step takes the short way.
    Problem pb;
    for (const Waypoint& w : waypoints) {
      if (pb.points.empty()) {
        pb.points.emplace_back(w.position.x(), w.position.y(), w.position.z(), w.yaw_rad);
        pb.velocity.push_back(w.velocity);
        continue;
      }
      const Eigen::Vector4d& prev = pb.points.back();
      const double yaw = prev(3) + std::remainder(w.yaw_rad - prev(3), 2.0 * M_PI);
      if ((w.position - prev.head<3>()).norm() < 1e-6 && std::abs(yaw - prev(3)) < 1e-6) {
        continue;
      }
      pb.points.emplace_back(w.position.x(), w.position.y(), w.position.z(), yaw);
      pb.velocity.push_back(w.velocity);
    }

    MinSnapResult res;
    if (pb.points.size() == 1) {
      // Everything coincides: a valid, trivial hold.
      ReferenceState s;
      s.position = pb.points[0].head<3>();
      s.yaw_rad = std::remainder(pb.points[0](3), 2.0 * M_PI);
      res.status = Status::success();  // all waypoints coincide: hold
      res.trajectory.dt_s = o.sample_dt_s;
      res.trajectory.samples.push_back(s);
      return res;
    }
    // Rest-to-rest unless an end velocity was given.
    const std::size_t S = pb.points.size() - 1;

    // Initial allocation: trapezoidal profile per segment for position and yaw.
    std::vector<double> T(S);
    double total = 0.0;
    for (std::size_t s = 0; s < S; ++s) {
      const double dp = (pb.points[s + 1].head<3>() - pb.points[s].head<3>()).norm();
      const double dy = std::abs(pb.points[s + 1](3) - pb.points[s](3));
      T[s] = std::max({trapezoidTime(dp, o.max_vel_mps, o.max_acc_mps2),
                       trapezoidTime(dy, o.max_yaw_rate_radps, o.max_yaw_rate_radps),
                       kMinSegmentS});
      total += T[s];
    }
    if (total > kMaxDurationS) return fail(Status::noSolution("trajectory longer than one hour"));

    // Verify the maxima and rescale all times uniformly until they hold. For
    // rest-to-rest problems the optimum is covariant with a uniform time scale
    // (v ~ 1/s, a ~ 1/s^2), so one step lands on the limit; fixed inner
    // velocities break that, hence the loop. Also shrinks over-slow allocations
    // so the binding limit is met to within a few percent.
    PiecewisePolynomial poly;
    Maxima m;
    bool within = false;
    for (int it = 0; it < o.max_rescale_iterations; ++it) {
      if (!solve(pb, T, poly)) return fail(Status::noSolution("minimum-snap system is singular"));
      m = sampledMaxima(poly, o.sample_dt_s);
      const double ratio = std::max({m.speed / o.max_vel_mps, std::sqrt(m.acc / o.max_acc_mps2),
                                     m.yaw_rate / o.max_yaw_rate_radps});
      if (ratio <= 1.0 && ratio > 0.95) {
        within = true;
        break;
      }
      if (!(ratio > 0.0) || !std::isfinite(ratio))
        return fail(Status::noSolution("degenerate trajectory"));
      const double scale = ratio * 1.005;
      double new_total = 0.0;
      for (double& t : T) {
        t *= scale;
        new_total += t;
      }
      if (new_total > kMaxDurationS)
        return fail(Status::noSolution("limits need a trajectory longer than one hour"));
      ++res.rescale_iterations;
    }
    if (!within) {
      if (m.speed > o.max_vel_mps || m.acc > o.max_acc_mps2 || m.yaw_rate > o.max_yaw_rate_radps) {
        return fail(Status::noSolution("limits not met after " +
                                       std::to_string(o.max_rescale_iterations) + " rescalings"));
      }
    }

    // Stretch slightly so the duration is a whole number of sample periods
    // (the sampled trajectory ends exactly at the last waypoint). Slower is
    // always within the limits for rest-to-rest; re-verify anyway.
    total = 0.0;
    for (double t : T) total += t;
    const double n_samples = std::ceil(total / o.sample_dt_s - 1e-9);
    const double stretch = n_samples * o.sample_dt_s / total;
    for (double& t : T) t *= stretch;
    if (!solve(pb, T, poly)) return fail(Status::noSolution("minimum-snap system is singular"));
    m = sampledMaxima(poly, o.sample_dt_s);
    if (m.speed > o.max_vel_mps * 1.0001 || m.acc > o.max_acc_mps2 * 1.0001 ||
        m.yaw_rate > o.max_yaw_rate_radps * 1.0001) {
      return fail(
          Status::noSolution("limits violated after rounding the duration to the sample period"));
    }

    // Sample at the controller's reference rate.
    const auto n = static_cast<std::size_t>(n_samples);
    res.trajectory.dt_s = o.sample_dt_s;
    res.trajectory.samples.resize(n + 1);
    for (std::size_t k = 0; k <= n; ++k) {
      const double t = static_cast<double>(k) * o.sample_dt_s;
      const Eigen::Vector4d p = poly.evaluate(t, 0);
      const Eigen::Vector4d v = poly.evaluate(t, 1);
      const Eigen::Vector4d a = poly.evaluate(t, 2);
      ReferenceState& s = res.trajectory.samples[k];
      s.position = p.head<3>();
      s.velocity = v.head<3>();
      s.acceleration = a.head<3>();
      s.yaw_rad = std::remainder(p(3), 2.0 * M_PI);
      s.yaw_rate_radps = v(3);
    }
    res.status = Status::success();
    res.segment_times_s = T;
    res.max_speed_mps = m.speed;
    res.max_acc_mps2 = m.acc;
    res.max_yaw_rate_radps = m.yaw_rate;
    res.polynomial = std::move(poly);
    return res;
  } catch (const std::exception& e) {
    return fail(Status::internal(std::string("internal error: ") + e.what()));
  } catch (...) {
    return fail(Status::internal("internal error"));
  }
}

}  // namespace aerondt::trajectory
