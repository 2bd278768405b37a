#include "hhpso/optimizers/mwps.hpp"

#include <algorithm>
#include <cmath>

#include "hhpso/random.hpp"
#include "hhpso/search.hpp"

namespace hhpso {

namespace {
constexpr double kTwoPi = 6.283185307179586476925286766559;
}

const OptionFields<MwpsOptions>& MwpsOptions::fields() {
  using O = MwpsOptions;
  static const OptionFields<O> table = {
      {"eliminated", &O::eliminated, "worst wolves replaced by new ones each cycle (at most N - 1)",
       FieldRange::at_least(0)},
      {"scouts", &O::scouts, "safari (scout) wolves (at most N - 1)", FieldRange::at_least(0)},
      {"directions", &O::directions, "h: directions a scout tries", FieldRange::at_least(1)},
      {"step_fraction", &O::step_fraction, "scouting step as a fraction of each range (raid 2x, siege 1/2x)",
       FieldRange::above(0)},
  };
  return table;
}

void MwpsOptions::validate() const { validate_fields(*this, fields(), "mwps"); }

Mwps::Mwps(const Problem& problem, const MwpsOptions& options, const OptimizerContext& context) : options_(options) {
  context.validate();
  options_.validate();
  const int n = context.particles, dimension = problem.dimension();
  const double* lower = problem.lower().data();
  const double* upper = problem.upper().data();
  scouts_ = std::min(options_.scouts, n - 1);
  eliminated_ = std::min(options_.eliminated, n - 1);
  x_.setZero(n, dimension);
  scout_trials_.setZero(std::max(options_.directions, 1), dimension);
  scout_f_.setZero(std::max(options_.directions, 1));
  scout_cv_.setZero(std::max(options_.directions, 1));
  f_.setZero(n);
  cv_.setZero(n);
  step_a_.resize(dimension);
  for (int d = 0; d < dimension; ++d) step_a_[d] = options_.step_fraction * (upper[d] - lower[d]);
  trial_.setZero(dimension);
  best_trial_.setZero(dimension);
  phase_offsets_.setZero(dimension);
  order_.resize(n);
  per_step_ = static_cast<double>(context.matched_evaluations - n) / context.iterations;
}

void Mwps::select_lead(const Search& search, double r) {
  for (int k = 0; k < x_.rows(); ++k)
    if (search.better(f_[k], cv_[k], f_[lead_], cv_[lead_], r)) lead_ = k;
}

void Mwps::consider_lead(const Search& search, int k, double r) {
  if (search.better(f_[k], cv_[k], f_[lead_], cv_[lead_], r)) lead_ = k;
}

void Mwps::rank(const Search& search, double r) {
  for (int k = 0; k < static_cast<int>(order_.size()); ++k) order_[k] = k;
  std::sort(order_.begin(), order_.end(), [&](int a, int b) { return search.better(f_[a], cv_[a], f_[b], cv_[b], r); });
  lead_ = order_[0];
}

void Mwps::initialize(Search& search, double r) {
  for (int k = 0; k < x_.rows(); ++k) search.sample_uniform(x_.row(k).data());
  search.evaluate_batch(x_.data(), static_cast<int>(x_.rows()), f_.data(), cv_.data());
  rank(search, r);
  phase_ = Phase::Scout;
  index_ = 0;
  skip_finished_phases();  // a pack too small for scouts starts with the raid
  allowance_ = 0;
}

int Mwps::next_cost() const { return phase_ == Phase::Scout ? options_.directions : 1; }

void Mwps::advance() {
  ++index_;
  skip_finished_phases();
}

void Mwps::skip_finished_phases() {
  const int n = static_cast<int>(x_.rows());
  for (;;) {
    const int length = phase_ == Phase::Scout   ? scouts_
                       : phase_ == Phase::Raid  ? n - 1 - scouts_
                       : phase_ == Phase::Siege ? n
                                                : eliminated_;
    if (index_ < length) return;
    index_ = 0;
    phase_ = phase_ == Phase::Scout   ? Phase::Raid
             : phase_ == Phase::Raid  ? Phase::Siege
             : phase_ == Phase::Siege ? Phase::Renew
                                      : Phase::Scout;
  }
}

void Mwps::move(Search& search, double r) {
  const int n = static_cast<int>(x_.rows()), dim = static_cast<int>(x_.cols());
  std::mt19937_64& rng = search.rng();
  // Roles are given at the start of a cycle (scouts, or the raid if there are none) and
  // the worst are found anew before the renewal.
  const bool cycle_start = phase_ == Phase::Scout || (phase_ == Phase::Raid && scouts_ == 0);
  if (index_ == 0 && (cycle_start || phase_ == Phase::Renew)) rank(search, r);
  switch (phase_) {
    case Phase::Scout: {
      const int k = order_[1 + index_];
      const int h = options_.directions;
      for (int d = 0; d < dim; ++d) phase_offsets_[d] = kTwoPi * uniform01(rng);
      double best_f = f_[k], best_cv = cv_[k];
      bool improved = false;
      // The h directions, then one batch evaluation of them.
      for (int p = 1; p <= h; ++p) {
        double* trial = scout_trials_.row(p - 1).data();
        for (int d = 0; d < dim; ++d) trial[d] = x_(k, d) + std::sin(kTwoPi * p / h + phase_offsets_[d]) * step_a_[d];
        search.enforce_bounds(trial, nullptr);
      }
      search.evaluate_batch(scout_trials_.data(), h, scout_f_.data(), scout_cv_.data());
      for (int p = 0; p < h; ++p) {
        if (search.better(scout_f_[p], scout_cv_[p], best_f, best_cv, r)) {
          best_trial_ = scout_trials_.row(p).transpose();
          best_f = scout_f_[p];
          best_cv = scout_cv_[p];
          improved = true;
        }
      }
      if (improved) {
        x_.row(k) = best_trial_.transpose();
        f_[k] = best_f;
        cv_[k] = best_cv;
        consider_lead(search, k, r);
      }
      break;
    }
    case Phase::Raid: {
      const int k = order_[1 + scouts_ + index_];
      if (k == lead_) break;  // it became the lead during this cycle: it stays
      for (int d = 0; d < dim; ++d) {
        const double gap = x_(lead_, d) - x_(k, d);
        x_(k, d) += 2.0 * step_a_[d] * (gap > 0 ? 1.0 : gap < 0 ? -1.0 : 0.0);
      }
      search.enforce_bounds(x_.row(k).data(), nullptr);
      search.evaluate(x_.row(k).data(), f_[k], cv_[k]);
      consider_lead(search, k, r);
      break;
    }
    case Phase::Siege: {
      const int k = index_;
      if (k == lead_) break;
      for (int d = 0; d < dim; ++d) trial_[d] = x_(k, d) + uniform(rng, -1.0, 1.0) * 0.5 * step_a_[d];
      search.enforce_bounds(trial_.data(), nullptr);
      double f, cv;
      search.evaluate(trial_.data(), f, cv);
      if (search.better(f, cv, f_[k], cv_[k], r)) {
        x_.row(k) = trial_.transpose();
        f_[k] = f;
        cv_[k] = cv;
        consider_lead(search, k, r);
      }
      break;
    }
    case Phase::Renew: {
      const int k = order_[n - 1 - index_];
      search.sample_uniform(x_.row(k).data());
      search.evaluate(x_.row(k).data(), f_[k], cv_[k]);
      if (k == lead_) select_lead(search, r);
      consider_lead(search, k, r);
      break;
    }
  }
}

void Mwps::step(Search& search, double /*progress*/, double r) {
  select_lead(search, r);
  allowance_ += per_step_;
  int idle = 0;  // moves in a row that cost nothing (a pack of one wolf has only those)
  for (int cost = next_cost(); allowance_ >= cost && idle <= x_.rows(); cost = next_cost()) {
    // Moves that are skipped (the lead's own raid or siege) cost nothing.
    const long before = search.evaluations();
    move(search, r);
    const long spent = search.evaluations() - before;
    allowance_ -= static_cast<double>(spent);
    idle = spent == 0 ? idle + 1 : 0;
    advance();
  }
}

}  // namespace hhpso
