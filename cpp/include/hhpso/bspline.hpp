#pragma once

#include <Eigen/Core>

#include "hhpso/types.hpp"

namespace hhpso {

/// A clamped uniform cubic B-spline with `control_points` = m + 1 control points, sampled at
/// `waypoints` = n parameters t_i = i / (n − 1). The sampling is one fixed basis matrix
/// B (n × (m + 1)), waypoints = B · P, so w_0 = p_0 and w_{n−1} = p_m.
class BSpline {
 public:
  static constexpr int kDegree = 3;

  BSpline(int control_points, int waypoints);

  int control_points() const { return static_cast<int>(basis_.cols()); }
  int waypoints() const { return static_cast<int>(basis_.rows()); }
  const Eigen::MatrixXd& basis() const { return basis_; }
  /// The clamped uniform knot vector (m + 5 knots).
  const Eigen::VectorXd& knots() const { return knots_; }

  /// Waypoints of a control polygon (control_points × 3).
  Points evaluate(const Points& control) const;
  /// Allocation-free form: `control` is (m + 1) × 3 row-major, `out` n × 3 row-major.
  /// Uses that each row of B has at most 4 non-zeros.
  void evaluate(const double* control, double* out) const;
  /// Batch form for `count` control polygons as a structure of arrays: coordinate c of
  /// control point j of polygon p at control[(3 j + c) · stride + p], waypoint i likewise in
  /// out (stride >= count). The same arithmetic as evaluate(), so the same bits.
  void evaluate_batch(const double* control, int stride, int count, double* out) const;

  /// The curve and its derivatives with respect to the parameter at any u in [0, 1] (clamped
  /// to it): row k of the result is the k-th derivative, k = 0..order, order <= 3 (the
  /// degree; the third derivative is piecewise constant and taken from the right, from the
  /// left at u = 1). `control` is control_points × 3.
  Points derivatives(const Points& control, double u, int order) const;
  /// Allocation-free form: writes (order + 1) × 3 row-major values to `out`.
  void derivatives(const double* control, double u, int order, double* out) const;

  /// The control points of the curve's first derivative, a degree-2 B-spline on the same
  /// knots (The NURBS Book, eq. 3.8): Q_i = p (P_{i+1} − P_i) / (t_{i+p+1} − t_{i+1}), m rows.
  Points tangent_control(const Points& control) const;
  /// The first derivative alone at u (clamped to [0, 1]) from tangent_control(): the value
  /// of derivatives(…, 1)'s second row to rounding, at a fraction of its cost (three basis
  /// functions of degree 2 instead of the cubic's with their derivatives): what arc-length
  /// quadratures evaluate. Writes 3 values to `out`.
  void tangent(const double* tangent_control, double u, double* out) const;

  /// The same curve with twice the spans: Boehm's knot insertion of the middle of every
  /// knot span. A clamped uniform polygon of m + 1 control points becomes the clamped
  /// uniform polygon of 2m − 1 (the spans m − 2 → 2(m − 2)), whose curve is this one exactly
  /// (to rounding): a plan can be refined in a finer encoding from where it is.
  static Points doubled(const Points& control);

  /// Cox–de Boor value of basis function j of degree k at t on the given knots (0/0 = 0).
  static double basis_function(const Eigen::VectorXd& knots, int j, int k, double t);

 private:
  template <bool kOne>
  void evaluate_lanes(const double* control, int stride, int count, double* out) const;
  struct Kernels;  // evaluate_lanes built for each instruction set (hhpso/isa.hpp), in bspline.cpp
  Eigen::MatrixXd basis_;
  Eigen::VectorXd knots_;
  Eigen::VectorXi first_;                                              // first non-zero column of each row
  Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor> weights_;  // its 4 weights
};

}  // namespace hhpso
