#include "hhpso/refine.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <Eigen/Eigenvalues>

#include "hhpso/error.hpp"
#include "hhpso/random.hpp"

namespace hhpso {

namespace {
constexpr int kDecomposeEvery = 4;  // generations between eigendecompositions, at least
}  // namespace

Refiner::Refiner(int dimension, const RefineOptions& options)
    : options_(options), n_(dimension), solver_(std::max(dimension, 1)) {
  if (n_ < 1) throw InvalidInput("refine: dimension must be >= 1, got " + std::to_string(n_));
  // λ = 4 + 3 ln n (Hansen's default), raised to options.population: a larger generation
  // costs little more through the batch evaluation (whole blocks of 8 paths).
  lambda_ = std::max(options_.population, 4 + static_cast<int>(3.0 * std::log(n_)));
  mu_ = lambda_ / 2;
  weights_.resize(mu_);
  for (int i = 0; i < mu_; ++i) weights_[i] = std::log(mu_ + 0.5) - std::log(i + 1.0);
  weights_ /= weights_.sum();
  mu_eff_ = 1.0 / weights_.squaredNorm();
  const double n = n_;
  c_sigma_ = (mu_eff_ + 2) / (n + mu_eff_ + 5);
  d_sigma_ = 1 + 2 * std::max(0.0, std::sqrt((mu_eff_ - 1) / (n + 1)) - 1) + c_sigma_;
  c_c_ = (4 + mu_eff_ / n) / (n + 4 + 2 * mu_eff_ / n);
  c_1_ = 2 / ((n + 1.3) * (n + 1.3) + mu_eff_);
  c_mu_ = std::min(1 - c_1_, 2 * (mu_eff_ - 2 + 1 / mu_eff_) / ((n + 2) * (n + 2) + mu_eff_));
  chi_n_ = std::sqrt(n) * (1 - 1 / (4 * n) + 1 / (21 * n * n));
  for (Eigen::VectorXd* v :
       {&mean_, &old_mean_, &p_sigma_, &p_c_, &eig_, &step_, &whitened_, &range_, &lower_, &best_x_, &verified_x_})
    v->resize(n_);
  for (Eigen::MatrixXd* m : {&C_, &B_, &BD_}) m->resize(n_, n_);
  xs_.resize(lambda_, n_);
  ys_.resize(n_, lambda_);
  f_.resize(lambda_);
  cv_.resize(lambda_);
  order_.resize(lambda_);
}

void Refiner::decompose() {
  solver_.compute(C_);
  B_ = solver_.eigenvectors();
  eig_ = solver_.eigenvalues().cwiseMax(1e-20).cwiseSqrt();  // D
  BD_ = B_ * eig_.asDiagonal();
}

Refiner::Outcome Refiner::run(Search& search, Eigen::VectorXd& x, bool strict, long max_evaluations,
                              Search::Clock::time_point deadline, bool check_at_cut) {
  if (x.size() != n_ || search.dimension() != n_)
    throw InvalidInput("refine: the point must have " + std::to_string(n_) + " values");
  Outcome out;
  const long start_evaluations = search.evaluations();
  const auto spent = [&] { return search.evaluations() - start_evaluations; };
  const bool timed = deadline != Search::Clock::time_point::max();
  const double r = kFinalPenalty;
  for (int d = 0; d < n_; ++d) {
    lower_[d] = search.lower()[d];
    range_[d] = std::max(search.upper()[d] - lower_[d], 1e-9);
  }
  // Candidates ranked as the search ranks points, or with options.violation_first and
  // feasibility first an infeasible one by its violation alone (Deb's rule).
  const bool violation_first = options_.violation_first && search.options().feasibility_first;
  const auto better = [&](double fa, double cva, double fb, double cvb) {
    if (violation_first && (cva > 0.0 || cvb > 0.0)) return cva < cvb;
    return search.better(fa, cva, fb, cvb, r);
  };
  // The start as the search sees it, and whether it is strict on the scenario as given.
  double best_f, best_cv;
  search.evaluate(x.data(), best_f, best_cv);
  if (!strict) strict = search.strict_violation(x.data()) == 0.0;
  out.strict = strict;
  best_x_ = x;
  verified_x_ = x;
  bool verified_strict = strict, pending = false;
  double verified_f = best_f;

  // Accept the search's best if it is strictly successful and improves on the last
  // verified point (strictness first, then F): what makes the refinement never worse.
  const auto verify = [&] {
    pending = false;
    const bool s = search.strict_violation(best_x_.data()) == 0.0;
    if ((s && !verified_strict) || (s && best_f < verified_f)) {
      verified_x_ = best_x_;
      verified_f = best_f;
      verified_strict = true;
      out.improved = true;
    }
  };

  mean_ = (x - lower_).cwiseQuotient(range_);
  p_sigma_.setZero();
  p_c_.setZero();
  C_.setIdentity();
  B_.setIdentity();
  eig_.setOnes();
  BD_.setIdentity();
  double sigma = options_.initial_step;
  // The eigendecomposition is refreshed every few generations (Hansen's lazy update, which
  // C's slow change allows): at every generation it cost as much as the evaluations.
  const int decompose_every = std::max(kDecomposeEvery, static_cast<int>(1.0 / ((c_1_ + c_mu_) * n_ * 10.0)));
  // Stop when F has not improved by a relative 1e-9 in this many generations.
  const int stall_limit = 10 + static_cast<int>(std::ceil(30.0 * n_ / lambda_));
  // Check strictness every few improving generations, and at the end.
  constexpr int kVerifyEvery = 4;
  int stalled = 0, since_verify = 0;
  double stall_f = best_f;
  bool cut = false;  // ended by the evaluation cap or the deadline (not by convergence)
  for (int gen = 1;; ++gen) {
    if ((max_evaluations > 0 && spent() + lambda_ > max_evaluations) || (timed && Search::Clock::now() >= deadline)) {
      cut = true;
      break;
    }
    if (search.options().cancelled()) throw Cancelled();
    if (sigma * eig_.maxCoeff() < options_.tolerance) break;
    std::mt19937_64& rng = search.rng();
    for (int k = 0; k < lambda_; ++k) {
      for (int d = 0; d + 1 < n_; d += 2) standard_normal_pair(rng, step_[d], step_[d + 1]);
      if (n_ % 2 == 1) step_[n_ - 1] = standard_normal(rng);
      double* xk = xs_.row(k).data();
      for (int d = 0; d < n_; ++d) {
        const double u = std::min(std::max(mean_[d] + sigma * BD_.row(d).dot(step_), 0.0), 1.0);
        xk[d] = lower_[d] + range_[d] * u;
        ys_(d, k) = (u - mean_[d]) / sigma;  // the step actually taken, after the box
      }
    }
    search.evaluate_batch(xs_.data(), lambda_, f_.data(), cv_.data());
    std::iota(order_.begin(), order_.end(), 0);
    std::sort(order_.begin(), order_.end(), [&](int a, int b) { return better(f_[a], cv_[a], f_[b], cv_[b]); });
    const int top = order_[0];
    if (better(f_[top], cv_[top], best_f, best_cv)) {
      best_f = f_[top];
      best_cv = cv_[top];
      best_x_ = xs_.row(top).transpose();
      pending = best_cv <= 0.0;
    }
    if (pending && ++since_verify >= kVerifyEvery) {
      since_verify = 0;
      verify();
    }
    // Stall: F (among feasible bests) has not moved.
    if (best_cv <= 0.0 && best_f < stall_f - 1e-9 * std::abs(stall_f)) {
      stall_f = best_f;
      stalled = 0;
    } else if (++stalled >= stall_limit) {
      break;
    }
    // Recombination, evolution paths, covariance and step size.
    old_mean_ = mean_;
    step_.setZero();
    for (int i = 0; i < mu_; ++i) step_ += weights_[i] * ys_.col(order_[i]);
    mean_ = old_mean_ + sigma * step_;
    // C^{-1/2} · step = B D^{-1} Bᵀ step.
    whitened_.noalias() = B_.transpose() * step_;
    whitened_ = whitened_.cwiseQuotient(eig_);
    p_sigma_ = (1 - c_sigma_) * p_sigma_ + std::sqrt(c_sigma_ * (2 - c_sigma_) * mu_eff_) * (B_ * whitened_);
    const double ps_norm = p_sigma_.norm();
    const bool h_sigma = ps_norm / std::sqrt(1 - std::pow(1 - c_sigma_, 2.0 * gen)) < (1.4 + 2 / (n_ + 1.0)) * chi_n_;
    p_c_ = (1 - c_c_) * p_c_ + (h_sigma ? std::sqrt(c_c_ * (2 - c_c_) * mu_eff_) : 0.0) * step_;
    C_ *= 1 - c_1_ - c_mu_;
    C_.noalias() += c_1_ * (p_c_ * p_c_.transpose());
    if (!h_sigma) C_ += c_1_ * c_c_ * (2 - c_c_) * C_;
    for (int i = 0; i < mu_; ++i)
      C_.noalias() += c_mu_ * weights_[i] * ys_.col(order_[i]) * ys_.col(order_[i]).transpose();
    sigma *= std::exp(std::min(1.0, (c_sigma_ / d_sigma_) * (ps_norm / chi_n_ - 1)));
    if (gen % decompose_every == 0) decompose();
  }
  if (pending && (check_at_cut || !cut)) verify();
  if (out.improved) x = verified_x_;
  out.strict = verified_strict;
  out.evaluations = spent();
  return out;
}

Result refine_result(Search& search, Refiner& refiner, Result start, long max_evaluations,
                     Search::Clock::time_point deadline, bool check_at_cut) {
  const int m = static_cast<int>(start.control_points.rows());
  Eigen::VectorXd x(search.dimension());
  if (m - 2 != search.dimension() / 3)
    throw InvalidInput("refine: the plan's control points do not match the search's problem");
  for (int j = 1; j + 1 < m; ++j) x.segment<3>(3 * (j - 1)) = start.control_points.row(j).transpose();
  const Refiner::Outcome o = refiner.run(search, x, start.strict_success(), max_evaluations, deadline, check_at_cut);
  start.evaluations += o.evaluations;
  if (!o.improved) return start;
  Result r = make_result(search.report(), x.data(), start.algorithm, start.seed);
  if (!better_result(r, start)) return start;
  r.history_fitness = std::move(start.history_fitness);
  r.history_constraint_value = std::move(start.history_constraint_value);
  r.evaluations = start.evaluations + 1;
  r.iterations = start.iterations;
  r.restart = start.restart;
  r.time_s = start.time_s;
  return r;
}

}  // namespace hhpso
