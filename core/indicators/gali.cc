#include "core/gali.h"

#include <Eigen/QR>
#include <cmath>
#include <stdexcept>

namespace atlas {

bool GaliOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error != nullptr) *error = "gali: " + message;
    return false;
  };
  if (k < 2 || k > kLeafDimension) {
    return fail("k = " + std::to_string(k) +
                " must lie in [2, 4] (the dimension of a symplectic leaf)");
  }
  if (!(std::isfinite(threshold) && threshold > 0 && threshold < 1)) {
    return fail("threshold must lie in (0, 1)");
  }
  return true;
}

Eigen::Matrix<double, 6, Eigen::Dynamic> LeafTangentFrame(const Body& body, const State& x, int k) {
  if (k < 1 || k > kLeafDimension) {
    throw std::invalid_argument("gali: a leaf frame has 1 to 4 vectors, not " + std::to_string(k));
  }
  const Vec3 omega = x.head<3>(), gamma = x.tail<3>();
  // An orthonormal basis of the normal space span{∇|Γ|², ∇⟨IΩ,Γ⟩}.
  State normals[2];
  normals[0] << Vec3::Zero(), gamma;
  normals[1] << body.inertia.cwiseProduct(gamma), body.inertia.cwiseProduct(omega);
  int num_normals = 0;
  for (State n : normals) {
    for (int pass = 0; pass < 2; ++pass) {
      for (int c = 0; c < num_normals; ++c) n -= normals[c].dot(n) * normals[c];
    }
    const double norm = n.norm();
    if (norm > 1e-12) normals[num_normals++] = n / norm;  // Γ = 0 or IΩ ∥ … : fewer normals
  }
  Eigen::Matrix<double, 6, Eigen::Dynamic> frame(6, k);
  int taken = 0;
  for (int candidate = 0; candidate < 6 && taken < k; ++candidate) {
    State v = State::Unit(candidate);
    // Twice, for round-off: first off the normals, then off the vectors taken.
    for (int pass = 0; pass < 2; ++pass) {
      for (int c = 0; c < num_normals; ++c) v -= normals[c].dot(v) * normals[c];
      for (int c = 0; c < taken; ++c) v -= frame.col(c).dot(v) * frame.col(c);
    }
    const double norm = v.norm();
    // Of six unit vectors at most two lie nearly in the normal space; 0.1
    // keeps every vector taken well conditioned.
    if (norm < 0.1) continue;
    frame.col(taken++) = v / norm;
  }
  if (taken < k) throw std::invalid_argument("gali: no leaf frame at this state");
  return frame;
}

double GeneralisedAlignmentIndex(const Eigen::Ref<const Eigen::MatrixXd>& vectors) {
  Eigen::MatrixXd unit = vectors;
  for (Eigen::Index c = 0; c < unit.cols(); ++c) unit.col(c).normalize();
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(unit);
  double volume = 1.0;
  for (Eigen::Index i = 0; i < unit.cols(); ++i) volume *= std::abs(qr.matrixQR()(i, i));
  return volume;
}

void GaliAccumulator::Start(const GaliOptions& options, const Body& body, const State& x0,
                            Eigen::Ref<Eigen::MatrixXd> vectors, double t0) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  if (vectors.rows() != 6 || vectors.cols() != options.k) {
    throw std::invalid_argument("gali: need 6 × " + std::to_string(options.k) + " vectors");
  }
  options_ = options;
  vectors = LeafTangentFrame(body, x0, options.k);
  aligned_ = false;
  alignment_time_ = t0;
  history_.clear();
}

void GaliAccumulator::Renormalize(double t, Eigen::Ref<Eigen::MatrixXd> vectors) {
  for (Eigen::Index c = 0; c < vectors.cols(); ++c) vectors.col(c).normalize();
  Measure(t, GeneralisedAlignmentIndex(vectors));
}

void GaliAccumulator::Measure(double t, double gali) {
  if (!aligned_) {
    alignment_time_ = t;
    aligned_ = gali < options_.threshold;
  }
  if (options_.record_history) history_.push_back({t, gali});
}

GaliResult GaliAccumulator::Finish(double t,
                                   const Eigen::Ref<const Eigen::MatrixXd>& vectors) const {
  GaliResult result;
  result.k = options_.k;
  result.threshold = options_.threshold;
  result.gali = GeneralisedAlignmentIndex(vectors);
  result.aligned = aligned_ || result.gali < options_.threshold;
  result.alignment_time = aligned_ ? alignment_time_ : t;
  result.history = history_;
  if (options_.record_history && (history_.empty() || history_.back().t < t)) {
    result.history.push_back({t, result.gali});
  }
  return result;
}

}  // namespace atlas
