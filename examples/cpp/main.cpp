// A downstream use of the installed hhpso package: load a scenario file, evaluate two simple
// paths against the paper's model and print their breakdown.
//
//   app SCENARIO.json [BEND [WAYPOINTS]]
//
// Path 1 is the straight line from start to goal. Path 2 is the cubic B-spline of the
// Problem whose decision points bend away from that line by up to BEND metres (default 15),
// the kind of path an optimizer explores.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include <hhpso/error.hpp>
#include <hhpso/problem.hpp>
#include <hhpso/scenario.hpp>
#include <hhpso/version.hpp>

namespace {

constexpr double kPi = 3.14159265358979323846;

void print(const char* title, const hhpso::Evaluation& e) {
  std::printf("%s\n", title);
  std::printf("  objectives   f1 length %.4f  f2 altitude %.4f  f3 radar %.4f  f4 missile %.4f  f5 smoothness %.4f\n",
              e.f1_length, e.f2_altitude, e.f3_radar, e.f4_missile, e.f5_smoothness);
  std::printf("  constraints  g1 climb %+.4f  g2 glide %+.4f  g3 turn %+.4f  g4 altitude %+.4f  h1 nfz %d\n",
              e.g1_climb, e.g2_glide, e.g3_turn, e.g4_altitude, e.h1_nfz);
  std::printf("  F %.6f  CV %.6f  fitness(r=%g) %.6f\n", e.objective, e.constraint_value, hhpso::kFinalPenalty,
              e.fitness(hhpso::kFinalPenalty));
  std::printf("  success %s  strict %s  (conditions %d/5, first segment in a zone %d, lowest clearance %.3f m)\n",
              e.success ? "yes" : "no", e.strict_success ? "yes" : "no", e.conditions_met(), e.first_segment_in_nfz,
              e.min_polyline_clearance);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || argc > 4) {
    std::fprintf(stderr, "usage: %s SCENARIO.json [BEND [WAYPOINTS]]\n", argv[0]);
    return 2;
  }
  try {
    const hhpso::Scenario scenario = hhpso::Scenario::load(argv[1]);
    const double bend = argc >= 3 ? std::atof(argv[2]) : 15.0;
    hhpso::ProblemOptions options;
    if (argc >= 4) options.waypoints = std::atoi(argv[3]);
    const hhpso::Problem problem(scenario, options);
    const hhpso::CostModel& cost = problem.cost();
    std::printf("hhpso %s\n", HHPSO_VERSION_STRING);
    std::printf("scenario '%s': %zu radars, %zu missiles, %zu no-fly zones, terrain up to %.1f m\n",
                scenario.name.c_str(), scenario.radars.size(), scenario.missiles.size(), scenario.no_fly_zones.size(),
                scenario.terrain.max_height());

    // 1. The straight line, sampled at the problem's number of waypoints.
    const int n = problem.spline().waypoints();
    hhpso::Points line(n, 3);
    for (int i = 0; i < n; ++i)
      line.row(i) = (scenario.start + (scenario.goal - scenario.start) * (double(i) / (n - 1))).transpose();
    print("straight line:", cost.evaluate(line));

    // 2. A spline whose decision points bend sideways off the line, most in the middle.
    //    ξ is point-major: (x1, y1, z1, x2, ...), within problem.lower() .. problem.upper().
    const int m = problem.decision_points() + 1;
    const hhpso::Vector3 d = scenario.goal - scenario.start;
    const hhpso::Vector3 across = hhpso::Vector3(-d.y(), d.x(), 0).normalized();
    Eigen::VectorXd xi(problem.dimension());
    for (int j = 1; j < m; ++j) {
      const double t = double(j) / m;
      xi.segment<3>(3 * (j - 1)) = scenario.start + d * t + across * (bend * std::sin(kPi * t));
    }
    xi = xi.cwiseMax(problem.lower()).cwiseMin(problem.upper());
    print("bent spline:", problem.evaluate(xi));

    // The hot path a planner calls: allocation-free, one workspace per thread.
    hhpso::Problem::Workspace workspace(problem);
    std::printf("fitness(xi, r=10) via the hot path: %.6f\n", problem.fitness(xi.data(), 10.0, workspace));
    return 0;
  } catch (const hhpso::InvalidInput& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "internal error: %s\n", e.what());
    return 1;
  }
}
