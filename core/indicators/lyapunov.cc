#include "core/lyapunov.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/lane_math.h"

namespace atlas {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ln |R_ii| of a = QR and, if `frame` is given, the orthonormal Q with the
// signs that make every R_ii positive (so column 0 keeps its direction).
void QrLogs(Eigen::HouseholderQR<Eigen::MatrixXd>& qr, const Eigen::Ref<const Eigen::MatrixXd>& a,
            Eigen::VectorXd& logs, Eigen::MatrixXd* frame) {
  const Eigen::Index k = a.cols();
  logs.resize(k);
  if (k == 1) {
    const double norm = a.col(0).norm();
    logs(0) = lanes::Log(norm);
    if (frame != nullptr) *frame = a / norm;
    return;
  }
  qr.compute(a);
  const Eigen::MatrixXd& r = qr.matrixQR();  // R in the upper triangle
  for (Eigen::Index i = 0; i < k; ++i) logs(i) = lanes::Log(std::abs(r(i, i)));
  if (frame != nullptr) {
    *frame = qr.householderQ() * Eigen::MatrixXd::Identity(a.rows(), k);
    for (Eigen::Index i = 0; i < k; ++i) {
      if (r(i, i) < 0) frame->col(i) = -frame->col(i);
    }
  }
}

// Tolerance for "t has reached the transient" against rounding of t = n·h.
bool Reached(double elapsed, double transient) {
  return elapsed >= transient - 1e-9 * std::max(1.0, transient);
}

}  // namespace

bool LyapunovOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error != nullptr) *error = "lyapunov: " + message;
    return false;
  };
  if (num_exponents < 1) return fail("num_exponents must be ≥ 1");
  if (!(std::isfinite(renormalization_interval) && renormalization_interval > 0)) {
    return fail("renormalization_interval must be finite and > 0");
  }
  if (!(std::isfinite(transient) && transient >= 0)) {
    return fail("transient must be finite and ≥ 0");
  }
  if (initial_tangent.size() > 0 && !(initial_tangent.allFinite() && initial_tangent.norm() > 0)) {
    return fail("initial_tangent must be finite and non-zero");
  }
  return true;
}

void LyapunovAccumulator::Start(const LyapunovOptions& options,
                                Eigen::Ref<Eigen::MatrixXd> tangents, double t0) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  const Eigen::Index d = tangents.rows(), k = tangents.cols();
  if (k != options.num_exponents || k > d) {
    throw std::invalid_argument(
        "lyapunov: need num_exponents = " + std::to_string(options.num_exponents) +
        " tangent vectors, at most the dimension " + std::to_string(d));
  }
  if (options.initial_tangent.size() != 0 && options.initial_tangent.size() != d) {
    throw std::invalid_argument("lyapunov: initial_tangent has the wrong dimension");
  }
  options_ = options;
  Eigen::VectorXd first = options.initial_tangent.size() == d
                              ? Eigen::VectorXd(options.initial_tangent)
                              : Eigen::VectorXd::Ones(d);
  // Gram–Schmidt (twice, for round-off) over δ(0), e_0, e_1, …, skipping the
  // candidates that are nearly dependent on those already taken.
  Eigen::Index taken = 0;
  for (Eigen::Index candidate = -1; taken < k && candidate < d; ++candidate) {
    Eigen::VectorXd v = candidate < 0 ? first : Eigen::VectorXd::Unit(d, candidate);
    for (int pass = 0; pass < 2; ++pass) {
      for (Eigen::Index c = 0; c < taken; ++c) v -= tangents.col(c).dot(v) * tangents.col(c);
    }
    const double norm = v.norm();
    if (candidate >= 0 && norm < 1e-3) continue;
    tangents.col(taken++) = v / norm;
  }

  t0_ = t0;
  last_t_ = t0;
  measuring_ = options.transient <= 0;
  measure_start_ = t0;
  log_sums_ = Eigen::VectorXd::Zero(k);
  log_growth_ = 0;
  log_previous_ = 0;
  fli_ = 0;  // ln |δ(0)| = 0 is part of the supremum
  megno_sum_ = 0;
  megno_y_ = 0;
  megno_integral_ = 0;
  SetStartRate(kUnknownRate);
  history_.clear();
}

void LyapunovAccumulator::SetStartRate(double log_rate) {
  log_rate_ = log_rate;
  megno_y_rate_ = log_rate;  // Y(t) = L'(0)·t + O(t²) near 0
}

void LyapunovAccumulator::ObserveStep(double t, double h,
                                      const Eigen::Ref<const Eigen::MatrixXd>& tangents,
                                      double log_rate) {
  const double log_norm = lanes::Log(tangents.col(0).norm());
  const double increment = log_norm - log_previous_;  // ΔL = ln(|δ_k| / |δ_{k−1}|)
  log_previous_ = log_norm;
  fli_ = std::max(fli_, log_growth_ + log_norm);
  // The step [a, b] = [t − h, t] from the start; the h² terms only where both
  // ends' rates are known (NaN propagates: the test is the finiteness).
  const double b = t - t0_, a = b - h, h2 = h * h / 12;
  const double s_correction = h2 * (log_rate_ - log_rate);
  megno_sum_ += 0.5 * (a + b) * increment - (std::isfinite(s_correction) ? s_correction : 0.0);
  const double y_a = megno_y_;
  megno_y_ = 2 * megno_sum_ / b;
  const double y_rate = 2 * log_rate - megno_y_ / b;
  const double y_correction = h2 * (megno_y_rate_ - y_rate);
  megno_integral_ +=
      0.5 * h * (y_a + megno_y_) + (std::isfinite(y_correction) ? y_correction : 0.0);
  log_rate_ = log_rate;
  megno_y_rate_ = y_rate;
  last_t_ = t;
}

void LyapunovAccumulator::Renormalize(double t, Eigen::Ref<Eigen::MatrixXd> tangents) {
  QrLogs(qr_, tangents, logs_, &frame_);
  tangents = frame_;
  log_growth_ += logs_(0);
  log_previous_ = 0;  // column 0 is a unit vector again
  if (measuring_) {
    log_sums_ += logs_;
  } else if (Reached(t - t0_, options_.transient)) {
    measuring_ = true;  // the growth up to here was the transient's
    measure_start_ = t;
  }
  if (options_.record_history) {
    // As Finish would report them at t (⟨Y⟩ over the same span, last_t_).
    const double elapsed = last_t_ - t0_;
    const double mle =
        measuring_ && t > measure_start_ ? log_sums_(0) / (t - measure_start_) : kNaN;
    history_.push_back(
        {t, log_growth_, megno_y_, elapsed > 0 ? megno_integral_ / elapsed : 0.0, mle, fli_});
  }
}

LyapunovResult LyapunovAccumulator::Finish(
    double t, const Eigen::Ref<const Eigen::MatrixXd>& tangents) const {
  Eigen::HouseholderQR<Eigen::MatrixXd> qr;
  Eigen::VectorXd logs;
  QrLogs(qr, tangents, logs, nullptr);
  LyapunovResult result;
  result.exponents.assign(tangents.cols(), kNaN);
  if (measuring_ && t > measure_start_) {
    result.measured_time = t - measure_start_;
    for (Eigen::Index i = 0; i < tangents.cols(); ++i) {
      result.exponents[i] = (log_sums_(i) + logs(i)) / result.measured_time;
    }
  }
  result.mle = result.exponents[0];
  result.fli = fli_;
  const double elapsed = last_t_ - t0_;
  result.megno_y = megno_y_;
  result.megno = elapsed > 0 ? megno_integral_ / elapsed : 0.0;
  result.history = history_;
  if (options_.record_history && (history_.empty() || history_.back().t < t)) {
    result.history.push_back(
        {t, log_growth_ + logs(0), result.megno_y, result.megno, result.mle, result.fli});
  }
  return result;
}

namespace internal {

long StepsPerEvent(double interval, double h) {
  return std::max(1L, std::lround(std::min(interval / h, 0x1.0p62)));
}

long TransientEndStep(double transient, double h) {
  if (!(transient > 0)) return 0;
  return static_cast<long>(std::ceil(std::min(transient / h - 1e-9, 0x1.0p62)));
}

}  // namespace internal

LyapunovResult RunTangentMap(const TangentMapStep& step, int dimension, double h, long steps,
                             const LyapunovOptions& options) {
  LyapunovAccumulator accumulator;
  Eigen::MatrixXd tangents(dimension, options.num_exponents);
  accumulator.Start(options, tangents, 0.0);
  const long every = internal::StepsPerEvent(options.renormalization_interval, h);
  const long transient_step = internal::TransientEndStep(options.transient, h);
  for (long n = 1; n <= steps; ++n) {
    const double t = static_cast<double>(n) * h;
    step(t - h, h, tangents);
    accumulator.ObserveStep(t, h, tangents);
    if (n % every == 0 || n == transient_step) accumulator.Renormalize(t, tangents);
  }
  return accumulator.Finish(static_cast<double>(steps) * h, tangents);
}

}  // namespace atlas
