// The whole simulated vehicle in its world: dynamics (1 kHz, RK4), inner loop,
// contact (cage, probe, magnet), disturbances, sensors and the UT payload.
// It knows nothing about controllers: setpoints in, telemetry out, exactly the
// Platform contract; ground truth is a separate query. step() never allocates.
#pragma once

#include "aerondt/core/types.hpp"
#include "aerondt/interfaces/platform.hpp"
#include "aerondt/sim/contact.hpp"
#include "aerondt/sim/disturbance.hpp"
#include "aerondt/sim/dynamics.hpp"
#include "aerondt/sim/flight_controller.hpp"
#include "aerondt/sim/sensors.hpp"
#include "aerondt/sim/ultrasound.hpp"
#include "aerondt/sim/world.hpp"

#include <optional>
#include <string>
#include <vector>

namespace aerondt::sim {

struct SimOptions {
  unsigned seed = 1;
  std::optional<Eigen::Vector3d> start_position;  ///< default: the world's <start>
  std::optional<double> start_yaw_rad;
  double added_mass_kg = 0.0;                     ///< unknown to the flight controller
  double physics_rate_hz = 1000.0;
};

class Simulator {
 public:
  Simulator(World world, const SimOptions& opts);
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  /// One physics step of 1/physics_rate_hz.
  void step();
  /// Steps until time() reaches t_s (to within half a step).
  void advanceTo(double t_s);
  /// Restarts every noise stream from `seed` (as if constructed with it);
  /// before the first step only, throws otherwise. Same seed: nothing to do.
  void reseed(unsigned seed);
  [[nodiscard]] double time() const { return t_; }
  [[nodiscard]] double dt() const { return dt_; }

  void command(const Setpoint& sp) { fc_.receive(sp, t_); }
  /// Disarmed: the rotors are commanded to stop (they spin down at the motor
  /// time constants); the flight controller resumes when armed again.
  void setArmed(bool armed) { armed_ = armed; }
  [[nodiscard]] bool armed() const { return armed_; }
  [[nodiscard]] const Telemetry& telemetry() const { return telemetry_; }
  [[nodiscard]] GroundTruth groundTruth() const;
  [[nodiscard]] VehicleInfo info() const;
  Status dispenseCouplant(double volume_ml);
  /// Newest A-scan since the last call.
  [[nodiscard]] std::optional<RawNdtReading> takeNdtReading();

  [[nodiscard]] World& world() { return world_; }
  [[nodiscard]] const World& world() const { return world_; }
  [[nodiscard]] const VehicleParams& params() const { return world_.vehicle; }
  [[nodiscard]] VehicleDynamics& dynamics() { return dyn_; }
  [[nodiscard]] const VehicleDynamics& dynamics() const { return dyn_; }
  [[nodiscard]] const ContactState& contact() const { return contact_.state(); }
  [[nodiscard]] const FlightController& flightController() const { return fc_; }
  [[nodiscard]] const Couplant& couplant() const { return couplant_; }
  [[nodiscard]] DisturbanceModel& disturbance() { return dist_; }
  /// Coupling of the probe right now (0..1), as the A-scan will see it.
  [[nodiscard]] double coupling() const { return coupling_; }
  /// Moves the vehicle (tests): state, rotor speeds at hover, yaw reference.
  void teleport(const Eigen::Vector3d& p, double yaw_rad);
  /// Disable A-scan generation (benchmarks of the vehicle alone).
  void setNdtEnabled(bool on) { ndt_enabled_ = on; }
  void setSensorsEnabled(bool on) { sensors_enabled_ = on; }

 private:
  bool armed_ = true;
  double landed_off_s_ = 0.0;  ///< disarmed on the floor (battery swap)
  void updatePayload();

  World world_;
  SimOptions opts_;
  double dt_;
  double t_ = 0.0;
  long step_count_ = 0;
  VehicleDynamics dyn_;
  FlightController fc_;
  ContactModel contact_;
  DisturbanceModel dist_;
  Odometry odom_;
  Imu imu_;
  RotorSpeedSensor rotor_sensor_;
  RangeSensor range_sensor_;
  Couplant couplant_;
  AScanGenerator ascan_;
  Telemetry telemetry_;
  double clearance_m_ = 1e9;
  std::vector<double> first_touch_s_;   ///< per primitive, for vanish_after_contact_s
  double coupling_ = 0.0;
  double next_ndt_s_ = 0.0;
  bool ndt_enabled_ = true;
  bool sensors_enabled_ = true;
  RawNdtReading ndt_;                   ///< preallocated newest reading
  bool ndt_new_ = false;
};

}  // namespace aerondt::sim
