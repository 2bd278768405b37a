// Subscribe to hhpso's LCM messages and print what arrives: the plan summary, the B-spline
// and the sampled trajectory (and setpoints, when a log is replayed).
//
//   lcm_listen [URL [CHANNEL [COUNT [TIMEOUT_S]]]]
//   lcm_listen "udpm://239.255.76.67:7667?ttl=0"
//   lcm_listen "file:///tmp/plan.lcmlog?mode=r&speed=0" HHPSO_TRAJECTORY 3
//
// Stops after COUNT messages (default: never) or TIMEOUT_S seconds without one.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <lcm/lcm-cpp.hpp>

#include <hhpso/lcmt_bspline.hpp>
#include <hhpso/lcmt_plan_summary.hpp>
#include <hhpso/lcmt_trajectory.hpp>
#include <hhpso/lcmt_trajectory_setpoint.hpp>

namespace {

struct Printer {
  int received = 0;
  void summary(const lcm::ReceiveBuffer*, const std::string& ch, const hhpso::lcmt_plan_summary* m) {
    std::printf("%s: plan summary: %s seed %lld on '%s', fitness %.4f, CV %.4f, success %s, strict %s\n", ch.c_str(),
                m->algorithm.c_str(), static_cast<long long>(m->seed), m->scenario.c_str(), m->fitness,
                m->constraint_value, m->success ? "yes" : "no", m->strict_success ? "yes" : "no");
    ++received;
  }
  void bspline(const lcm::ReceiveBuffer*, const std::string& ch, const hhpso::lcmt_bspline* m) {
    std::printf("%s: B-spline: degree %d, %d knots, %d control points, %.3f s\n", ch.c_str(), m->degree, m->num_knots,
                m->num_control_points, m->duration_s);
    ++received;
  }
  void trajectory(const lcm::ReceiveBuffer*, const std::string& ch, const hhpso::lcmt_trajectory* m) {
    double v = 0;
    for (const auto& row : m->velocity) v = std::max(v, std::sqrt(row[0] * row[0] + row[1] * row[1] + row[2] * row[2]));
    std::printf("%s: trajectory: vehicle %s, %d samples at %g Hz, %.3f s, top speed %.3f m/s (v_max %g)\n", ch.c_str(),
                m->vehicle.c_str(), m->num_samples, m->rate_hz, m->duration_s, v, m->v_max);
    ++received;
  }
  void setpoint(const lcm::ReceiveBuffer*, const std::string& ch, const hhpso::lcmt_trajectory_setpoint* m) {
    std::printf("%s: t %.2f s  position %.3f %.3f %.3f  yaw %.3f\n", ch.c_str(), m->t, m->position[0], m->position[1],
                m->position[2], m->yaw);
    ++received;
  }
};

}  // namespace

int main(int argc, char** argv) {
  const std::string url = argc > 1 ? argv[1] : "udpm://239.255.76.67:7667?ttl=0";
  const std::string channel = argc > 2 ? argv[2] : "HHPSO_TRAJECTORY";
  const int count = argc > 3 ? std::atoi(argv[3]) : 0;
  const double timeout_s = argc > 4 ? std::atof(argv[4]) : 0.0;
  lcm::LCM lcm(url);
  if (!lcm.good()) {
    std::fprintf(stderr, "error: cannot open LCM url %s\n", url.c_str());
    return 2;
  }
  Printer printer;
  lcm.subscribe(channel + "_SUMMARY", &Printer::summary, &printer);
  lcm.subscribe(channel + "_BSPLINE", &Printer::bspline, &printer);
  lcm.subscribe(channel, &Printer::trajectory, &printer);
  lcm.subscribe(channel + "_SETPOINT", &Printer::setpoint, &printer);
  while (count <= 0 || printer.received < count) {
    const int rc = timeout_s > 0 ? lcm.handleTimeout(static_cast<int>(timeout_s * 1000)) : lcm.handle();
    if (rc <= 0) break;  // timeout or error (end of a replayed log)
    std::fflush(stdout);
  }
  return printer.received >= count ? 0 : 1;
}
