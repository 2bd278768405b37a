#include "hhpso/simulator.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

#include <ode/ode.h>
#include <Eigen/Geometry>

#include "hhpso/detail/format.hpp"
#include "hhpso/error.hpp"
#include "hhpso/limits.hpp"
#include "hhpso/random.hpp"
#include "hhpso/segment_zone_intersector.hpp"
#include "ode_world.hpp"

namespace hhpso {

using sim_detail::init_ode;

namespace {

using detail::num;

// The body of a vehicle that has one (InvalidInput otherwise, before anything is built on it).
const VehicleBody& body_of(const VehicleProfile& vehicle) {
  if (!vehicle.has_body)
    throw InvalidInput("vehicle '" + vehicle.name + "' has no body and controller section to simulate");
  return vehicle.body;
}

}  // namespace

Simulator::Simulator(const Scenario& scenario, const VehicleProfile& vehicle, SimOptions options)
    : Simulator(scenario, vehicle, vehicle.scale, options) {}

Simulator::Simulator(const Scenario& scenario, const VehicleProfile& vehicle, double scale, SimOptions options)
    : scenario_(scenario), vehicle_(vehicle), scale_(scale), options_(options), mixer_(body_of(vehicle)) {
  if (!(scale > 0) || !std::isfinite(scale)) throw InvalidInput("scale must be > 0 and finite, got " + num(scale));
  options_.validate();
  controller_ = Controller::make(vehicle, options_.controller);
  if (options_.goal_tolerance == 0) options_.goal_tolerance = 0.5 * scale_;
  if (options_.divergence_distance == 0) options_.divergence_distance = 20.0 * scale_;
  init_ode();

  world_ = std::make_unique<World>(scenario_, vehicle_.body, scale_);
  zones_ = std::make_unique<SegmentZoneIntersector>(scenario_.no_fly_zones);
  reset(Vector3(scale_ * scenario_.start), 0.0);
  reset_gusts();
}

Simulator::~Simulator() = default;

double Simulator::hover_rotor_speed() const {
  return std::sqrt(vehicle_.body.mass * Controller::kGravity / (4.0 * vehicle_.body.k_f));
}

void Simulator::reset(const Vector3& position, double yaw) {
  dBodyID body = world_->body;
  dBodySetPosition(body, position.x(), position.y(), position.z());
  const Eigen::Quaterniond q(Eigen::AngleAxisd(yaw, Vector3::UnitZ()));
  const dQuaternion dq = {q.w(), q.x(), q.y(), q.z()};
  dBodySetQuaternion(body, dq);
  dBodySetLinearVel(body, 0, 0, 0);
  dBodySetAngularVel(body, 0, 0, 0);
  motor_speeds_.fill(std::min(hover_rotor_speed(), vehicle_.body.max_rotor_speed));
  controller_->reset();
}

void Simulator::reset_gusts() {
  gust_rng_.seed(options_.gust_seed);
  gust_.setZero();
  if (options_.gust_intensity == 0) return;
  const Vector3 sigma = options_.gust_intensity * Vector3(1.0, 1.0, 0.5);
  for (int i = 0; i < 3; ++i) gust_[i] = sigma[i] * standard_normal(gust_rng_);
}

void Simulator::advance_gusts() {
  if (options_.gust_intensity == 0) return;
  const Vector3 sigma = options_.gust_intensity * Vector3(1.0, 1.0, 0.5);
  const double a = std::exp(-options_.step / options_.gust_time_constant);
  const double b = std::sqrt(1.0 - a * a);
  for (int i = 0; i < 3; ++i) gust_[i] = a * gust_[i] + sigma[i] * b * standard_normal(gust_rng_);
}

BodyState Simulator::state() const {
  BodyState s;
  dBodyID body = world_->body;
  const dReal* p = dBodyGetPosition(body);
  const dReal* v = dBodyGetLinearVel(body);
  const dReal* r = dBodyGetRotation(body);  // 3 × 4, row-major
  const dReal* w = dBodyGetAngularVel(body);
  s.position = Vector3(p[0], p[1], p[2]);
  s.velocity = Vector3(v[0], v[1], v[2]);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) s.rotation(i, j) = r[4 * i + j];
  s.body_rates = s.rotation.transpose() * Vector3(w[0], w[1], w[2]);
  return s;
}

void Simulator::set_state(const BodyState& s) {
  const std::thread::id flier = flying_in_.load();
  if (flier != std::thread::id() && flier != std::this_thread::get_id())
    throw std::logic_error("set_state while this Simulator flies in another thread");
  init_ode();
  // A vehicle placed from rest holds its altitude: rotors at hover speed.
  if (!placed_) motor_speeds_.fill(std::min(hover_rotor_speed(), vehicle_.body.max_rotor_speed));
  placed_ = true;
  dBodyID body = world_->body;
  dBodySetPosition(body, s.position.x(), s.position.y(), s.position.z());
  dBodySetLinearVel(body, s.velocity.x(), s.velocity.y(), s.velocity.z());
  if (s.rotation.allFinite()) {
    dMatrix3 r;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) r[4 * i + j] = s.rotation(i, j);
      r[4 * i + 3] = 0;
    }
    dBodySetRotation(body, r);
  }
  const Vector3 w = s.rotation.allFinite() ? Vector3(s.rotation * s.body_rates) : s.body_rates;
  dBodySetAngularVel(body, w.x(), w.y(), w.z());
}

void Simulator::apply_forces(const std::array<double, 4>& commanded) {
  const VehicleBody& b = vehicle_.body;
  const double blend = 1.0 - std::exp(-options_.step / b.motor_time_constant);
  dBodyID body = world_->body;
  for (int i = 0; i < 4; ++i) {
    double& w = motor_speeds_[i];
    w += (commanded[i] - w) * blend;
    w = std::min(std::max(w, 0.0), b.max_rotor_speed);
    const Vector3 at = mixer_.rotor_position(i);
    dBodyAddRelForceAtRelPos(body, 0, 0, b.k_f * w * w, at.x(), at.y(), at.z());
    dBodyAddRelTorque(body, 0, 0, mixer_.spin(i) * b.k_m * w * w);
  }
  const dReal* v = dBodyGetLinearVel(body);
  const Vector3 air = Vector3(v[0], v[1], v[2]) - wind();
  dBodyAddForce(body, -b.drag_coefficient * air.x(), -b.drag_coefficient * air.y(), -b.drag_coefficient * air.z());
}

std::string Simulator::contact(const Vector3& at) const { return world_->contact(at); }

std::pair<FlightReport::Outcome, std::string> Simulator::breach(const Vector3& from, const Vector3& to) const {
  using Outcome = FlightReport::Outcome;
  // A non-finite state is the next step's divergence, not a place.
  if (!from.allFinite() || !to.allFinite()) return {Outcome::Completed, {}};
  // The map first: it keeps the other tests to coordinates they can take.
  const Vector3 a = from / scale_, b = to / scale_;
  const MapBounds& m = scenario_.bounds;
  const double margin = kMapMargin * std::min(m.x_max - m.x_min, m.y_max - m.y_min);
  if (b.x() < m.x_min - margin || b.x() > m.x_max + margin || b.y() < m.y_min - margin || b.y() > m.y_max + margin ||
      b.z() > m.z_max + margin)
    return {Outcome::LeftMap, "outside the map [" + num(m.x_min) + ", " + num(m.x_max) + "] x [" + num(m.y_min) + ", " +
                                  num(m.y_max) + "] below " + num(m.z_max) + " (+" + num(margin) + " m)"};
  const std::string hit = contact(to);
  if (!hit.empty()) return {hit == "terrain" ? Outcome::Crashed : Outcome::EnteredZone, hit};
  if (b.z() < scenario_.terrain.height(b.x(), b.y())) return {Outcome::Crashed, "below the terrain surface"};
  if (!zones_->empty()) {
    const double segment[6] = {a.x(), a.y(), a.z(), b.x(), b.y(), b.z()};
    if (zones_->first_segment_hit(segment, 2) >= 0)
      for (int z = 0; z < static_cast<int>(scenario_.no_fly_zones.size()); ++z)
        if (zones_->hits(z, a, b)) return {Outcome::EnteredZone, "no-fly zone " + std::to_string(z)};
  }
  return {Outcome::Completed, {}};
}

class Simulator::Flying {
 public:
  explicit Flying(Simulator& sim) : sim_(sim) {
    std::thread::id none;
    if (!sim_.flying_in_.compare_exchange_strong(none, std::this_thread::get_id()))
      throw std::logic_error(
          "this Simulator is already flying" +
          std::string(none == std::this_thread::get_id() ? " (fly called from its own hook)" : " in another thread") +
          ": one Simulator flies one flight at a time; make one per thread");
  }
  ~Flying() { sim_.flying_in_.store(std::thread::id()); }
  Flying(const Flying&) = delete;
  Flying& operator=(const Flying&) = delete;

 private:
  Simulator& sim_;
};

void Simulator::check_start(const Vector3& at) const {
  if (const auto [outcome, why] = breach(at, at); outcome != FlightReport::Outcome::Completed) {
    const Vector3 p = at / scale_;
    throw InvalidInput("the flight cannot start at (" + num(p.x()) + ", " + num(p.y()) + ", " + num(p.z()) +
                       ") (scenario m): " + FlightReport::outcome_name(outcome) + ", " + why);
  }
}

/// The reference a trajectory (a timed plan or its Crazyflie polynomials) gives: itself over
/// its duration, then its end at rest (the last sample still carries the braking
/// acceleration of its final instant).
template <class Timed>
static Simulator::Reference reference_of(const Timed& trajectory) {
  const TrajectorySample end = trajectory.sample(trajectory.duration());
  TrajectorySample rest;
  rest.position = end.position;
  rest.yaw = end.yaw;
  const double duration = trajectory.duration();
  return [&trajectory, rest, duration](double t) { return t < duration ? trajectory.sample(t) : rest; };
}

template <class Timed>
static FlightReport fly_from_start(Simulator& sim, const Timed& trajectory, const Simulator::StepHook& hook) {
  const TrajectorySample start = trajectory.sample(0.0);
  return sim.fly(reference_of(trajectory), trajectory.duration(), start.position, start.yaw,
                 trajectory.sample(trajectory.duration()).position, hook);
}

FlightReport Simulator::fly(const Trajectory& trajectory, const StepHook& hook) {
  return fly_from_start(*this, trajectory, hook);
}

FlightReport Simulator::fly(const PolynomialTrajectory& polynomials, const StepHook& hook) {
  return fly_from_start(*this, polynomials, hook);
}

FlightReport Simulator::fly_on(const Trajectory& trajectory, const StepHook& hook) {
  return fly_on(reference_of(trajectory), trajectory.duration(), trajectory.sample(trajectory.duration()).position,
                hook);
}

FlightReport Simulator::fly(const Reference& reference, double duration, const Vector3& start, double start_yaw,
                            const Vector3& goal, const StepHook& hook) {
  if (!(duration >= 0) || !std::isfinite(duration))
    throw InvalidInput("duration must be >= 0 and finite, got " + num(duration));
  const Flying flying(*this);
  init_ode();
  check_start(start);
  reset(start, start_yaw);
  reset_gusts();
  placed_ = true;
  return run(reference, duration, goal, hook);
}

FlightReport Simulator::fly_on(const Reference& reference, double duration, const Vector3& goal, const StepHook& hook) {
  if (!(duration >= 0) || !std::isfinite(duration))
    throw InvalidInput("duration must be >= 0 and finite, got " + num(duration));
  if (!placed_) throw InvalidInput("fly_on needs a vehicle in the air: fly() or set_state() first");
  const Flying flying(*this);
  init_ode();
  check_start(state().position);
  return run(reference, duration, goal, hook);
}

FlightReport Simulator::run(const Reference& reference, double duration, const Vector3& goal, const StepHook& hook) {
  stop_requested_ = false;
  FlightReport report;
  report.vehicle = vehicle_.name;
  report.controller = controller_->type();
  report.gust_intensity = options_.gust_intensity;
  report.scale = scale_;
  report.step = options_.step;
  report.trajectory_duration = duration;
  report.min_clearance_scenario = std::numeric_limits<double>::infinity();

  const double dt = options_.step;
  const double step_count = std::ceil((duration + options_.settle_time) / dt - 1e-9);
  if (step_count > Limits::kMaxFlightSteps)
    throw InvalidInput("the flight of " + num(duration + options_.settle_time) + " s takes " + num(step_count) +
                       " steps of " + num(dt) + " s, more than " + num(Limits::kMaxFlightSteps) +
                       ": take a larger step");
  if ((duration + options_.settle_time) * options_.history_rate > Limits::kMaxHistorySamples)
    throw InvalidInput("the flight of " + num(duration + options_.settle_time) + " s at history_rate " +
                       num(options_.history_rate) + " Hz keeps more than " + num(Limits::kMaxHistorySamples) +
                       " states: take a lower rate");
  const long steps = static_cast<long>(step_count);
  const double record_every = 1.0 / options_.history_rate;
  std::vector<double> ht;
  std::vector<Vector3> hp, hv, hw, href, hwind;
  std::vector<Eigen::Vector4d> hq, hm;
  std::vector<double> herr;
  double next_record = 0.0, sum_sq = 0.0, attitude_bad_since = -1.0;
  long error_samples = 0;

  auto record = [&](double t, const BodyState& s, const Vector3& ref) {
    const Eigen::Quaterniond q(s.rotation);
    ht.push_back(t);
    hp.push_back(s.position);
    hv.push_back(s.velocity);
    hw.push_back(s.body_rates);
    href.push_back(ref);
    hwind.push_back(wind());
    hq.push_back(Eigen::Vector4d(q.w(), q.x(), q.y(), q.z()));
    hm.push_back(Eigen::Vector4d(motor_speeds_[0], motor_speeds_[1], motor_speeds_[2], motor_speeds_[3]));
    herr.push_back((s.position - ref).norm());
  };
  auto end_with = [&](FlightReport::Outcome outcome, double t, const Vector3& where, const std::string& why) {
    report.outcome = outcome;
    report.event_time = t;
    report.event_position = where;
    report.event = why;
  };

  // Height above the terrain of a position in the vehicle's metres, in scenario metres.
  auto clearance = [&](const Vector3& position) {
    const Vector3 p = position / scale_;
    return p.z() - scenario_.terrain.height(p.x(), p.y());
  };
  double t = 0.0;
  BodyState s = state();
  for (long k = 0;; ++k) {  // s: the state at t (after the previous step and its hook)
    t = k * dt;
    if (options_.cancel && options_.cancel->cancelled()) throw Cancelled();
    if (!s.position.allFinite() || !s.velocity.allFinite() || !s.rotation.allFinite() || !s.body_rates.allFinite()) {
      end_with(FlightReport::Outcome::Diverged, t, s.position, "non-finite state");
      break;
    }
    // Before ODE integrates a rate or speed no vehicle reaches: its quaternion update would
    // soon overflow (an abort inside ODE, not a report).
    if (s.body_rates.norm() > Limits::kMaxBodyRate || s.velocity.norm() > Limits::kMaxBodySpeed) {
      end_with(FlightReport::Outcome::Diverged, t, s.position,
               "body rate " + num(s.body_rates.norm()) + " rad/s or speed " + num(s.velocity.norm()) + " m/s beyond " +
                   num(Limits::kMaxBodyRate) + " / " + num(Limits::kMaxBodySpeed));
      break;
    }
    const TrajectorySample ref = reference(t);
    const ControlOutput control = controller_->update(s, ref, dt);
    const double error = control.position_error.norm();
    sum_sq += error * error;
    ++error_samples;
    report.max_tracking_error = std::max(report.max_tracking_error, error);
    report.min_clearance_scenario = std::min(report.min_clearance_scenario, clearance(s.position));
    if (t + 1e-12 >= next_record) {
      record(t, s, ref.position);
      next_record += record_every;
    }
    if (!std::isfinite(control.thrust) || !control.moment.allFinite()) {
      end_with(FlightReport::Outcome::Diverged, t, s.position, "non-finite control");
      break;
    }
    if (error > options_.divergence_distance) {
      end_with(FlightReport::Outcome::Diverged, t, s.position,
               "tracking error " + num(error) + " m beyond " + num(options_.divergence_distance) + " m");
      break;
    }
    if (control.attitude_error > options_.divergence_attitude) {
      if (attitude_bad_since < 0) attitude_bad_since = t;
      if (t - attitude_bad_since >= options_.divergence_hold) {
        end_with(FlightReport::Outcome::Diverged, t, s.position,
                 "attitude error " + num(control.attitude_error) + " held for " + num(options_.divergence_hold) + " s");
        break;
      }
    } else {
      attitude_bad_since = -1.0;
    }
    if (k >= steps) break;

    bool saturated = false;
    const auto commanded = mixer_.rotor_speeds(control.thrust, control.moment, &saturated);
    if (saturated) report.saturation_time += dt;
    apply_forces(commanded);
    dWorldStep(world_->world, dt);
    advance_gusts();
    ++report.steps;
    if (hook) hook(*this, (k + 1) * dt);
    const Vector3 before = s.position;
    s = state();
    const auto [outcome, why] = breach(before, s.position);
    if (outcome == FlightReport::Outcome::Completed && stop_requested_) {
      t = (k + 1) * dt;
      report.stopped = true;
      break;
    }
    if (outcome != FlightReport::Outcome::Completed) {
      t = (k + 1) * dt;
      if (s.position.allFinite())
        report.min_clearance_scenario = std::min(report.min_clearance_scenario, clearance(s.position));
      record(t, s, reference(t).position);
      end_with(outcome, t, s.position, why);
      break;
    }
  }
  if (ht.empty() || ht.back() < t) record(t, s, reference(t).position);

  report.flight_time = t;
  report.rms_tracking_error = error_samples ? std::sqrt(sum_sq / error_samples) : 0.0;
  report.final_distance = (s.position - goal).norm();
  report.reached_goal =
      report.outcome == FlightReport::Outcome::Completed && report.final_distance <= options_.goal_tolerance;
  if (!std::isfinite(report.min_clearance_scenario)) report.min_clearance_scenario = 0.0;

  const std::size_t n = ht.size();
  FlightHistory& h = report.history;
  h.t.resize(n);
  h.position.resize(n, 3);
  h.velocity.resize(n, 3);
  h.body_rates.resize(n, 3);
  h.reference.resize(n, 3);
  h.quaternion.resize(n, 4);
  h.motor_speeds.resize(n, 4);
  h.tracking_error.resize(n);
  h.wind.resize(n, 3);
  for (std::size_t i = 0; i < n; ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    h.t[r] = ht[i];
    h.position.row(r) = hp[i].transpose();
    h.velocity.row(r) = hv[i].transpose();
    h.body_rates.row(r) = hw[i].transpose();
    h.reference.row(r) = href[i].transpose();
    h.quaternion.row(r) = hq[i].transpose();
    h.motor_speeds.row(r) = hm[i].transpose();
    h.tracking_error[r] = herr[i];
    h.wind.row(r) = hwind[i].transpose();
  }

  // No-fly-zone intrusions of the flown path: its segments at the history rate, in scenario
  // coordinates, against the zones' exact prisms.
  if (!scenario_.no_fly_zones.empty()) {
    const SegmentZoneIntersector& zones = *zones_;
    for (std::size_t i = 1; i < n; ++i) {
      const Vector3 a = hp[i - 1] / scale_, b = hp[i] / scale_;
      if (!a.allFinite() || !b.allFinite()) continue;
      for (int z = 0; z < static_cast<int>(scenario_.no_fly_zones.size()); ++z)
        if (zones.hits(z, a, b)) {
          if (report.zone_intrusions == 0) {
            report.first_intrusion_time = ht[i - 1];
            report.first_intrusion_zone = z;
          }
          ++report.zone_intrusions;
          break;
        }
    }
  }
  return report;
}

}  // namespace hhpso
