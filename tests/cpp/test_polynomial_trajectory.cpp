// The Crazyflie polynomials' one evaluation (polynomial_trajectory.hpp): values and
// derivatives against the polynomials written out, which piece a time falls in, the
// reference sample, and the checks naming the piece and column.
#include "hhpso/polynomial_trajectory.hpp"

#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "hhpso/error.hpp"

namespace hhpso {
namespace {

// Two pieces of 1 s and 2 s: piece 0 x = 1 + 2τ + 3τ², y = τ⁷, z = 5, yaw = 0.5τ; piece 1
// x = 6 + τ³, y = −τ, z = 5 − τ², yaw = 0.5 + 4τ.
PolynomialTrajectory two_pieces() {
  Eigen::VectorXd d(2);
  d << 1.0, 2.0;
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(2, 32);
  c(0, 0) = 1, c(0, 1) = 2, c(0, 2) = 3;  // x
  c(0, 8 + 7) = 1;                        // y
  c(0, 16) = 5;                           // z
  c(0, 24 + 1) = 0.5;                     // yaw
  c(1, 0) = 6, c(1, 3) = 1;
  c(1, 8 + 1) = -1;
  c(1, 16) = 5, c(1, 16 + 2) = -1;
  c(1, 24) = 0.5, c(1, 24 + 1) = 4;
  return PolynomialTrajectory(d, c);
}

std::string problem_of(const Eigen::VectorXd& d, const Eigen::MatrixXd& c) {
  try {
    PolynomialTrajectory p(d, c);
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "accepted";
}

TEST(PolynomialTrajectory, ValuesAndDerivativesAreThePolynomials) {
  const PolynomialTrajectory p = two_pieces();
  EXPECT_EQ(p.pieces(), 2);
  EXPECT_DOUBLE_EQ(p.duration(), 3.0);
  const Eigen::VectorXd t = (Eigen::VectorXd(3) << 0.5, 1.5, 3.0).finished();
  const Eigen::MatrixX4d v = p.evaluate(t, 0), a = p.evaluate(t, 2), j = p.evaluate(t, 3);
  EXPECT_DOUBLE_EQ(v(0, 0), 1 + 2 * 0.5 + 3 * 0.25);
  EXPECT_DOUBLE_EQ(v(0, 1), std::pow(0.5, 7));
  EXPECT_DOUBLE_EQ(a(0, 1), 42 * std::pow(0.5, 5));
  EXPECT_DOUBLE_EQ(j(0, 1), 210 * std::pow(0.5, 4));
  EXPECT_DOUBLE_EQ(a(0, 0), 6.0);
  EXPECT_DOUBLE_EQ(v(1, 0), 6 + 0.125);  // τ = 0.5 in piece 1
  EXPECT_DOUBLE_EQ(j(1, 0), 6.0);
  EXPECT_DOUBLE_EQ(v(2, 2), 5 - 4.0);  // the end: τ = 2 in piece 1
  EXPECT_DOUBLE_EQ(p.evaluate(t, 1)(2, 3), 4.0);
}

TEST(PolynomialTrajectory, AJointBelongsToThePieceItStartsAndTimesAreClamped) {
  const PolynomialTrajectory p = two_pieces();
  const Eigen::VectorXd t = (Eigen::VectorXd(3) << 1.0, -5.0, 99.0).finished();
  const Eigen::MatrixX4d v = p.evaluate(t, 1);
  EXPECT_DOUBLE_EQ(v(0, 1), -1.0);  // piece 1's y' at τ = 0, not piece 0's 7
  EXPECT_DOUBLE_EQ(v(1, 0), 2.0);   // t < 0: the start
  EXPECT_DOUBLE_EQ(v(2, 0), 12.0);  // t > duration: the end, 3τ² at τ = 2
  // Within a piece up to its own end: piece 0 at τ = 1 is its own y' = 7.
  const Eigen::VectorXi piece = (Eigen::VectorXi(1) << 0).finished();
  const Eigen::VectorXd tau = (Eigen::VectorXd(1) << 1.0).finished();
  EXPECT_DOUBLE_EQ(p.evaluate_in_pieces(piece, tau, 1)(0, 1), 7.0);
}

TEST(PolynomialTrajectory, SampleIsTheReferenceWithYawWrapped) {
  const PolynomialTrajectory p = two_pieces();
  const TrajectorySample s = p.sample(2.0);  // piece 1, τ = 1
  EXPECT_DOUBLE_EQ(s.position.x(), 7.0);
  EXPECT_DOUBLE_EQ(s.velocity.x(), 3.0);
  EXPECT_DOUBLE_EQ(s.acceleration.x(), 6.0);
  EXPECT_DOUBLE_EQ(s.jerk.x(), 6.0);
  EXPECT_DOUBLE_EQ(s.velocity.y(), -1.0);
  EXPECT_DOUBLE_EQ(s.acceleration.z(), -2.0);
  EXPECT_DOUBLE_EQ(s.yaw_rate, 4.0);
  const double pi = 3.14159265358979323846;
  EXPECT_NEAR(s.yaw, 4.5 - 2 * pi, 1e-12);  // 4.5 rad wrapped into [−π, π]
  const TrajectorySamples many = p.sample((Eigen::VectorXd(2) << 0.0, 2.0).finished());
  EXPECT_DOUBLE_EQ(many.position(1, 0), 7.0);
  EXPECT_DOUBLE_EQ(many.yaw_rate[0], 0.5);
}

TEST(PolynomialTrajectory, BadPiecesAreRefusedNamingThePieceAndColumn) {
  Eigen::VectorXd d(2);
  d << 1.0, 0.0;
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(2, 32);
  EXPECT_EQ(problem_of(d, c), "piece 1: Duration must be > 0 and finite, got 0");
  d[1] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(problem_of(d, c), "piece 1: Duration must be > 0 and finite, got inf");
  d[1] = 2.0;
  c(0, 8 + 3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(problem_of(d, c), "piece 0: y^3 must be finite, got nan");
  c(0, 8 + 3) = 0.0;
  EXPECT_EQ(problem_of(d, c), "accepted");
  EXPECT_NE(problem_of(d, Eigen::MatrixXd::Zero(2, 31)).find("2 x 32"), std::string::npos);
  EXPECT_NE(problem_of(Eigen::VectorXd(0), Eigen::MatrixXd(0, 32)).find("at least one piece"), std::string::npos);
  EXPECT_EQ(PolynomialTrajectory::column_name(31), "yaw^7");
  EXPECT_EQ(PolynomialTrajectory::column_name(0), "x^0");
  EXPECT_THROW(two_pieces().evaluate(Eigen::VectorXd::Zero(1), 8), InvalidInput);
}

}  // namespace
}  // namespace hhpso
