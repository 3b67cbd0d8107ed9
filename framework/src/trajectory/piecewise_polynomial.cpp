// Evaluation of the piecewise polynomials produced by the minimum-snap solver.
#include "aerondt/trajectory/min_snap.hpp"

#include <algorithm>
#include <cmath>

namespace aerondt::trajectory {

double PiecewisePolynomial::duration_s() const {
  double t = 0.0;
  for (double T : segment_times_s) t += T;
  return t;
}

Eigen::Vector4d PiecewisePolynomial::evaluate(double t_s, int derivative) const {
  Eigen::Vector4d out = Eigen::Vector4d::Zero();
  if (segments.empty() || segments.size() != segment_times_s.size() || derivative < 0 ||
      derivative >= kCoefficients || !std::isfinite(t_s)) {
    return out;
  }
  std::size_t s = 0;
  double t = std::max(0.0, t_s);
  while (s + 1 < segments.size() && t > segment_times_s[s]) {
    t -= segment_times_s[s];
    ++s;
  }
  t = std::min(t, segment_times_s[s]);
  const Coefficients& c = segments[s];
  // Horner on the derivative's coefficients: d^r/dt^r sum c_k t^k.
  for (int k = kCoefficients - 1; k >= derivative; --k) {
    double falling = 1.0;  // k! / (k - r)!
    for (int j = 0; j < derivative; ++j) falling *= static_cast<double>(k - j);
    out = out * t + falling * c.row(k).transpose();
  }
  return out;
}

}  // namespace aerondt::trajectory
