#include "hhpso/bspline.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "hhpso/error.hpp"
#include "hhpso/isa.hpp"
#include "hhpso/limits.hpp"

namespace hhpso {

BSpline::BSpline(int control_points, int waypoints) {
  if (control_points < kDegree + 1)
    throw InvalidInput("control_points (including S and T) must be >= 4, got " + std::to_string(control_points));
  if (control_points > Limits::kMaxControlPoints + 2)
    throw InvalidInput("control_points (including S and T) must be <= " +
                       std::to_string(Limits::kMaxControlPoints + 2) + ", got " + std::to_string(control_points));
  if (waypoints < 2) throw InvalidInput("waypoints must be >= 2, got " + std::to_string(waypoints));
  if (waypoints > Limits::kMaxWaypoints)
    throw InvalidInput("waypoints must be <= " + std::to_string(Limits::kMaxWaypoints) + ", got " +
                       std::to_string(waypoints));
  const int m = control_points - 1;
  // Clamped uniform knots: degree + 1 zeros, uniform interior, degree + 1 ones.
  const int n_knots = m + kDegree + 2;
  const int spans = m - kDegree + 1;
  knots_.resize(n_knots);
  for (int i = 0; i < n_knots; ++i) {
    const int interior = i - kDegree;
    knots_[i] = interior <= 0 ? 0.0 : interior >= spans ? 1.0 : static_cast<double>(interior) / spans;
  }
  basis_ = Eigen::MatrixXd::Zero(waypoints, control_points);
  first_.resize(waypoints);
  weights_.setZero(waypoints, 4);
  for (int i = 0; i < waypoints; ++i) {
    const double t = waypoints == 1 ? 0.0 : static_cast<double>(i) / (waypoints - 1);
    for (int j = 0; j < control_points; ++j) basis_(i, j) = basis_function(knots_, j, kDegree, t);
    // Record the (at most 4) consecutive non-zeros for the sparse evaluate().
    int first = 0;
    while (first < control_points - 1 && basis_(i, first) == 0.0) ++first;
    first = std::min(first, control_points - 4);
    first_[i] = first;
    for (int c = 0; c < 4; ++c) weights_(i, c) = basis_(i, first + c);
  }
}

Points BSpline::doubled(const Points& control) {
  const int count = static_cast<int>(control.rows());
  if (count < kDegree + 1 || control.cols() != 3)
    throw InvalidInput("doubled: the polygon must be k x 3 with k >= 4, got " + std::to_string(count) + " x " +
                       std::to_string(control.cols()));
  Eigen::VectorXd knots = BSpline(count, 2).knots();
  const int spans = count - kDegree;
  Points p = control;
  for (int s = 0; s < spans; ++s) {
    // Insert the middle of original span s, now span 2s (one new knot per earlier span).
    const int k = kDegree + 2 * s;  // knots[k] <= t < knots[k + 1]
    const double t = 0.5 * (knots[k] + knots[k + 1]);
    Points q(p.rows() + 1, 3);
    for (int i = 0; i <= k - kDegree; ++i) q.row(i) = p.row(i);
    for (int i = k - kDegree + 1; i <= k; ++i) {
      const double a = (t - knots[i]) / (knots[i + kDegree] - knots[i]);
      q.row(i) = (1.0 - a) * p.row(i - 1) + a * p.row(i);
    }
    for (Eigen::Index i = k + 1; i < q.rows(); ++i) q.row(i) = p.row(i - 1);
    Eigen::VectorXd u(knots.size() + 1);
    u << knots.head(k + 1), t, knots.tail(knots.size() - k - 1);
    knots = std::move(u);
    p = std::move(q);
  }
  return p;
}

double BSpline::basis_function(const Eigen::VectorXd& knots, int j, int k, double t) {
  const int last_span = static_cast<int>(knots.size()) - 1;
  // Checked once at the top: the recursion below only ever asks for valid (j, k).
  if (j < 0 || k < 0 || static_cast<long long>(j) + k + 1 > last_span)
    throw InvalidInput("basis_function needs 0 <= j, 0 <= k and j + k + 1 < len(knots) = " +
                       std::to_string(knots.size()) + ", got j = " + std::to_string(j) + ", k = " + std::to_string(k));
  if (k == 0) {
    // Half-open spans [u_j, u_{j+1}), except that t = 1 belongs to the last non-empty span
    // so that the clamped curve ends exactly at p_m.
    const double a = knots[j], b = knots[j + 1];
    if (a < b && t >= a && (t < b || (t == b && b == knots[last_span]))) return 1.0;
    return 0.0;
  }
  double value = 0.0;
  const double d1 = knots[j + k] - knots[j];
  const double d2 = knots[j + k + 1] - knots[j + 1];
  if (d1 > 0) value += (t - knots[j]) / d1 * basis_function(knots, j, k - 1, t);  // 0/0 = 0
  if (d2 > 0) value += (knots[j + k + 1] - t) / d2 * basis_function(knots, j + 1, k - 1, t);
  return value;
}

Points BSpline::evaluate(const Points& control) const {
  if (control.rows() != control_points())
    throw InvalidInput("control points must have " + std::to_string(control_points()) + " rows, got " +
                       std::to_string(control.rows()));
  Points out(waypoints(), 3);
  evaluate(control.data(), out.data());
  return out;
}

template <bool kOne>
HHPSO_ALWAYS_INLINE inline void BSpline::evaluate_lanes(const double* control, int stride_arg, int count_arg,
                                                        double* out) const {
  // With one polygon and stride 1 the structure of arrays is the row-major (m + 1) × 3 array.
  const int stride = kOne ? 1 : stride_arg, count = kOne ? 1 : count_arg;
  const int n = waypoints();
  for (int i = 0; i < n; ++i) {
    const double w0 = weights_(i, 0), w1 = weights_(i, 1), w2 = weights_(i, 2), w3 = weights_(i, 3);
    for (int d = 0; d < 3; ++d) {
      const double* p0 = control + (3 * first_[i] + d) * stride;
      const double *p1 = p0 + 3 * stride, *p2 = p1 + 3 * stride, *p3 = p2 + 3 * stride;
      double* o = out + (3 * i + d) * stride;
      for (int p = 0; p < count; ++p) o[p] = w0 * p0[p] + w1 * p1[p] + w2 * p2[p] + w3 * p3[p];
    }
  }
}

void BSpline::evaluate(const double* control, double* out) const { evaluate_lanes<true>(control, 1, 1, out); }

// The batch once per instruction set, as CostModel's kernel: the same operations, the same bits.
struct BSpline::Kernels {
  static void baseline(const BSpline& s, const double* control, int stride, int count, double* out) {
    s.evaluate_lanes<false>(control, stride, count, out);
  }
#if defined(HHPSO_X86_DISPATCH)
  __attribute__((target("avx2"))) static void avx2(const BSpline& s, const double* control, int stride, int count,
                                                   double* out) {
    s.evaluate_lanes<false>(control, stride, count, out);
  }
#endif
};

void BSpline::evaluate_batch(const double* control, int stride, int count, double* out) const {
  if (count < 0 || stride < count)
    throw InvalidInput("evaluate_batch needs 0 <= count <= stride, got count " + std::to_string(count) + ", stride " +
                       std::to_string(stride));
#if defined(HHPSO_X86_DISPATCH)
  if (active_isa() == Isa::Avx2) return Kernels::avx2(*this, control, stride, count, out);
#endif
  Kernels::baseline(*this, control, stride, count, out);
}

Points BSpline::derivatives(const Points& control, double u, int order) const {
  if (control.rows() != control_points())
    throw InvalidInput("control points must have " + std::to_string(control_points()) + " rows, got " +
                       std::to_string(control.rows()));
  if (order < 0 || order > kDegree)
    throw InvalidInput("derivative order must be in 0.." + std::to_string(kDegree) + ", got " + std::to_string(order));
  if (!std::isfinite(u)) throw InvalidInput("parameter u must be finite");
  Points out(order + 1, 3);
  derivatives(control.data(), u, order, out.data());
  return out;
}

void BSpline::derivatives(const double* control, double u, int order, double* out) const {
  constexpr int p = kDegree;
  const int m = control_points() - 1;
  u = std::clamp(u, 0.0, 1.0);
  // Knot span: knots[span] <= u < knots[span + 1], the last non-empty span for u = 1.
  // (binary search: the reference the simulator samples every step evaluates the spline a
  // few dozen times a step; the first knot above u among knots[p + 1 .. m], or span m).
  const double* const knots = knots_.data();
  const int span = static_cast<int>(std::upper_bound(knots + p + 1, knots + m + 1, u) - knots) - 1;
  // The basis functions and their derivatives on that span (The NURBS Book, algorithm A2.3).
  double ndu[p + 1][p + 1], left[p + 1], right[p + 1];
  ndu[0][0] = 1.0;
  for (int j = 1; j <= p; ++j) {
    left[j] = u - knots_[span + 1 - j];
    right[j] = knots_[span + j] - u;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      ndu[j][r] = right[r + 1] + left[j - r];  // lower triangle: knot differences
      const double temp = ndu[r][j - 1] / ndu[j][r];
      ndu[r][j] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    ndu[j][j] = saved;
  }
  double ders[p + 1][p + 1] = {};
  for (int j = 0; j <= p; ++j) ders[0][j] = ndu[j][p];
  double a[2][p + 1];
  for (int r = 0; r <= p; ++r) {
    int s1 = 0, s2 = 1;
    a[0][0] = 1.0;
    for (int k = 1; k <= order; ++k) {
      double d = 0.0;
      const int rk = r - k, pk = p - k;
      if (r >= k) {
        a[s2][0] = a[s1][0] / ndu[pk + 1][rk];
        d = a[s2][0] * ndu[rk][pk];
      }
      const int j1 = rk >= -1 ? 1 : -rk;
      const int j2 = (r - 1 <= pk) ? k - 1 : p - r;
      for (int j = j1; j <= j2; ++j) {
        a[s2][j] = (a[s1][j] - a[s1][j - 1]) / ndu[pk + 1][rk + j];
        d += a[s2][j] * ndu[rk + j][pk];
      }
      if (r <= pk) {
        a[s2][k] = -a[s1][k - 1] / ndu[pk + 1][r];
        d += a[s2][k] * ndu[r][pk];
      }
      ders[k][r] = d;
      std::swap(s1, s2);
    }
  }
  double factor = p;
  for (int k = 1; k <= order; ++k) {
    for (int j = 0; j <= p; ++j) ders[k][j] *= factor;
    factor *= (p - k);
  }
  for (int k = 0; k <= order; ++k)
    for (int d = 0; d < 3; ++d) {
      double sum = 0.0;
      for (int j = 0; j <= p; ++j) sum += ders[k][j] * control[3 * (span - p + j) + d];
      out[3 * k + d] = sum;
    }
}

Points BSpline::tangent_control(const Points& control) const {
  if (control.rows() != control_points())
    throw InvalidInput("control points must have " + std::to_string(control_points()) + " rows, got " +
                       std::to_string(control.rows()));
  constexpr int p = kDegree;
  const int m = control_points() - 1;
  Points q(m, 3);
  for (int i = 0; i < m; ++i)
    q.row(i) = p / (knots_[i + p + 1] - knots_[i + 1]) * (control.row(i + 1) - control.row(i));
  return q;
}

void BSpline::tangent(const double* tangent_control, double u, double* out) const {
  constexpr int p = kDegree;
  const int m = control_points() - 1;
  u = std::clamp(u, 0.0, 1.0);
  const double* const knots = knots_.data();
  const int span = static_cast<int>(std::upper_bound(knots + p + 1, knots + m + 1, u) - knots) - 1;
  // The degree-2 basis functions N_{span−2..span, 2} on the span (The NURBS Book, A2.2),
  // which weigh Q_{span−3..span−1}.
  double n[3], left[3], right[3];
  n[0] = 1.0;
  for (int j = 1; j <= 2; ++j) {
    left[j] = u - knots[span + 1 - j];
    right[j] = knots[span + j] - u;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      const double temp = n[r] / (right[r + 1] + left[j - r]);
      n[r] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    n[j] = saved;
  }
  const double* q = tangent_control + 3 * (span - p);
  for (int d = 0; d < 3; ++d) out[d] = n[0] * q[d] + n[1] * q[3 + d] + n[2] * q[6 + d];
}

}  // namespace hhpso
