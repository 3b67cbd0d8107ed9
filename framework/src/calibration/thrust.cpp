#include "aerondt/calibration/thrust.hpp"

#include "aerondt/core/types.hpp"

#include <cmath>

namespace aerondt::calibration {

RotorAxes defaultRotorAxes() {
  return {Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ(),
          Eigen::Vector3d::UnitZ()};
}

ThrustPair pairOf(const HoverSample& s, const RotorAxes& axes) {
  ThrustPair p;
  p.weight_n = Eigen::Vector3d(0, 0, s.mass_kg * kGravity);
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < 4; ++i) {
    const double w = s.rotor_speed_radps[i];
    b += (std::abs(w) * w) * axes[i];
  }
  p.rotor_term = s.attitude.normalized() * b;
  return p;
}

bool averagePair(const std::vector<HoverSample>& samples, ThrustPair& out, const RotorAxes& axes) {
  if (samples.empty()) return false;
  ThrustPair sum;
  for (const HoverSample& s : samples) {
    const ThrustPair p = pairOf(s, axes);
    if (!p.weight_n.allFinite() || !p.rotor_term.allFinite()) return false;
    sum.weight_n += p.weight_n;
    sum.rotor_term += p.rotor_term;
  }
  const double n = static_cast<double>(samples.size());
  out.weight_n = sum.weight_n / n;
  out.rotor_term = sum.rotor_term / n;
  return true;
}

ThrustCalibration estimateThrustCoefficient(const std::vector<ThrustPair>& pairs) {
  ThrustCalibration r;
  r.pairs = pairs.size();
  if (pairs.empty()) {
    r.status = Status::invalidInput("no data pairs");
    return r;
  }
  double num = 0.0, den = 0.0, weight = 0.0;
  for (const ThrustPair& p : pairs) {
    if (!p.weight_n.allFinite() || !p.rotor_term.allFinite()) {
      r.status = Status::invalidInput("non-finite data pair");
      return r;
    }
    num += p.weight_n.dot(p.rotor_term);
    den += p.rotor_term.squaredNorm();
    weight += p.weight_n.norm();
  }
  if (!(den > 0.0)) {
    r.status = Status::invalidInput("rotor speeds are all zero");
    return r;
  }
  r.thrust_coefficient = num / den;
  if (!(r.thrust_coefficient > 0.0)) {
    r.status =
        Status::invalidInput("non-positive thrust coefficient: rotor term opposes the weight");
    return r;
  }
  double ss = 0.0;
  for (const ThrustPair& p : pairs) {
    ss += (p.weight_n - r.thrust_coefficient * p.rotor_term).squaredNorm();
  }
  r.residual_rms_n = std::sqrt(ss / static_cast<double>(pairs.size()));
  r.relative_residual = r.residual_rms_n / (weight / static_cast<double>(pairs.size()));
  r.status = Status::success();
  return r;
}

}  // namespace aerondt::calibration
