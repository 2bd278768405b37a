#include "hhpso/problem.hpp"

#include <algorithm>
#include <string>

#include "hhpso/error.hpp"
#include "hhpso/limits.hpp"

namespace hhpso {

Problem::Workspace::Workspace(const Problem& problem)
    : control(problem.decision_points() + 2, 3), waypoints(problem.spline().waypoints(), 3) {}

Problem::BatchWorkspace::BatchWorkspace(const Problem& problem, int capacity_)
    : capacity(capacity_), stride(0), waypoint_count(problem.spline().waypoints()) {
  if (capacity < 1) throw InvalidInput("batch capacity must be >= 1, got " + std::to_string(capacity));
  if (capacity > Limits::kMaxParticles)
    throw InvalidInput("batch capacity must be <= " + std::to_string(Limits::kMaxParticles) + ", got " +
                       std::to_string(capacity));
  constexpr int block = CostModel::kBatchBlock;
  stride = (capacity + block - 1) / block * block;
  // Zeros in the lanes no batch has used yet: the padding lanes compute on finite numbers.
  control.assign(static_cast<std::size_t>(problem.decision_points() + 2) * 3 * stride, 0.0);
  waypoints.assign(static_cast<std::size_t>(waypoint_count) * 3 * stride, 0.0);
  evaluations.resize(static_cast<std::size_t>(capacity));
}

void Problem::BatchWorkspace::copy_waypoints(int p, double* out) const {
  for (int k = 0; k < 3 * waypoint_count; ++k) out[k] = waypoints[static_cast<std::size_t>(k) * stride + p];
}

const OptionFields<ProblemOptions>& ProblemOptions::fields() {
  using O = ProblemOptions;
  static const OptionFields<O> table = {
      {"waypoints", &O::waypoints, "n, sampled along the spline", FieldRange::between(4, Limits::kMaxPlanWaypoints)},
      {"control_points", &O::control_points, "decision control points m - 1 (S and T are added)",
       FieldRange::between(2, Limits::kMaxControlPoints)},
  };
  return table;
}

void ProblemOptions::validate() const {
  validate_fields(*this, fields(), "");
  if (lead_in.rows() > Limits::kMaxLeadIn)
    throw InvalidInput("lead_in must hold at most " + std::to_string(Limits::kMaxLeadIn) + " points, got " +
                       std::to_string(lead_in.rows()));
  for (Eigen::Index i = 0; i < lead_in.rows(); ++i)
    if (!lead_in.row(i).allFinite()) throw InvalidInput("lead_in[" + std::to_string(i) + "] must be finite numbers");
}

namespace {
const ProblemOptions& checked(const ProblemOptions& o) {
  o.validate();
  return o;
}
}  // namespace

Problem::Problem(const Scenario& scenario, const ProblemOptions& options)
    : options_(checked(options)), cost_(scenario), spline_(options.control_points + 2, options.waypoints) {
  const int dim = dimension();
  lower_.resize(dim);
  upper_.resize(dim);
  const MapBounds& b = scenario.bounds;
  for (int j = 0; j < options_.control_points; ++j) {
    lower_.segment<3>(3 * j) << b.x_min, b.y_min, scenario.terrain.min_height();
    upper_.segment<3>(3 * j) << b.x_max, b.y_max, b.z_max;
  }
  cost_.check_lead_in(options_.lead_in);
  has_lead_in_ = options_.lead_in.rows() > 0;
  lead_in_heading_ = CostModel::lead_in_heading(options_.lead_in, scenario.start);
}

void Problem::fill_control(const double* xi, Points& control) const {
  const int m = options_.control_points + 1;
  control.row(0) = scenario().start.transpose();
  for (int j = 0; j < options_.control_points; ++j) control.row(j + 1) << xi[3 * j], xi[3 * j + 1], xi[3 * j + 2];
  control.row(m) = scenario().goal.transpose();
}

void Problem::evaluate(const double* xi, Workspace& ws, Evaluation& out) const {
  fill_control(xi, ws.control);
  spline_.evaluate(ws.control.data(), ws.waypoints.data());
  const int n = static_cast<int>(ws.waypoints.rows());
  cost_.evaluate(ws.waypoints.data(), n, out);
  if (has_lead_in_) cost_.add_lead_in_turn(ws.waypoints.data(), n, lead_in_heading_, out);
}

double Problem::fitness(const double* xi, double r, Workspace& ws) const {
  Evaluation e;
  evaluate(xi, ws, e);
  return e.fitness(r);
}

void Problem::evaluate_batch(const double* xs, int count, BatchWorkspace& ws) const {
  if (count < 0 || count > ws.capacity)
    throw InvalidInput("evaluate_batch: count must be in [0, " + std::to_string(ws.capacity) + "], got " +
                       std::to_string(count));
  const int cap = ws.stride, dim = dimension(), m = options_.control_points + 1;
  double* control = ws.control.data();
  for (int c = 0; c < 3; ++c) {
    const double s = scenario().start[c], t = scenario().goal[c];
    double* first = control + c * cap;
    double* last = control + (3 * m + c) * cap;
    for (int p = 0; p < count; ++p) first[p] = s, last[p] = t;
  }
  for (int p = 0; p < count; ++p) {
    const double* xi = xs + static_cast<std::size_t>(p) * dim;
    for (int k = 0; k < dim; ++k) control[static_cast<std::size_t>(k + 3) * cap + p] = xi[k];
  }
  // The spline over whole blocks too (the lanes past count hold an earlier batch's paths or
  // zeros: finite, and dropped by the cost kernel).
  constexpr int block = CostModel::kBatchBlock;
  spline_.evaluate_batch(control, cap, std::min(cap, (count + block - 1) / block * block), ws.waypoints.data());
  cost_.evaluate_batch(ws.waypoints.data(), ws.waypoint_count, cap, count, ws.evaluations.data());
  if (has_lead_in_) {
    // The lead-in's turn needs only the first two waypoints: gather them per path.
    for (int p = 0; p < count; ++p) {
      double first_two[6];
      for (int k = 0; k < 6; ++k) first_two[k] = ws.waypoints[static_cast<std::size_t>(k) * cap + p];
      cost_.add_lead_in_turn(first_two, ws.waypoint_count, lead_in_heading_, ws.evaluations[p]);
    }
  }
}

void Problem::fitness_batch(const double* xs, int count, double r, BatchWorkspace& ws, double* out) const {
  for (int p0 = 0; p0 < count; p0 += ws.capacity) {
    const int chunk = std::min(ws.capacity, count - p0);
    evaluate_batch(xs + static_cast<std::size_t>(p0) * dimension(), chunk, ws);
    for (int p = 0; p < chunk; ++p) out[p0 + p] = ws.evaluations[p].fitness(r);
  }
}

Evaluation Problem::evaluate(const Eigen::VectorXd& xi) const {
  return cost_.evaluate(waypoints(xi), options_.lead_in);
}

Points Problem::control_polygon(const Eigen::VectorXd& xi) const {
  if (xi.size() != dimension())
    throw InvalidInput("decision vector must have " + std::to_string(dimension()) + " values, got " +
                       std::to_string(xi.size()));
  if (!xi.allFinite()) throw InvalidInput("decision vector must be finite");
  Points control(options_.control_points + 2, 3);
  fill_control(xi.data(), control);
  return control;
}

Points Problem::waypoints(const Eigen::VectorXd& xi) const { return spline_.evaluate(control_polygon(xi)); }

}  // namespace hhpso
