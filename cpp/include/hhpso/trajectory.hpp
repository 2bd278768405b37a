#pragma once

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "hhpso/bspline.hpp"
#include "hhpso/types.hpp"
#include "hhpso/vehicle_profile.hpp"

namespace hhpso {

/// The state of a trajectory at one time: position (m), velocity (m/s), acceleration
/// (m/s²), jerk (m/s³), and the heading along the direction of travel, yaw (rad, in
/// (−π, π]) and its rate (rad/s).
struct TrajectorySample {
  double t = 0.0;
  Vector3 position = Vector3::Zero(), velocity = Vector3::Zero(), acceleration = Vector3::Zero(),
          jerk = Vector3::Zero();
  double yaw = 0.0, yaw_rate = 0.0;
};

/// Many samples: one row (or entry) a time.
struct TrajectorySamples {
  Eigen::VectorXd t;
  Points position, velocity, acceleration, jerk;
  Eigen::VectorXd yaw, yaw_rate;

  TrajectorySamples() = default;
  explicit TrajectorySamples(Eigen::Index n);           ///< n rows of each series, to be set()
  void set(Eigen::Index k, const TrajectorySample& s);  ///< row k from one sample
};

/// How a path is timed (docs/trajectories-lcm-and-the-crazyflie.md, "Timing profiles").
enum class TimingProfile {
  kTimeOptimal,  ///< bang–bang: as fast as v_max, a_max and the yaw rate allow; acceleration jumps
  kSmooth,       ///< acceleration continuous and zero at both ends, jerk ≤ j_max, hover to hover
};

struct TrajectoryTiming {
  TimingProfile profile = TimingProfile::kTimeOptimal;
  /// Smooth only: also cap the total acceleration |a| (tangential and normal together) at a_max.
  bool total_acceleration_cap = false;

  /// "time-optimal" or "smooth" (InvalidInput naming the value otherwise), and back.
  static TimingProfile parse_profile(const std::string& name);
  static std::string profile_name(TimingProfile profile);
  static const std::vector<std::string>& profile_names();
};

/// A plan's cubic B-spline, scaled to the vehicle's metres and re-timed to fly as fast as
/// the vehicle's limits allow: speed ≤ v_max, tangential acceleration ≤ a_max, normal
/// acceleration v²κ ≤ a_max, yaw rate ≤ yaw_rate_max (the heading follows the horizontal
/// direction of travel), ending at rest and starting at rest or, for a leg taken on in
/// flight (a replanned leg), at a given initial path speed, clamped to what the limits allow
/// there (the limit curve at the start, and braking to rest within the path).
///
/// The timing is the classic forward–backward pass over arc length (Bobrow; Shin and
/// McKay): on a grid of nodes along the curve, the speed limit curve from v_max, κ and the
/// heading's turn rate, then the largest speed profile that accelerates and brakes at
/// a_max below it. Between nodes the path acceleration s̈ is constant, so the speed is
/// continuous and the acceleration jumps where the profile switches between accelerating,
/// following the limit curve and braking (a time-optimal profile is bang–bang); jerk is
/// reported between those jumps.
///
/// The smooth profile (TimingProfile::kSmooth, from rest only) is that time-optimal profile,
/// timed for a limit curve eroded by the distance flown in the windows and also bounding the
/// path's own jerk v³|r⃛(s)| ≤ j_max, then averaged over a window T = a_max / j_max and
/// again over T / 2 (ṡ(t) = (s*(t) − s*(t − T)) / T, twice): its acceleration is continuous,
/// zero at both ends, its jerk continuous too, and its tangential jerk at most the jump of
/// the time-optimal acceleration over T. The duration grows by 1.5 T and the erosion. The limits are
/// then checked on a fine grid (speed, tangential, normal and optionally total acceleration,
/// jerk, yaw rate) and the budgets of the ones exceeded shrunk until all hold.
class Trajectory {
 public:
  static constexpr int kDefaultGridIntervals = 2000;

  /// `control_points` (≥ 4 rows, in scenario metres) scaled by the vehicle's scale.
  Trajectory(const Points& control_points, const VehicleProfile& vehicle);
  /// As above with an explicit scale (> 0), grid (≥ 16 intervals in the parameter) and
  /// initial path speed (m/s in the vehicle's metres, ≥ 0; 0 starts at rest).
  Trajectory(const Points& control_points, const VehicleProfile& vehicle, double scale,
             int grid_intervals = kDefaultGridIntervals, double initial_speed = 0.0,
             const TrajectoryTiming& timing = {});

  double duration() const { return duration_; }
  const TrajectoryTiming& timing() const { return timing_; }
  /// The smooth profile's first averaging window T (s; the second is T / 2); 0 for the
  /// time-optimal one.
  double smoothing_window() const { return window_; }
  /// Arc length of the scaled curve (m).
  double length() const { return arc_[arc_.size() - 1]; }
  double scale() const { return scale_; }
  /// The path speed at t = 0 (m/s): the initial speed asked for, after the clamping.
  double initial_speed() const { return std::sqrt(speed_sq_[0]); }
  const VehicleProfile& vehicle() const { return vehicle_; }
  /// The scaled control points (vehicle metres), the knots and the degree of the B-spline.
  const Points& control_points() const { return control_; }
  const Eigen::VectorXd& knots() const { return spline_.knots(); }
  static constexpr int degree() { return BSpline::kDegree; }

  /// The state at time t (clamped to [0, duration]).
  TrajectorySample sample(double t) const;
  TrajectorySamples sample(const Eigen::VectorXd& times) const;
  /// Samples at t = 0, 1/rate, 2/rate, … and at the duration (the last, at rest).
  TrajectorySamples sample_at_rate(double rate_hz) const;
  /// The B-spline parameter u in [0, 1] reached at time t.
  double parameter(double t) const;

  /// The timing grid: per node its parameter u, arc length s, path speed ṡ and time (for the
  /// smooth profile: those of the time-optimal profile it averages).
  const Eigen::VectorXd& node_parameters() const { return params_; }
  const Eigen::VectorXd& node_arc_lengths() const { return arc_; }
  Eigen::VectorXd node_speeds() const { return speed_sq_.cwiseSqrt(); }
  const Eigen::VectorXd& node_times() const { return times_; }

 private:
  struct Local {  // position along the grid at a time
    int node;
    double s, s_dot, s_ddot, s_dddot, u;
  };
  struct Target {  // the time-optimal profile at a time: s, ṡ, s̈, ∫ s dt and ∫∫ s dt²
    double s, s_dot, s_ddot, integral, integral2;
  };
  // Per node, the smallest over its probes of the geometric factors of the limit curve:
  // 1/κ, 1/(yaw per metre)², |r⃛(s)|^(-2/3) (infinite where the factor vanishes).
  struct LimitFactors {
    Eigen::VectorXd inv_curvature, inv_yaw_per_metre_sq, inv_path_jerk_23;
  };
  /// The timing-grid interval holding t on the time-optimal profile: its node k, the speed at
  /// its start, its constant path acceleration and the time into it (both profiles' lookup).
  struct Interval {
    int k;
    double w, accel, tau;
  };
  Interval interval_at(double t) const;
  Local locate(double t) const;
  Local locate_smooth(double t) const;
  Target target(double t) const;
  double parameter_at_arc(int node, double s) const;  // u for arc length s in the node's interval
  double arc_length(int node, double u) const;        // s(u) for u in the node's interval
  double rate(double u) const;                        // |dr/du| at u, from the tangent's control points
  LimitFactors limit_factors() const;
  void time_smooth();  // trajectory_smooth.cpp
  void set_times();    // node times from the node speeds

  VehicleProfile vehicle_;
  double scale_;
  TrajectoryTiming timing_;
  Points control_;
  Points tangent_;  // the control points of dr/du (BSpline::tangent_control)
  BSpline spline_;
  Eigen::VectorXd params_, arc_, speed_sq_, times_, node_yaw_;
  Eigen::VectorXd node_rate_;             // |dr/du| at the nodes: where parameter_at_arc starts Newton
  Eigen::VectorXd integral_, integral2_;  // smooth: ∫ s*(t) dt and ∫∫ s*(t) dt² at the node times
  double window_ = 0.0, duration_ = 0.0;
};

}  // namespace hhpso
