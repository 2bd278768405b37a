#pragma once
// hhpso::lcm: a plan and its trajectory as LCM messages (package hhpso, lcm/types/*.lcm),
// published on an lcm::LCM or written into an LCM log file.

#include <cstdint>
#include <string>

#include <lcm/lcm-cpp.hpp>

#include "hhpso/lcmt_bspline.hpp"
#include "hhpso/lcmt_plan_summary.hpp"
#include "hhpso/lcmt_trajectory.hpp"
#include "hhpso/lcmt_trajectory_setpoint.hpp"
#include "hhpso/result.hpp"
#include "hhpso/trajectory.hpp"

namespace hhpso {

/// The channels of one plan, from a base name (default "HHPSO_TRAJECTORY"): the sampled
/// trajectory on the base channel, the summary, the B-spline and the per-sample setpoints
/// on base + "_SUMMARY", "_BSPLINE", "_SETPOINT".
struct LcmChannels {
  std::string trajectory, summary, bspline, setpoint;
  static LcmChannels from_base(const std::string& base = "HHPSO_TRAJECTORY");
};

/// Microseconds since the epoch, now.
std::int64_t lcm_utime_now();

lcmt_plan_summary make_lcm_plan_summary(const Result& result, std::int64_t utime);
lcmt_bspline make_lcm_bspline(const Trajectory& trajectory, std::int64_t utime);
/// The trajectory sampled at rate_hz (Trajectory::sample_at_rate).
lcmt_trajectory make_lcm_trajectory(const Trajectory& trajectory, double rate_hz, std::int64_t utime);
lcmt_trajectory_setpoint make_lcm_setpoint(const TrajectorySample& sample, std::int64_t utime);

/// Publishes the summary, the B-spline and the sampled trajectory (in that order) on `lcm`.
/// Throws InvalidInput when `lcm` is not good or a publish fails.
void publish_plan(lcm::LCM& lcm, const LcmChannels& channels, const Result& result, const Trajectory& trajectory,
                  double rate_hz);

/// Opens an LCM for `url` (e.g. "udpm://239.255.76.67:7667?ttl=0", "memq://",
/// "file:///tmp/x.lcmlog?mode=w"), publishes the plan on it and closes it. A malformed URL
/// or one that cannot be reached throws InvalidInput with a one-line message; what the LCM
/// library prints while trying goes into that message instead of stderr.
void publish_plan(const std::string& url, const LcmChannels& channels, const Result& result,
                  const Trajectory& trajectory, double rate_hz);

/// Writes an LCM log file (whole or not at all: a temporary file renamed over `path`): at
/// start_utime the summary, the B-spline and the sampled trajectory, then one setpoint per
/// sample at start_utime + t, so that lcm-logplayer replays the setpoints at the
/// trajectory's own pace. Returns the number of events written.
int write_plan_log(const std::string& path, const LcmChannels& channels, const Result& result,
                   const Trajectory& trajectory, double rate_hz, std::int64_t start_utime);

}  // namespace hhpso
