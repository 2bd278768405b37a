#include <cmath>
#include <string>

#include "hhpso/detail/format.hpp"
#include "hhpso/error.hpp"
#include "hhpso/limits.hpp"
#include "hhpso/sim_options.hpp"

namespace hhpso {

using detail::num;

void SimOptions::validate() const {
  auto positive = [](const char* field, double v) {
    if (!(v > 0) || !std::isfinite(v))
      throw InvalidInput(std::string(field) + " must be > 0 and finite, got " + num(v));
  };
  auto non_negative = [](const char* field, double v) {
    if (!(v >= 0) || !std::isfinite(v))
      throw InvalidInput(std::string(field) + " must be >= 0 and finite, got " + num(v));
  };
  auto at_most = [](const char* field, double v, double hi, const char* unit) {
    if (v > hi) throw InvalidInput(std::string(field) + " must be at most " + num(hi) + " " + unit + ", got " + num(v));
  };
  positive("step", step);
  if (step < Limits::kMinSimStep || step > Limits::kMaxSimStep)
    throw InvalidInput("step must be in [" + num(Limits::kMinSimStep) + ", " + num(Limits::kMaxSimStep) +
                       "] s (finer wastes time, coarser is unstable), got " + num(step));
  positive("history_rate", history_rate);
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(wind[i]) || std::abs(wind[i]) > Limits::kMaxWindSpeed)
      throw InvalidInput("wind[" + std::to_string(i) + "] must be finite and at most " + num(Limits::kMaxWindSpeed) +
                         " m/s in size, got " + num(wind[i]));
  non_negative("settle_time", settle_time);
  at_most("settle_time", settle_time, Limits::kMaxSettleTime, "s");
  non_negative("goal_tolerance", goal_tolerance);
  non_negative("divergence_distance", divergence_distance);
  positive("divergence_attitude", divergence_attitude);
  non_negative("divergence_hold", divergence_hold);
  non_negative("gust_intensity", gust_intensity);
  at_most("gust_intensity", gust_intensity, Limits::kMaxGustIntensity, "m/s");
  positive("gust_time_constant", gust_time_constant);
  if (gust_time_constant < Limits::kMinGustTimeConstant || gust_time_constant > Limits::kMaxGustTimeConstant)
    throw InvalidInput("gust_time_constant must be in [" + num(Limits::kMinGustTimeConstant) + ", " +
                       num(Limits::kMaxGustTimeConstant) + "] s, got " + num(gust_time_constant));
  if (!controller.empty() && controller != "se3" && controller != "mellinger")
    throw InvalidInput("controller must be se3 or mellinger, got '" + detail::printable(controller) + "'");
}

}  // namespace hhpso
