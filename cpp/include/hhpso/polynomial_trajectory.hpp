#pragma once

#include <string>

#include <Eigen/Core>

#include "hhpso/trajectory.hpp"
#include "hhpso/types.hpp"

namespace hhpso {

/// Piecewise 7th-degree polynomials in x, y, z and yaw, each piece with its duration: the
/// Crazyflie firmware's poly4d, what `hhpso export --format crazyflie` writes
/// (docs/trajectories-lcm-and-the-crazyflie.md). The one evaluation of them: the reference
/// the simulator flies (`hhpso simulate --poly`), and the samples the Python fit and its
/// limit checks take.
///
/// Coefficients are per piece, per axis (x, y, z, yaw), ascending powers of the time since
/// the piece began (s): row i holds piece i as x^0..x^7, y^0..y^7, z^0..z^7, yaw^0..yaw^7,
/// the CSV's column order. Time t in [0, duration] falls in the piece whose start is the
/// last one ≤ t (a joint belongs to the piece it starts); t outside is clamped.
class PolynomialTrajectory {
 public:
  static constexpr int kDegree = 7;
  static constexpr int kAxes = 4;  // x, y, z, yaw
  static constexpr int kCoefficients = kAxes * (kDegree + 1);

  /// `durations` (k ≥ 1, each > 0 and finite), `coefficients` k × 32 (finite). InvalidInput
  /// naming the piece, the field and the value otherwise (piece_problem).
  PolynomialTrajectory(const Eigen::VectorXd& durations, const Eigen::MatrixXd& coefficients);

  /// What is wrong with one piece, named by the CSV's column ("Duration must be > 0 and
  /// finite, got -1", "y^3 must be finite, got nan"), or "" when nothing is: the one check of
  /// a piece, which a file reader prefixes with the file and row.
  static std::string piece_problem(double duration, const Eigen::Ref<const Eigen::RowVectorXd>& coefficients);
  /// The CSV column of coefficient j (0..31) of a row: x^0 .. yaw^7.
  static std::string column_name(int j);

  int pieces() const { return static_cast<int>(durations_.size()); }
  double duration() const { return duration_; }
  const Eigen::VectorXd& durations() const { return durations_; }
  const Eigen::MatrixXd& coefficients() const { return coefficients_; }
  /// When each piece starts (s): 0, d_0, d_0 + d_1, ...
  const Eigen::VectorXd& starts() const { return starts_; }

  /// The `order`-th time derivative (0..7) of x, y, z, yaw at each time: an n × 4 matrix.
  Eigen::MatrixX4d evaluate(const Eigen::VectorXd& times, int order = 0) const;
  /// The same with each sample's piece and time within it given (τ clamped to [0, d_i]):
  /// how a piece is sampled up to its own end, which evaluate() gives to the next piece.
  Eigen::MatrixX4d evaluate_in_pieces(const Eigen::VectorXi& pieces, const Eigen::VectorXd& tau, int order) const;

  /// The reference at time t, as Trajectory::sample gives it: position, velocity,
  /// acceleration, jerk, yaw (wrapped to [−π, π]) and yaw rate.
  TrajectorySample sample(double t) const;
  TrajectorySamples sample(const Eigen::VectorXd& times) const;

 private:
  int piece_at(double t) const;
  double value(int piece, int axis, double tau, int order) const;

  Eigen::VectorXd durations_, starts_;
  Eigen::MatrixXd coefficients_;
  double duration_ = 0.0;
};

}  // namespace hhpso
