#include "hhpso/path_deviation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "hhpso/bspline.hpp"
#include "hhpso/error.hpp"

namespace hhpso {

namespace {

// Squared distance of p to the segment [a, b].
double segment_distance_sq(const Vector3& p, const Vector3& a, const Vector3& b) {
  const Vector3 d = b - a;
  const double length_sq = d.squaredNorm();
  const double s = length_sq > 0 ? std::clamp((p - a).dot(d) / length_sq, 0.0, 1.0) : 0.0;
  return (a + s * d - p).squaredNorm();
}

}  // namespace

PathDeviation path_deviation(const Points& points, const Points& path) {
  if (path.rows() == 0) throw InvalidInput("path_deviation needs a path of at least one point, got none");
  // The path's segments in chunks, each in a bounding sphere: a chunk is searched only when
  // its sphere comes closer than the best distance so far (each point starting from the
  // chunk that held the previous point's nearest, as a flight moves along its path): the
  // exact nearest distance at a fraction of the cost of every segment.
  constexpr Eigen::Index kChunk = 32;
  const Eigen::Index segments = std::max<Eigen::Index>(1, path.rows() - 1);
  const Eigen::Index chunks = (segments + kChunk - 1) / kChunk;
  std::vector<Vector3> centre(chunks);
  std::vector<double> radius(chunks);
  auto vertex = [&](Eigen::Index k) -> Vector3 { return path.row(std::min(k, path.rows() - 1)).transpose(); };
  for (Eigen::Index c = 0; c < chunks; ++c) {
    const Eigen::Index first = c * kChunk, last = std::min(segments, first + kChunk);  // vertices first..last
    Vector3 lo = vertex(first), hi = lo;
    for (Eigen::Index k = first; k <= last; ++k) {
      lo = lo.cwiseMin(vertex(k));
      hi = hi.cwiseMax(vertex(k));
    }
    centre[c] = 0.5 * (lo + hi);
    double r = 0.0;
    for (Eigen::Index k = first; k <= last; ++k) r = std::max(r, (vertex(k) - centre[c]).norm());
    radius[c] = r;
  }
  auto chunk_distance_sq = [&](const Vector3& p, Eigen::Index c, double best) {
    const Eigen::Index first = c * kChunk, last = std::min(segments, first + kChunk);
    for (Eigen::Index k = first; k < last; ++k) best = std::min(best, segment_distance_sq(p, vertex(k), vertex(k + 1)));
    return best;
  };
  PathDeviation out;
  double sum_sq = 0.0;
  long counted = 0;
  Eigen::Index warm = 0;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const Vector3 p = points.row(i).transpose();
    if (!p.allFinite()) continue;
    double best = chunk_distance_sq(p, warm, std::numeric_limits<double>::infinity());
    for (Eigen::Index c = 0; c < chunks; ++c) {
      const double reach = std::max(0.0, (p - centre[c]).norm() - radius[c]);
      if (c == warm || reach * reach >= best) continue;
      const double d = chunk_distance_sq(p, c, best);
      if (d < best) {
        best = d;
        warm = c;
      }
    }
    out.max = std::max(out.max, std::sqrt(best));
    sum_sq += best;
    ++counted;
  }
  out.rms = counted ? std::sqrt(sum_sq / counted) : 0.0;
  return out;
}

PathDeviation path_deviation(const FlightHistory& history, const Trajectory& planned) {
  // The planned path (whatever its clock) through the spline itself at its timing grid's
  // parameters, each interval split in kSplit: chords of a fraction of a centimetre whose
  // sagitta is far below any tracking error, at one spline evaluation a point (sampling
  // the trajectory in time would invert its arc length at each).
  constexpr int kSplit = 3;
  const Eigen::VectorXd& u = planned.node_parameters();
  const Points& control = planned.control_points();
  const BSpline spline(static_cast<int>(control.rows()), 2);
  const Eigen::Index intervals = u.size() - 1;
  Points path(kSplit * intervals + 1, 3);
  double p[3];
  for (Eigen::Index k = 0; k < intervals; ++k)
    for (int j = 0; j < kSplit; ++j) {
      spline.derivatives(control.data(), u[k] + (u[k + 1] - u[k]) * j / kSplit, 0, p);
      path.row(kSplit * k + j) << p[0], p[1], p[2];
    }
  spline.derivatives(control.data(), u[intervals], 0, p);
  path.row(kSplit * intervals) << p[0], p[1], p[2];
  return path_deviation(history.position, path);
}

}  // namespace hhpso
