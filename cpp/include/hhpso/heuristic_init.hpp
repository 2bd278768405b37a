#pragma once

#include <random>

#include <Eigen/Core>

#include "hhpso/problem.hpp"

namespace hhpso {

/// How y^R is kept inside the mission space [y_min, y_max] of eq. 24–25 (and the map). The
/// paper says only that y^R is "restricted" to it.
enum class LateralBand {
  /// Draw y^R ~ U(y' − ΔD, y' + ΔD), then clamp it into the band: every draw that falls
  /// outside lands exactly on an edge, so the edges carry a point mass (on scenario 4, 31–57 %
  /// of control points 2–4). The default: the edges lie Δd beyond every threat's extent, so
  /// the pile-up seeds the swarm with paths that skirt the whole threat field, and it plans
  /// better than Truncate on all four scenarios (docs/model.md, "Initialization").
  Clamp,
  /// Draw y^R from U(y' − ΔD, y' + ΔD) truncated to the band, i.e. uniformly on their
  /// intersection (the same law as redrawing until inside, with one draw). If the window
  /// misses the band altogether, it is centred on the nearest edge instead.
  Truncate,
};

/// Parameters of the heuristic rules (section 3.2). ΔD and Δh are the paper's; Δd, the band
/// handling and the clearance floor are not given by the paper (docs/model.md).
struct HeuristicInitOptions {
  double mission_margin = 5.0;         ///< Δd of eq. 24–25 (metres; the paper gives no value)
  double lateral_spread = 1.0;         ///< ΔD / Δl (the paper sets ΔD = Δl)
  double vertical_spread = 1.0 / 3.0;  ///< Δh / Δl (the paper: Δh ≈ Δl / 3)
  /// Keep control points at least H_safe above the terrain (when the ceiling allows).
  bool clearance_floor = true;
  LateralBand lateral_band = LateralBand::Clamp;  ///< how y^R is kept inside the band
};

/// The heuristic initialization of section 3.2 for the decision control points of a Problem.
///
/// In the rotated frame of eq. 23 (origin S, X_R from S to T, horizontal), with K decision
/// points and Δl = |ST| / (K + 1):
/// - x^R_j ~ N(jΔl, Δl/3), truncated to ((j−1)Δl, (j+1)Δl) and sorted, so x^R is strictly
///   increasing and inside (0, |ST|);
/// - y^R_j ~ U(y'_j − ΔD, y'_j + ΔD) with y'_j the linear extrapolation of the two previous
///   points (eq. 26; y'_1 = 0, p_0 = S), restricted to the mission space [y_min, y_max] of
///   eq. 24–25 (threat extents across the S–T line, margin Δd) and to the map by clamping
///   or by truncation (options.lateral_band);
/// - z_j ~ N(z'_j, Δh) with z'_j = z_{j−1} + Map(x_j, y_j) − Map(x_{j−1}, y_{j−1}) (eq. 27,
///   z_0 = S_z), limited to the problem's z bounds (and H_safe above ground if asked).
/// Immutable after construction; sample() is allocation-free and may be called from several
/// threads with their own generators.
class HeuristicInitializer {
 public:
  explicit HeuristicInitializer(const Problem& problem, const HeuristicInitOptions& options = {});

  /// Draws one decision vector (problem.dimension() values, point-major).
  void sample(std::mt19937_64& rng, double* xi) const;

  /// θ of eq. 23: the angle from the X axis to S→T.
  double heading() const { return heading_; }
  /// |ST| measured horizontally.
  double length() const { return length_; }
  double delta_l() const { return delta_l_; }
  /// The mission space across the S–T line (eq. 24–25).
  double y_min() const { return y_min_; }
  double y_max() const { return y_max_; }
  /// Map coordinates (x, y) to the rotated frame (x^R, y^R), and back.
  Eigen::Vector2d to_rotated(const Eigen::Vector2d& p) const;
  Eigen::Vector2d from_rotated(const Eigen::Vector2d& q) const;
  const HeuristicInitOptions& options() const { return options_; }

 private:
  /// The y^R interval at abscissa x^R inside the mission space and the map.
  void lateral_range(double xr, double& lo, double& hi) const;

  const Problem* problem_;
  HeuristicInitOptions options_;
  Eigen::Vector2d origin_, u_, n_;  // S, unit along S→T, unit normal (left of S→T)
  double heading_ = 0, length_ = 0, delta_l_ = 0, y_min_ = 0, y_max_ = 0;
};

/// A decision vector drawn uniformly in the problem's box bounds (the hybrid-PSO start).
void sample_uniform(const Problem& problem, std::mt19937_64& rng, double* xi);

}  // namespace hhpso
