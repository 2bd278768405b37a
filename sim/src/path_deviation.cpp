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
  // The path's segments in chunks, each in a bounding sphere, and the chunks in groups, each
  // in a sphere too: a group, then a chunk, is searched only when its sphere comes closer
  // than the best distance so far (each point starting from the chunk that held the
  // previous point's nearest, as a flight moves along its path): the exact nearest
  // distance at a fraction of the cost of every segment (or every chunk).
  constexpr Eigen::Index kChunk = 32, kGroup = 8;
  const Eigen::Index segments = std::max<Eigen::Index>(1, path.rows() - 1);
  const Eigen::Index chunks = (segments + kChunk - 1) / kChunk, groups = (chunks + kGroup - 1) / kGroup;
  auto vertex = [&](Eigen::Index k) -> Vector3 { return path.row(std::min(k, path.rows() - 1)).transpose(); };
  // The sphere about the box of vertices first..last.
  auto sphere = [&](Eigen::Index first, Eigen::Index last, Vector3& centre, double& radius) {
    Vector3 lo = vertex(first), hi = lo;
    for (Eigen::Index k = first; k <= last; ++k) {
      lo = lo.cwiseMin(vertex(k));
      hi = hi.cwiseMax(vertex(k));
    }
    centre = 0.5 * (lo + hi);
    radius = 0.0;
    for (Eigen::Index k = first; k <= last; ++k) radius = std::max(radius, (vertex(k) - centre).norm());
  };
  std::vector<Vector3> centre(chunks), group_centre(groups);
  std::vector<double> radius(chunks), group_radius(groups);
  for (Eigen::Index c = 0; c < chunks; ++c)
    sphere(c * kChunk, std::min(segments, c * kChunk + kChunk), centre[c], radius[c]);  // vertices first..last
  for (Eigen::Index q = 0; q < groups; ++q)
    sphere(q * kGroup * kChunk, std::min(segments, (q + 1) * kGroup * kChunk), group_centre[q], group_radius[q]);
  auto chunk_distance_sq = [&](const Vector3& p, Eigen::Index c, double best) {
    const Eigen::Index first = c * kChunk, last = std::min(segments, first + kChunk);
    for (Eigen::Index k = first; k < last; ++k) best = std::min(best, segment_distance_sq(p, vertex(k), vertex(k + 1)));
    return best;
  };
  // Whether a sphere may hold a point nearer to p than sqrt(best).
  auto may_hold = [](const Vector3& p, const Vector3& c, double r, double best) {
    const double reach = std::max(0.0, (p - c).norm() - r);
    return reach * reach < best;
  };
  PathDeviation out;
  double sum_sq = 0.0;
  long counted = 0;
  Eigen::Index warm = 0;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const Vector3 p = points.row(i).transpose();
    if (!p.allFinite()) continue;
    double best = chunk_distance_sq(p, warm, std::numeric_limits<double>::infinity());
    Eigen::Index nearest = warm;
    for (Eigen::Index q = 0; q < groups; ++q) {
      if (!may_hold(p, group_centre[q], group_radius[q], best)) continue;
      for (Eigen::Index c = q * kGroup; c < std::min(chunks, (q + 1) * kGroup); ++c) {
        if (c == warm || !may_hold(p, centre[c], radius[c], best)) continue;
        const double d = chunk_distance_sq(p, c, best);
        if (d < best) {
          best = d;
          nearest = c;
        }
      }
    }
    warm = nearest;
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
