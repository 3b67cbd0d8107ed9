// Parameters of the contact controllers: declarations (name, unit, default =
// Table I of the paper, range, help) and their conversion to the module
// configurations. Diagonal gain matrices are vec3 parameters (x, y, z).
#pragma once

#include "admittance_filter.hpp"
#include "force_observer.hpp"
#include "pd_controller.hpp"
#include "gain_schedule.hpp"
#include "pivot_compensation.hpp"

#include "aerondt/core/params.hpp"
#include "aerondt/interfaces/interaction_controller.hpp"

#include <vector>

namespace aerondt::contact_controller {

enum class Mode { Admittance, PdBaseline };

struct ControllerParams {
  Mode mode = Mode::Admittance;
  ObserverConfig observer;     ///< vehicle fields filled by setVehicle
  /// L and wc while the admittance is on (0: observer's throughout)
  Eigen::Vector3d contact_observer_gain = Eigen::Vector3d::Zero();
  double contact_lowpass_cutoff_radps = 0.0;
  AdmittanceConfig admittance;
  PdConfig pd;
  ControllerRates rates;
  double thrust_coefficient = 0.0;  ///< 0: VehicleInfo::thrust_coefficient
  double mass_kg = 0.0;             ///< 0: VehicleInfo::mass_kg
  /// Rotor speeds slower than this (VehicleInfo::rotor_speed_rate_hz; 0:
  /// none) leave the observer on the commanded collective thrust.
  double min_rotor_speed_rate_hz = 50.0;
  double max_tilt_rad = 0.0;        ///< 0: VehicleInfo::max_tilt_rad
  bool force_feedback = true;       ///< the -f_hat/m term of Eq. (5)
  bool bias_feedforward = false;
  bool vertical_bias_feedforward = true;  ///< only the bias's z (thrust-model error)
  Eigen::Vector3d robust_kp = Eigen::Vector3d(6, 6, 12);   ///< setRobustMode gains
  Eigen::Vector3d robust_kv = Eigen::Vector3d(3, 3, 5.5);
  Eigen::Vector3d robust_ki = Eigen::Vector3d(2, 2, 4);
  double free_flight_lead_s = 0.0;  ///< pdSetpoint's StateLead in free flight; 0 = none
  ScheduleConfig schedule;            ///< gains from the identified inner loop
  bool identify = true;               ///< false: beginIdentification refuses (Table I kept)
  bool transit_robust_gains = false;  ///< fly the robust gains between surfaces    ///< keep compensating the Prepare Contact bias (not in the paper)
  bool admittance_accel_feedforward = false;  ///< add the filter's acceleration to a_r
  bool admittance_rate_feedforward = true;    ///< add the filter's velocity to v_r
  double admittance_release_tau_s = 1.0;      ///< offset decay after disabling
  bool extrapolate_reference = true;
  bool tip_tracking = true;        ///< admittance on: the reference is the probe tip's
  double max_yaw_lead_rad = 0.1;  ///< bound on (integral of the yaw-rate output) - yaw; 0 = off
  /// Admittance mode only (gain 0 in the baseline). bandwidth/damping 0:
  /// VehicleInfo::attitude_bandwidth_radps / attitude_damping.
  PivotConfig pivot{0.0, 0.0, 0.0};
};

[[nodiscard]] std::vector<ParamDecl> declarations(Mode mode);
/// From a ParamSet completed against declarations(mode).
[[nodiscard]] ControllerParams fromParamSet(const ParamSet& p, Mode mode);

}  // namespace aerondt::contact_controller
