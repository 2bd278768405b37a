#include "hhpso/lcm_export.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "hhpso/error.hpp"

namespace hhpso {
namespace {

std::string one_line(std::string text) {
  for (char& c : text)
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  std::string out;
  for (char c : text)
    if (!(c == ' ' && (out.empty() || out.back() == ' '))) out += c;
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

/// Captures what the C library writes to stderr (file descriptor 2) while alive: the LCM
/// library reports provider errors there, and hhpso reports them in its exception instead.
class StderrCapture {
 public:
  StderrCapture() {
    std::fflush(stderr);
    file_ = std::tmpfile();
    saved_ = file_ ? ::dup(2) : -1;
    if (saved_ >= 0) ::dup2(::fileno(file_), 2);
  }
  ~StderrCapture() {
    restore();
    if (file_) std::fclose(file_);
  }
  std::string text() {
    restore();
    if (!file_) return "";
    std::rewind(file_);
    std::string out;
    char buf[512];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, file_)) > 0) out.append(buf, n);
    return one_line(out);
  }

 private:
  void restore() {
    if (saved_ >= 0) {
      std::fflush(stderr);
      ::dup2(saved_, 2);
      ::close(saved_);
      saved_ = -1;
    }
  }
  std::FILE* file_ = nullptr;
  int saved_ = -1;
};

std::vector<std::vector<double>> rows(const Points& p) {
  std::vector<std::vector<double>> out(static_cast<std::size_t>(p.rows()), std::vector<double>(3));
  for (Eigen::Index i = 0; i < p.rows(); ++i)
    for (int d = 0; d < 3; ++d) out[static_cast<std::size_t>(i)][d] = p(i, d);
  return out;
}

template <class Message>
std::vector<std::uint8_t> encode(const Message& m) {
  std::vector<std::uint8_t> buf(static_cast<std::size_t>(m.getEncodedSize()));
  if (m.encode(buf.data(), 0, static_cast<int>(buf.size())) < 0)
    throw InvalidInput(std::string("could not encode an LCM message of type ") + Message::getTypeName());
  return buf;
}

// The provider part of an LCM URL must be one the library knows; checked before creating
// the LCM so that a typo gives our message, not the library's.
void check_url(const std::string& url) {
  const auto colon = url.find("://");
  const std::string provider = colon == std::string::npos ? "" : url.substr(0, colon);
  for (const char* known : {"udpm", "memq", "file", "tcpq", "mpudpm"})
    if (provider == known) return;
  throw InvalidInput("lcm url '" + url +
                     "' is malformed: expected PROVIDER://... with PROVIDER one of udpm, "
                     "memq, file, tcpq (e.g. udpm://239.255.76.67:7667?ttl=0)");
}

}  // namespace

LcmChannels LcmChannels::from_base(const std::string& base) {
  if (base.empty()) throw InvalidInput("lcm channel must not be empty");
  return {base, base + "_SUMMARY", base + "_BSPLINE", base + "_SETPOINT"};
}

std::int64_t lcm_utime_now() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

lcmt_plan_summary make_lcm_plan_summary(const Result& result, std::int64_t utime) {
  lcmt_plan_summary m;
  m.utime = utime;
  m.scenario = result.scenario;
  m.algorithm = result.algorithm;
  m.seed = static_cast<std::int64_t>(result.seed);
  m.fitness = result.fitness();
  m.objective = result.evaluation.objective;
  m.constraint_value = result.evaluation.constraint_value;
  m.success = result.evaluation.success;
  m.strict_success = result.evaluation.strict_success;
  m.evaluations = static_cast<std::int64_t>(result.evaluations);
  m.iterations = result.iterations;
  m.planning_time_s = result.time_s;
  return m;
}

lcmt_bspline make_lcm_bspline(const Trajectory& trajectory, std::int64_t utime) {
  lcmt_bspline m;
  m.utime = utime;
  m.degree = Trajectory::degree();
  const Eigen::VectorXd& knots = trajectory.knots();
  m.num_knots = static_cast<std::int32_t>(knots.size());
  m.knots.assign(knots.data(), knots.data() + knots.size());
  m.num_control_points = static_cast<std::int32_t>(trajectory.control_points().rows());
  m.control_points = rows(trajectory.control_points());
  m.duration_s = trajectory.duration();
  m.scale = trajectory.scale();
  return m;
}

lcmt_trajectory make_lcm_trajectory(const Trajectory& trajectory, double rate_hz, std::int64_t utime) {
  const TrajectorySamples s = trajectory.sample_at_rate(rate_hz);
  lcmt_trajectory m;
  m.utime = utime;
  m.vehicle = trajectory.vehicle().name;
  m.v_max = trajectory.vehicle().v_max;
  m.a_max = trajectory.vehicle().a_max;
  m.yaw_rate_max = trajectory.vehicle().yaw_rate_max;
  m.duration_s = trajectory.duration();
  m.rate_hz = rate_hz;
  m.num_samples = static_cast<std::int32_t>(s.t.size());
  m.t.assign(s.t.data(), s.t.data() + s.t.size());
  m.position = rows(s.position);
  m.velocity = rows(s.velocity);
  m.acceleration = rows(s.acceleration);
  m.yaw.assign(s.yaw.data(), s.yaw.data() + s.yaw.size());
  return m;
}

lcmt_trajectory_setpoint make_lcm_setpoint(const TrajectorySample& sample, std::int64_t utime) {
  lcmt_trajectory_setpoint m;
  m.utime = utime;
  m.t = sample.t;
  for (int d = 0; d < 3; ++d) {
    m.position[d] = sample.position[d];
    m.velocity[d] = sample.velocity[d];
    m.acceleration[d] = sample.acceleration[d];
  }
  m.yaw = sample.yaw;
  m.yaw_rate = sample.yaw_rate;
  return m;
}

void publish_plan(lcm::LCM& lcm, const LcmChannels& channels, const Result& result, const Trajectory& trajectory,
                  double rate_hz) {
  if (!lcm.good()) throw InvalidInput("lcm: the LCM instance is not initialized");
  const std::int64_t now = lcm_utime_now();
  const lcmt_trajectory sampled = make_lcm_trajectory(trajectory, rate_hz, now);
  const lcmt_plan_summary summary = make_lcm_plan_summary(result, now);
  const lcmt_bspline spline = make_lcm_bspline(trajectory, now);
  if (lcm.publish(channels.summary, &summary) != 0 || lcm.publish(channels.bspline, &spline) != 0 ||
      lcm.publish(channels.trajectory, &sampled) != 0)
    throw InvalidInput("lcm: publishing on " + channels.trajectory + " failed");
}

void publish_plan(const std::string& url, const LcmChannels& channels, const Result& result,
                  const Trajectory& trajectory, double rate_hz) {
  check_url(url);
  trajectory.sample_at_rate(rate_hz);  // a bad rate fails before anything is sent
  StderrCapture capture;
  std::unique_ptr<lcm::LCM> lcm;
  int failed = 0;
  {
    lcm = std::make_unique<lcm::LCM>(url);
    if (lcm->good()) {
      const std::int64_t now = lcm_utime_now();
      const lcmt_plan_summary summary = make_lcm_plan_summary(result, now);
      const lcmt_bspline spline = make_lcm_bspline(trajectory, now);
      const lcmt_trajectory sampled = make_lcm_trajectory(trajectory, rate_hz, now);
      failed = lcm->publish(channels.summary, &summary) != 0 || lcm->publish(channels.bspline, &spline) != 0 ||
               lcm->publish(channels.trajectory, &sampled) != 0;
    }
  }
  const bool good = lcm->good();
  lcm.reset();  // closes sockets and files before stderr comes back
  const std::string said = capture.text();
  if (!good) throw InvalidInput("lcm url '" + url + "' cannot be opened" + (said.empty() ? "" : ": " + said));
  if (failed) throw InvalidInput("lcm url '" + url + "': publishing failed" + (said.empty() ? "" : ": " + said));
}

int write_plan_log(const std::string& path, const LcmChannels& channels, const Result& result,
                   const Trajectory& trajectory, double rate_hz, std::int64_t start_utime) {
  const TrajectorySamples s = trajectory.sample_at_rate(rate_hz);
  const std::string tmp = path + ".tmp-" + std::to_string(::getpid());
  int events = 0;
  {
    lcm::LogFile log(tmp, "w");
    if (!log.good()) throw InvalidInput("cannot write LCM log '" + path + "'");
    auto write = [&](const std::string& channel, std::int64_t utime, const std::vector<std::uint8_t>& data) {
      lcm::LogEvent e;
      e.eventnum = events;
      e.timestamp = utime;
      e.channel = channel;
      e.datalen = static_cast<std::int32_t>(data.size());
      e.data = const_cast<std::uint8_t*>(data.data());
      if (log.writeEvent(&e) != 0) throw InvalidInput("cannot write LCM log '" + path + "'");
      ++events;
    };
    try {
      write(channels.summary, start_utime, encode(make_lcm_plan_summary(result, start_utime)));
      write(channels.bspline, start_utime, encode(make_lcm_bspline(trajectory, start_utime)));
      write(channels.trajectory, start_utime, encode(make_lcm_trajectory(trajectory, rate_hz, start_utime)));
      for (Eigen::Index i = 0; i < s.t.size(); ++i) {
        TrajectorySample sample;
        sample.t = s.t[i];
        sample.position = s.position.row(i).transpose();
        sample.velocity = s.velocity.row(i).transpose();
        sample.acceleration = s.acceleration.row(i).transpose();
        sample.jerk = s.jerk.row(i).transpose();
        sample.yaw = s.yaw[i];
        sample.yaw_rate = s.yaw_rate[i];
        const std::int64_t utime = start_utime + static_cast<std::int64_t>(std::llround(s.t[i] * 1e6));
        write(channels.setpoint, utime, encode(make_lcm_setpoint(sample, utime)));
      }
    } catch (...) {
      std::remove(tmp.c_str());
      throw;
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw InvalidInput("cannot write LCM log '" + path + "'");
  }
  return events;
}

}  // namespace hhpso
