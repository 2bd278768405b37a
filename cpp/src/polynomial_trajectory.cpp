#include "hhpso/polynomial_trajectory.hpp"

#include <algorithm>
#include <cmath>

#include "hhpso/detail/format.hpp"
#include "hhpso/error.hpp"

namespace hhpso {

using detail::num;

namespace {

constexpr double kPi = 3.14159265358979323846;

// d^order/dτ^order of τ^j is j!/(j − order)! τ^(j − order): the falling factorial.
double falling_factorial(int j, int order) {
  double f = 1.0;
  for (int i = j - order + 1; i <= j; ++i) f *= i;
  return f;
}

}  // namespace

std::string PolynomialTrajectory::column_name(int j) {
  static const char* const axes[kAxes] = {"x", "y", "z", "yaw"};
  return std::string(axes[j / (kDegree + 1)]) + "^" + std::to_string(j % (kDegree + 1));
}

std::string PolynomialTrajectory::piece_problem(double duration,
                                                const Eigen::Ref<const Eigen::RowVectorXd>& coefficients) {
  if (!(duration > 0) || !std::isfinite(duration)) return "Duration must be > 0 and finite, got " + num(duration);
  if (coefficients.size() != kCoefficients)
    return "a piece has " + std::to_string(kCoefficients) + " coefficients, got " + std::to_string(coefficients.size());
  for (int j = 0; j < kCoefficients; ++j)
    if (!std::isfinite(coefficients[j])) return column_name(j) + " must be finite, got " + num(coefficients[j]);
  return {};
}

PolynomialTrajectory::PolynomialTrajectory(const Eigen::VectorXd& durations, const Eigen::MatrixXd& coefficients)
    : durations_(durations), coefficients_(coefficients) {
  if (durations_.size() == 0) throw InvalidInput("polynomials need at least one piece, got none");
  if (coefficients_.rows() != durations_.size() || coefficients_.cols() != kCoefficients)
    throw InvalidInput("polynomial coefficients must be " + std::to_string(durations_.size()) + " x " +
                       std::to_string(kCoefficients) + " (a row of x^0..yaw^7 per piece), got " +
                       std::to_string(coefficients_.rows()) + " x " + std::to_string(coefficients_.cols()));
  starts_.resize(durations_.size());
  double start = 0.0;
  for (Eigen::Index i = 0; i < durations_.size(); ++i) {
    const std::string problem = piece_problem(durations_[i], coefficients_.row(i));
    if (!problem.empty()) throw InvalidInput("piece " + std::to_string(i) + ": " + problem);
    starts_[i] = start;
    start += durations_[i];
  }
  duration_ = start;
}

int PolynomialTrajectory::piece_at(double t) const {
  // The last start ≤ t, clamped to the pieces (numpy.searchsorted(starts, t, "right") − 1).
  const auto it = std::upper_bound(starts_.data(), starts_.data() + starts_.size(), t);
  const auto i = static_cast<int>(it - starts_.data()) - 1;
  return std::clamp(i, 0, pieces() - 1);
}

double PolynomialTrajectory::value(int piece, int axis, double tau, int order) const {
  // Horner in τ over the derivative's coefficients j!/(j − order)! c_j.
  const int first = axis * (kDegree + 1);
  double out = 0.0;
  for (int j = kDegree; j >= order; --j)
    out = out * tau + falling_factorial(j, order) * coefficients_(piece, first + j);
  return out;
}

Eigen::MatrixX4d PolynomialTrajectory::evaluate_in_pieces(const Eigen::VectorXi& pieces, const Eigen::VectorXd& tau,
                                                          int order) const {
  if (order < 0 || order > kDegree)
    throw InvalidInput("derivative order must be in 0..7, got " + std::to_string(order));
  if (pieces.size() != tau.size())
    throw InvalidInput("pieces and tau must have the same length, got " + std::to_string(pieces.size()) + " and " +
                       std::to_string(tau.size()));
  Eigen::MatrixX4d out(tau.size(), kAxes);
  for (Eigen::Index k = 0; k < tau.size(); ++k) {
    const int i = pieces[k];
    if (i < 0 || i >= this->pieces())
      throw InvalidInput("piece " + std::to_string(i) + " out of 0.." + std::to_string(this->pieces() - 1));
    const double s = std::clamp(tau[k], 0.0, durations_[i]);
    for (int a = 0; a < kAxes; ++a) out(k, a) = value(i, a, s, order);
  }
  return out;
}

Eigen::MatrixX4d PolynomialTrajectory::evaluate(const Eigen::VectorXd& times, int order) const {
  Eigen::VectorXi pieces(times.size());
  Eigen::VectorXd tau(times.size());
  for (Eigen::Index k = 0; k < times.size(); ++k) {
    pieces[k] = piece_at(times[k]);
    tau[k] = times[k] - starts_[pieces[k]];
  }
  return evaluate_in_pieces(pieces, tau, order);
}

TrajectorySample PolynomialTrajectory::sample(double t) const {
  const double at = std::clamp(t, 0.0, duration_);
  const int i = piece_at(at);
  const double tau = std::clamp(at - starts_[i], 0.0, durations_[i]);
  TrajectorySample s;
  s.t = at;
  Vector3* const series[4] = {&s.position, &s.velocity, &s.acceleration, &s.jerk};
  for (int order = 0; order < 4; ++order)
    for (int a = 0; a < 3; ++a) (*series[order])[a] = value(i, a, tau, order);
  s.yaw = std::remainder(value(i, 3, tau, 0), 2.0 * kPi);
  s.yaw_rate = value(i, 3, tau, 1);
  return s;
}

TrajectorySamples PolynomialTrajectory::sample(const Eigen::VectorXd& times) const {
  const Eigen::Index n = times.size();
  TrajectorySamples out(n);
  for (Eigen::Index k = 0; k < n; ++k) out.set(k, sample(times[k]));
  return out;
}

}  // namespace hhpso
