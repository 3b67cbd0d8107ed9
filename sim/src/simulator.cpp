#include "aerondt/sim/simulator.hpp"

#include "aerondt/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace aerondt::sim {

namespace {
// Independent RNG streams per subsystem, so that e.g. reading A-scans more
// often never changes the flight.
unsigned stream(unsigned seed, unsigned k) { return seed * 7919u + k * 104729u + 17u; }
}  // namespace

namespace {
// The body's true mass: the vehicle's plus what it does not know about
// (SimOptions::added_mass_kg may be negative: a lighter airframe).
double trueMass(const World& w, const SimOptions& o) {
  const double m = w.vehicle.mass_kg + o.added_mass_kg;
  if (!(m > 0.1)) {
    throw ConfigError(w.file, 0, "added_mass_kg = " + std::to_string(o.added_mass_kg) +
                                     " leaves less than 0.1 kg of the vehicle's " +
                                     std::to_string(w.vehicle.mass_kg) + " kg");
  }
  return m;
}
}  // namespace

Simulator::Simulator(World world, const SimOptions& opts)
    : world_(std::move(world)),
      opts_(opts),
      dt_(1.0 / opts.physics_rate_hz),
      dyn_(world_.vehicle, trueMass(world_, opts)),
      fc_(world_.vehicle),
      contact_(world_.vehicle),
      dist_(world_.disturbance, stream(opts.seed, 1)),
      odom_(world_.vehicle, stream(opts.seed, 2)),
      imu_(world_.vehicle, stream(opts.seed, 3)),
      rotor_sensor_(world_.vehicle, stream(opts.seed, 4)),
      range_sensor_(world_.vehicle, stream(opts.seed, 6)),
      couplant_(world_.vehicle),
      ascan_(world_.vehicle, stream(opts.seed, 5)) {
  first_touch_s_.assign(world_.primitives.size(), -1.0);
  ndt_.sample_rate_hz = world_.vehicle.ut_sample_rate_hz;
  ndt_.samples.reserve(static_cast<std::size_t>(world_.vehicle.ut_samples));
  const Eigen::Vector3d p0 = opts.start_position.value_or(world_.start_position);
  const double yaw0 = opts.start_yaw_rad.value_or(world_.start_yaw_deg * M_PI / 180.0);
  teleport(p0, yaw0);
}

void Simulator::reseed(unsigned seed) {
  if (seed == opts_.seed) return;
  AERONDT_THROW_UNLESS(step_count_ == 0, "Simulator::reseed after", step_count_, "steps");
  opts_.seed = seed;
  dist_ = DisturbanceModel(dist_.params(), stream(seed, 1));
  odom_ = Odometry(world_.vehicle, stream(seed, 2));
  imu_ = Imu(world_.vehicle, stream(seed, 3));
  rotor_sensor_ = RotorSpeedSensor(world_.vehicle, stream(seed, 4));
  range_sensor_ = RangeSensor(world_.vehicle, stream(seed, 6));
  ascan_ = AScanGenerator(world_.vehicle, stream(seed, 5));
}

void Simulator::teleport(const Eigen::Vector3d& p, double yaw_rad) {
  BodyState s;
  s.p = p;
  s.q = Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()));
  dyn_.setState(s);
  const double w = std::sqrt(dyn_.mass() * kGravity / (4.0 * world_.vehicle.thrust_coefficient));
  dyn_.setRotorSpeeds({w, w, w, w});
  fc_.resetYaw(yaw_rad);
  telemetry_.pose.position = p;
  telemetry_.pose.orientation = s.q;
  telemetry_.twist = Twist{};
  telemetry_.imu_specific_force_body = Eigen::Vector3d(0, 0, kGravity);
  telemetry_.rotor_speed_radps = {w, w, w, w};
  if (!(world_.vehicle.rotor_speed_rate_hz > 0.0)) telemetry_.rotor_speed_radps.fill(0.0);
  telemetry_.t_s = t_;
}

void Simulator::advanceTo(double t_s) {
  while (t_ + 0.5 * dt_ <= t_s) step();
}

void Simulator::step() {
  std::array<double, 4> cmd = fc_.update(t_, dt_, dyn_.state());
  if (!armed_) cmd = {0.0, 0.0, 0.0, 0.0};
  const BodyState& x = dyn_.state();
  if (step_count_ % 10 == 0 && world_.disturbance.turbulence_force_std_n > 0) {
    const Closest c = world_.closest(x.p, 50.0);
    clearance_m_ = c.distance - world_.vehicle.cage_radius_m;
  }
  dist_.update(dt_, clearance_m_);
  contact_.compute(world_, x, dt_);
  const ContactState& cs = contact_.state();
  const Eigen::Vector3d f_ext = cs.force_world + dist_.turbulenceForce();
  dyn_.step(dt_, cmd, dist_.wind(), f_ext, cs.torque_body);
  if (!armed_ && cs.cage_on_floor) {
    // Motors off on the floor: the vehicle rests on its feet, level and
    // still (the cage sphere alone would roll about on it).
    BodyState s = dyn_.state();
    const Eigen::Vector3d fwd = s.q * Eigen::Vector3d::UnitX();
    s.q = Eigen::Quaterniond(Eigen::AngleAxisd(std::atan2(fwd.y(), fwd.x()), Eigen::Vector3d::UnitZ()));
    s.w.setZero();
    s.v.x() = 0.0;
    s.v.y() = 0.0;
    dyn_.setState(s);
  }
  t_ += dt_;
  ++step_count_;

  // "Wall moved away mid-contact": disable a primitive some time after the
  // probe first touched it.
  if (cs.probe_contact && cs.probe_primitive >= 0) {
    const auto i = static_cast<std::size_t>(cs.probe_primitive);
    Primitive& pr = world_.primitives[i];
    if (pr.vanish_after_contact_s >= 0.0) {
      if (first_touch_s_[i] < 0.0) first_touch_s_[i] = t_;
      if (t_ - first_touch_s_[i] >= pr.vanish_after_contact_s) {
        pr.enabled = false;
        contact_.detach();
      }
    }
  }

  if (sensors_enabled_) {
    const BodyState& xs = dyn_.state();
    double stamp = 0;
    if (odom_.update(t_, xs, &telemetry_.pose, &telemetry_.twist, &stamp)) {
      telemetry_.t_s = std::max(telemetry_.t_s, stamp);
    }
    if (imu_.update(t_, xs, dyn_.lastAcceleration(), &telemetry_.imu_specific_force_body)) {
      telemetry_.t_s = t_;
    }
    rotor_sensor_.update(t_, dyn_.rotorSpeeds(), &telemetry_.rotor_speed_radps);
    range_sensor_.update(t_, xs, world_, &telemetry_.range);
  }
  const double hover = dyn_.mass() * kGravity;
  telemetry_.battery_fraction = std::max(
      0.0, telemetry_.battery_fraction -
               dt_ * dyn_.totalThrust() / hover / (world_.vehicle.battery_hover_minutes * 60.0));
  // Between sorties: landed, motors off, the operator swaps the battery.
  landed_off_s_ = !armed_ && contact_.state().cage_on_floor ? landed_off_s_ + dt_ : 0.0;
  if (landed_off_s_ >= world_.vehicle.battery_swap_s) telemetry_.battery_fraction = 1.0;
  updatePayload();
}

void Simulator::updatePayload() {
  const ContactState& cs = contact_.state();
  CouplingInputs in;
  in.in_contact = cs.probe_contact;
  in.push_force_n = std::max(0.0, cs.mount_force_n);
  in.normal_load_n = in.push_force_n + (cs.magnet_attached ? world_.vehicle.magnet_attract_n : 0.0);
  in.misalignment_rad = cs.misalignment_rad;
  couplant_.update(dt_, in);
  coupling_ = couplingFactor(world_.vehicle, in, couplant_.factor());
  if (!ndt_enabled_ || t_ + 1e-9 < next_ndt_s_) return;
  next_ndt_s_ = std::max(next_ndt_s_ + 1.0 / world_.vehicle.ut_rate_hz, t_);
  AScanInputs a;
  a.coupling = coupling_;
  if (cs.probe_contact && cs.probe_primitive >= 0) {
    const Primitive& pr = world_.primitives[static_cast<std::size_t>(cs.probe_primitive)];
    a.thickness_m = pr.wall_thickness_m;
    a.speed_of_sound_mps = pr.material.speed_of_sound_mps;
    a.attenuation_np_per_m = pr.material.attenuation_np_per_m;
  }
  ascan_.generate(a, ndt_.samples);
  ndt_.t_s = t_;
  ndt_new_ = true;
}

std::optional<RawNdtReading> Simulator::takeNdtReading() {
  if (!ndt_new_) return std::nullopt;
  ndt_new_ = false;
  return ndt_;
}

Status Simulator::dispenseCouplant(double volume_ml) {
  return couplant_.dispense(volume_ml);
}

GroundTruth Simulator::groundTruth() const {
  GroundTruth g;
  const BodyState& x = dyn_.state();
  const ContactState& cs = contact_.state();
  g.t_s = t_;
  g.pose.position = x.p;
  g.pose.orientation = x.q;
  g.twist.linear_world = x.v;
  g.twist.angular_body = x.w;
  g.contact_force_world_n = cs.force_world;
  g.probe_in_contact = cs.probe_contact;
  g.magnet_attached = cs.magnet_attached;
  g.cage_collision = cs.cage_collision;
  g.cage_force_world_n = cs.cage_force_world;
  g.cage_on_floor = cs.cage_on_floor;
  g.probe_tip_world = cs.tip_world;
  if (cs.probe_contact && cs.probe_primitive >= 0) {
    g.thickness_truth_mm =
        world_.primitives[static_cast<std::size_t>(cs.probe_primitive)].wall_thickness_m * 1e3;
  }
  return g;
}

VehicleInfo Simulator::info() const {
  const VehicleParams& p = world_.vehicle;
  VehicleInfo v;
  v.name = "sim:" + p.name;
  v.simulated = true;
  v.mass_kg = p.mass_kg;
  v.thrust_coefficient = p.thrust_coefficient;
  v.probe_tip_body = Eigen::Vector3d(p.probe_tip_x_m, p.probe_tip_y_m, p.probe_tip_z_m);
  v.cage_radius_m = p.cage_radius_m;
  v.max_tilt_rad = p.fc_max_tilt_deg * M_PI / 180.0;
  v.attitude_bandwidth_radps = p.fc_attitude_bandwidth_radps;
  v.attitude_damping = p.fc_attitude_damping;
  v.range_zones = range_sensor_.zones();
  v.range_max_m = v.range_zones > 0 ? p.range_max_m : 0.0;
  v.rotor_speed_rate_hz = p.rotor_speed_rate_hz >= p.imu_rate_hz ? -1.0 : p.rotor_speed_rate_hz;
  return v;
}

}  // namespace aerondt::sim
