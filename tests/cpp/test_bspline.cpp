// The clamped uniform cubic B-spline basis against an independent de Boor evaluation.
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "hhpso/bspline.hpp"
#include "hhpso/error.hpp"

using namespace hhpso;

namespace {

// The clamped uniform knot vector for `count` control points of degree 3:
// four zeros, the interior knots 1/(count−3), …, four ones.
std::vector<double> clamped_knots(int count) {
  const int p = 3, segments = count - p;
  std::vector<double> u;
  for (int i = 0; i < p; ++i) u.push_back(0.0);
  for (int i = 0; i <= segments; ++i) u.push_back(double(i) / segments);
  for (int i = 0; i < p; ++i) u.push_back(1.0);
  return u;
}

// de Boor's algorithm (degree 3) for 3-D control points, written independently of BSpline.
Vector3 de_boor(const std::vector<double>& u, const std::vector<Vector3>& c, double t) {
  const int p = 3, m = int(c.size()) - 1;
  int k = p;  // knot span: u[k] <= t < u[k+1], the last span for t = 1
  while (k < m && t >= u[k + 1]) ++k;
  Vector3 d[p + 1];
  for (int j = 0; j <= p; ++j) d[j] = c[j + k - p];
  for (int r = 1; r <= p; ++r) {
    for (int j = p; j >= r; --j) {
      const double den = u[j + 1 + k - r] - u[j + k - p];
      const double alpha = den == 0.0 ? 0.0 : (t - u[j + k - p]) / den;
      d[j] = (1.0 - alpha) * d[j - 1] + alpha * d[j];
    }
  }
  return d[p];
}

// Basis value N_j(t) by de Boor on the unit control vector e_j.
double de_boor_basis(const std::vector<double>& u, int count, int j, double t) {
  std::vector<Vector3> c(count, Vector3::Zero());
  c[j] = Vector3(1, 0, 0);
  return de_boor(u, c, t).x();
}

struct Size {
  int control_points, waypoints;
};
const Size kSizes[] = {{4, 2}, {4, 10}, {5, 35}, {8, 35}, {12, 50}, {20, 7}, {9, 100}};

}  // namespace

TEST(BSpline, KnotsAreClampedUniform) {
  for (const Size& s : kSizes) {
    const BSpline sp(s.control_points, s.waypoints);
    const auto u = clamped_knots(s.control_points);
    ASSERT_EQ(sp.knots().size(), Eigen::Index(u.size())) << s.control_points;
    ASSERT_EQ(sp.knots().size(), s.control_points + 4);  // m + 5 knots for m + 1 points
    for (std::size_t i = 0; i < u.size(); ++i) EXPECT_NEAR(sp.knots()(i), u[i], 1e-15);
  }
}

TEST(BSpline, BasisMatchesDeBoor) {
  for (const Size& s : kSizes) {
    const BSpline sp(s.control_points, s.waypoints);
    ASSERT_EQ(sp.control_points(), s.control_points);
    ASSERT_EQ(sp.waypoints(), s.waypoints);
    ASSERT_EQ(sp.basis().rows(), s.waypoints);
    ASSERT_EQ(sp.basis().cols(), s.control_points);
    const auto u = clamped_knots(s.control_points);
    for (int i = 0; i < s.waypoints; ++i) {
      const double t = double(i) / (s.waypoints - 1);
      for (int j = 0; j < s.control_points; ++j)
        ASSERT_NEAR(sp.basis()(i, j), de_boor_basis(u, s.control_points, j, t), 1e-12)
            << "m+1=" << s.control_points << " n=" << s.waypoints << " i=" << i << " j=" << j;
    }
  }
}

TEST(BSpline, CurveMatchesDeBoorOnRandomPolygons) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u01(-50, 150);
  for (const Size& s : kSizes) {
    const BSpline sp(s.control_points, s.waypoints);
    const auto u = clamped_knots(s.control_points);
    Points P(s.control_points, 3);
    std::vector<Vector3> c;
    for (int j = 0; j < s.control_points; ++j) {
      P.row(j) << u01(rng), u01(rng), u01(rng);
      c.push_back(P.row(j).transpose());
    }
    const Points W = sp.evaluate(P);
    for (int i = 0; i < s.waypoints; ++i) {
      const Vector3 ref = de_boor(u, c, double(i) / (s.waypoints - 1));
      ASSERT_LT((W.row(i).transpose() - ref).norm(), 1e-9) << i;
    }
  }
}

TEST(BSpline, PartitionOfUnityAndNonNegative) {
  for (const Size& s : kSizes) {
    const BSpline sp(s.control_points, s.waypoints);
    for (int i = 0; i < s.waypoints; ++i) {
      EXPECT_NEAR(sp.basis().row(i).sum(), 1.0, 1e-14) << i;
      EXPECT_GE(sp.basis().row(i).minCoeff(), 0.0) << i;
      // Local support: at most degree + 1 = 4 non-zeros a row.
      int nonzero = 0;
      for (int j = 0; j < s.control_points; ++j) nonzero += sp.basis()(i, j) != 0.0;
      EXPECT_LE(nonzero, 4) << i;
    }
  }
}

TEST(BSpline, EndsAreTheEndControlPoints) {
  for (const Size& s : kSizes) {
    const BSpline sp(s.control_points, s.waypoints);
    const int last = s.control_points - 1;
    EXPECT_DOUBLE_EQ(sp.basis()(0, 0), 1.0);
    EXPECT_DOUBLE_EQ(sp.basis()(s.waypoints - 1, last), 1.0);
    for (int j = 1; j <= last; ++j) EXPECT_EQ(sp.basis()(0, j), 0.0);
    for (int j = 0; j < last; ++j) EXPECT_EQ(sp.basis()(s.waypoints - 1, j), 0.0);
  }
  // So the path starts at S and ends at T.
  const BSpline sp(8, 35);
  Points P = Points::Random(8, 3) * 40.0;
  P.row(0) << 5, 5, 10;
  P.row(7) << 95, 95, 10;
  const Points W = sp.evaluate(P);
  EXPECT_EQ(W.row(0), P.row(0));
  EXPECT_EQ(W.row(34), P.row(7));
}

TEST(BSpline, EvaluateOverloadsEqualBasisTimesP) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0, 30);
  for (const Size& s : kSizes) {
    const BSpline sp(s.control_points, s.waypoints);
    Points P(s.control_points, 3);
    for (int j = 0; j < P.rows(); ++j) P.row(j) << g(rng), g(rng), g(rng);
    const Points ref = sp.basis() * P;
    const Points W = sp.evaluate(P);
    ASSERT_EQ(W.rows(), s.waypoints);
    EXPECT_LT((W - ref).cwiseAbs().maxCoeff(), 1e-11);
    Points out = Points::Constant(s.waypoints, 3, 1e300);
    sp.evaluate(P.data(), out.data());
    EXPECT_LT((out - ref).cwiseAbs().maxCoeff(), 1e-11);
  }
}

TEST(BSpline, ReproducesLinesAndConstants) {
  // A collinear control polygon gives waypoints on the same line (convex hull property),
  // and a constant polygon the constant curve.
  const BSpline sp(7, 30);
  Points P(7, 3);
  for (int j = 0; j < 7; ++j) P.row(j) = Eigen::RowVector3d(1, 2, 3) + j * Eigen::RowVector3d(4, -1, 0.5);
  const Points W = sp.evaluate(P);
  const Eigen::RowVector3d dir = Eigen::RowVector3d(4, -1, 0.5).normalized();
  for (int i = 0; i < W.rows(); ++i) {
    const Eigen::RowVector3d v = W.row(i) - P.row(0);
    EXPECT_LT((v - v.dot(dir) * dir).norm(), 1e-10);
  }
  Points C = Points::Zero(7, 3);
  C.rowwise() += Eigen::RowVector3d(3, 4, 5);
  const Points Wc = sp.evaluate(C);
  for (int i = 0; i < Wc.rows(); ++i) EXPECT_LT((Wc.row(i) - C.row(0)).norm(), 1e-12);
}

TEST(BSpline, BasisFunctionAgreesWithDeBoor) {
  const int count = 9;
  const auto u = clamped_knots(count);
  Eigen::VectorXd knots(u.size());
  for (std::size_t i = 0; i < u.size(); ++i) knots(i) = u[i];
  for (double t : {0.0, 0.1, 0.25, 0.3333, 0.5, 0.77, 0.999}) {
    for (int j = 0; j < count; ++j)
      EXPECT_NEAR(BSpline::basis_function(knots, j, 3, t), de_boor_basis(u, count, j, t), 1e-12)
          << "t=" << t << " j=" << j;
  }
  // 0/0 = 0: a degenerate (repeated-knot) span contributes nothing.
  EXPECT_EQ(BSpline::basis_function(knots, 0, 0, 0.5), 0.0);
}

TEST(BSpline, DerivativesAtAnyParameter) {
  // Position against de Boor, derivatives against central differences of the position
  // (and of the lower derivative), on random polygons of several sizes.
  std::mt19937_64 gen(7);
  std::uniform_real_distribution<double> coord(-50, 50);
  for (int count : {4, 6, 9}) {
    const BSpline sp(count, 2);
    Points P(count, 3);
    std::vector<Vector3> c;
    for (int j = 0; j < count; ++j) {
      P.row(j) = Eigen::RowVector3d(coord(gen), coord(gen), coord(gen));
      c.push_back(P.row(j).transpose());
    }
    const auto u = clamped_knots(count);
    for (double t : {0.0, 0.013, 0.21, 0.5, 0.61803, 0.9, 0.999, 1.0}) {
      const Points d = sp.derivatives(P, t, 3);
      ASSERT_EQ(d.rows(), 4);
      EXPECT_LT((d.row(0).transpose() - de_boor(u, c, t)).norm(), 1e-9) << "count " << count << " t " << t;
      const double h = 1e-6;
      const double a = std::max(0.0, t - h), b = std::min(1.0, t + h);
      for (int k = 1; k <= 2; ++k) {
        const Eigen::RowVector3d fd =
            (sp.derivatives(P, b, k - 1).row(k - 1) - sp.derivatives(P, a, k - 1).row(k - 1)) / (b - a);
        EXPECT_LT((d.row(k) - fd).norm(), 1e-4 * (1 + d.row(k).norm())) << "order " << k << " t " << t;
      }
    }
    // The third derivative is constant on each knot span: compare with the difference of
    // second derivatives across the middle of a span.
    const double mid = 0.5 * (u[3] + u[4]), h = 1e-3 * (u[4] - u[3]);
    const Eigen::RowVector3d fd3 =
        (sp.derivatives(P, mid + h, 2).row(2) - sp.derivatives(P, mid - h, 2).row(2)) / (2 * h);
    EXPECT_LT((sp.derivatives(P, mid, 3).row(3) - fd3).norm(), 1e-6 * (1 + fd3.norm()));
  }
  // The end derivatives of a clamped cubic: r'(0) = 3 (p1 - p0) / u4.
  const BSpline sp(6, 2);
  Points P = Points::Random(6, 3);
  const auto u = clamped_knots(6);
  EXPECT_LT((sp.derivatives(P, 0.0, 1).row(1) - 3 * (P.row(1) - P.row(0)) / u[4]).norm(), 1e-12);
  EXPECT_LT((sp.derivatives(P, 1.0, 0).row(0) - P.row(5)).norm(), 1e-12);
  EXPECT_THROW(sp.derivatives(P, 0.5, 4), InvalidInput);
  EXPECT_THROW(sp.derivatives(P, std::nan(""), 1), InvalidInput);
  EXPECT_THROW(sp.derivatives(Points::Zero(5, 3), 0.5, 1), InvalidInput);
}

TEST(BSpline, TangentIsTheFirstDerivative) {
  // The degree-2 curve of the differenced control points is r'(u) (to rounding), at every
  // parameter, the knots and both ends included.
  std::mt19937_64 gen(11);
  std::uniform_real_distribution<double> coord(-50, 50);
  for (int count : {4, 6, 9, 40}) {
    const BSpline sp(count, 2);
    Points P(count, 3);
    for (int j = 0; j < count; ++j) P.row(j) = Eigen::RowVector3d(coord(gen), coord(gen), coord(gen));
    const Points q = sp.tangent_control(P);
    ASSERT_EQ(q.rows(), count - 1);
    const auto u = clamped_knots(count);
    std::vector<double> ts = {0.0, 0.013, 0.21, 0.5, 0.61803, 0.9, 0.999, 1.0};
    for (double knot : u) ts.push_back(knot);
    for (double t : ts) {
      double r1[3];
      sp.tangent(q.data(), t, r1);
      const Eigen::RowVector3d want = sp.derivatives(P, t, 1).row(1);
      EXPECT_LT((Eigen::RowVector3d(r1[0], r1[1], r1[2]) - want).norm(), 1e-12 * (1 + want.norm()))
          << "count " << count << " t " << t;
    }
  }
  EXPECT_THROW(BSpline(6, 2).tangent_control(Points::Zero(5, 3)), InvalidInput);
}

TEST(BSpline, SampledAtIOverNMinusOneWithSAndTIncluded) {
  // hhpso samples t_i = i / (n − 1), i = 0..n−1, so w_0 = S and w_{n−1} = T are waypoints
  // (docs/model.md, eq. 4). The paper prints t = i / (n + 1), i = 1..n, which leaves both
  // ends out: its n samples are exactly hhpso's interior waypoints with n + 2 waypoints.
  const BSpline sp(6, 35);
  const auto u = clamped_knots(6);
  for (int i = 0; i < 35; ++i)
    for (int j = 0; j < 6; ++j)
      EXPECT_NEAR(sp.basis()(i, j), de_boor_basis(u, 6, j, i / 34.0), 1e-12) << "i=" << i << " j=" << j;
  const BSpline with_ends(6, 37);
  for (int i = 1; i <= 35; ++i)
    for (int j = 0; j < 6; ++j)
      EXPECT_NEAR(with_ends.basis()(i, j), de_boor_basis(u, 6, j, i / 36.0), 1e-12) << "i=" << i;
}

TEST(BSpline, BasisFunctionOutOfRangeThrows) {
  const hhpso::BSpline s(6, 35);
  EXPECT_THROW(hhpso::BSpline::basis_function(s.knots(), 100, 3, 0.5), hhpso::InvalidInput);
  EXPECT_THROW(hhpso::BSpline::basis_function(s.knots(), -1, 3, 0.5), hhpso::InvalidInput);
  EXPECT_THROW(hhpso::BSpline::basis_function(s.knots(), 0, -1, 0.5), hhpso::InvalidInput);
  EXPECT_THROW(hhpso::BSpline(1000000, 35), hhpso::InvalidInput);
  EXPECT_THROW(hhpso::BSpline(6, 1000000), hhpso::InvalidInput);
}

TEST(BSpline, BatchEqualsSingleToTheLastBit) {
  const BSpline spline(7, 35);
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(-50, 150);
  const int count = 13, stride = 16;
  std::vector<Points> polygons;
  std::vector<double> soa(static_cast<std::size_t>(7 * 3 * stride), 0.0), out(35 * 3 * stride, 0.0);
  for (int p = 0; p < count; ++p) {
    Points c(7, 3);
    for (int j = 0; j < 7; ++j)
      for (int d = 0; d < 3; ++d) soa[(3 * j + d) * stride + p] = c(j, d) = u(rng);
    polygons.push_back(c);
  }
  spline.evaluate_batch(soa.data(), stride, count, out.data());
  for (int p = 0; p < count; ++p) {
    const Points w = spline.evaluate(polygons[p]);
    for (int i = 0; i < 35; ++i)
      for (int d = 0; d < 3; ++d) ASSERT_EQ(out[(3 * i + d) * stride + p], w(i, d)) << p << " " << i << " " << d;
  }
  EXPECT_THROW(spline.evaluate_batch(soa.data(), 4, 5, out.data()), InvalidInput);
}

TEST(BSpline, DoubledPolygonDrawsTheSameCurve) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-50.0, 50.0);
  for (int count : {4, 6, 9, 15}) {
    Points p(count, 3);
    for (Eigen::Index i = 0; i < p.size(); ++i) p.data()[i] = u(rng);
    const Points q = BSpline::doubled(p);
    ASSERT_EQ(q.rows(), 2 * count - 3);
    const BSpline coarse(count, 101), fine(static_cast<int>(q.rows()), 101);
    const Points a = coarse.evaluate(p), b = fine.evaluate(q);
    EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-12) << count;
    EXPECT_EQ(q.row(0), p.row(0));
    EXPECT_EQ(q.row(q.rows() - 1), p.row(count - 1));
  }
  EXPECT_THROW(BSpline::doubled(Points(3, 3)), InvalidInput);
}
