// The gated Joseph-form update of every aiding source (measurement_update.hpp has the model).
#include "irbnav/core/measurement_update.hpp"

#include <Eigen/Cholesky>  // LLT of the 3×3 innovation covariance (fixed size: no heap)
#include <cmath>

namespace irbnav::core {

namespace {

/// The gate's verdict on a distance d², counted in the source's status; true when the measurement is fused.
bool admit(const AidGate& gate, double d2, AidStatus& status, UpdateResult& out) {
  out.mahalanobis2 = d2;
  status.test_ratio = static_cast<float>(gate.chi2 > 0.0 ? d2 / gate.chi2 : d2);
  out.outcome = UpdateOutcome::kApplied;
  if (gate.chi2 > 0.0 && !(d2 <= gate.chi2)) {
    if (status.gated_in_a_row < gate.lockout) {
      ++status.gated_in_a_row;
      ++status.gated;
      out.outcome = UpdateOutcome::kGated;
      return false;
    }
    out.outcome = UpdateOutcome::kForced;
    if (status.forced < 0xFFFFu) ++status.forced;
  }
  status.gated_in_a_row = 0;
  ++status.fused;
  return true;
}

}  // namespace

template <typename S>
UpdateResult fuseMeasurement(Mat15<S>& p, const BlockMeasurement<S>& m, const AidGate& gate, AidStatus& status,
                             Vec15<S>& dx) {
  UpdateResult out;
  const int k = m.first;
  const Mat3<S> s = p.template block<3, 3>(k, k) + Mat3<S>::Identity() * (m.sigma * m.sigma);
  // S is symmetric positive definite; Cholesky has no absolute determinant threshold (the LU inverse's
  // 1e-5 in float rejected every attitude update: det S ≈ (1e-3 rad)⁶).
  const Eigen::LLT<Mat3<S>> llt(s);
  if (llt.info() != Eigen::Success) return out;
  // Column by column: a matrix right-hand side takes Eigen's blocked triangular solve, whose buffer is on
  // the heap where alloca is unavailable (the Cortex-M4F image); a vector one solves in place.
  Mat3<S> s_inv;
  for (int c = 0; c < 3; ++c) s_inv.col(c) = llt.solve(Vec3<S>::Unit(c));
  const S floor = static_cast<S>(gate.floor);
  const Eigen::LLT<Mat3<S>> gated(s + Mat3<S>::Identity() * (floor * floor));
  if (!admit(gate, static_cast<double>(m.r.dot(gated.solve(m.r))), status, out)) return out;
  if (out.outcome == UpdateOutcome::kForced && gate.reset_on_lockout) {
    out.reset = true;
    return out;
  }
  S r2 = m.sigma * m.sigma;
  if (gate.huber_k > 0.0) {
    const double d2 = static_cast<double>(m.r.dot(s_inv * m.r));
    const double limit = gate.huber_k * gate.huber_k * 3.0;
    if (d2 > limit) {
      // R / w with w = k √3 / d_S: S and its inverse again with the inflated R.
      r2 = static_cast<S>(static_cast<double>(r2) * std::sqrt(d2 / limit));
      const Eigen::LLT<Mat3<S>> weighted(p.template block<3, 3>(k, k) + Mat3<S>::Identity() * r2);
      if (weighted.info() != Eigen::Success) return UpdateResult{};
      for (int c = 0; c < 3; ++c) s_inv.col(c) = weighted.solve(Vec3<S>::Unit(c));
    }
  }
  const Eigen::Matrix<S, 15, 3> gain = p.template middleCols<3>(k).lazyProduct(s_inv);  // K = P Hᵀ S⁻¹
  dx = gain * m.r;
  // Joseph form with H selecting the block k, in place (no 15×15 temporary: the stack of the Cortex-M4F
  // image): A = (I - K H) P = P - K P_k (P_k its rows k), then P' = A (I - K H)ᵀ + K R Kᵀ
  // = A - A_k Kᵀ + K R Kᵀ (A_k its columns k).
  const Eigen::Matrix<S, 3, 15> p_rows = p.template middleRows<3>(k);
  p.noalias() -= gain.lazyProduct(p_rows);
  const Eigen::Matrix<S, 15, 3> a_cols = p.template middleCols<3>(k);
  p.noalias() -= a_cols.lazyProduct(gain.transpose());
  p.noalias() += (gain * r2).lazyProduct(gain.transpose());
  return out;
}

template <typename S>
UpdateResult fuseMeasurement(Mat15<S>& p, const RowMeasurement<S>& m, const AidGate& gate, AidStatus& status,
                             Vec15<S>& dx) {
  UpdateResult out;
  const S r2 = m.sigma * m.sigma;
  const Vec15<S> ph = p * m.h.transpose();
  const S s = m.h.dot(ph) + r2;
  if (!(s > S(0))) return out;
  const S floor = static_cast<S>(gate.floor);
  if (!admit(gate, static_cast<double>(m.r * m.r / (s + floor * floor)), status, out)) return out;
  if (out.outcome == UpdateOutcome::kForced && gate.reset_on_lockout) {
    out.reset = true;
    return out;
  }
  const Vec15<S> gain = ph / s;
  // Joseph form in place, as for a block: A = P - K (h P) = P - K phᵀ (P symmetric), then
  // P' = A - (A hᵀ) Kᵀ + K r² Kᵀ.
  p.noalias() -= gain * ph.transpose();
  const Vec15<S> ah = p * m.h.transpose();
  p.noalias() -= ah * gain.transpose();
  p.noalias() += (gain * r2) * gain.transpose();
  dx = gain * m.r;
  return out;
}

template UpdateResult fuseMeasurement(Mat15<float>&, const BlockMeasurement<float>&, const AidGate&, AidStatus&,
                                      Vec15<float>&);
template UpdateResult fuseMeasurement(Mat15<double>&, const BlockMeasurement<double>&, const AidGate&, AidStatus&,
                                      Vec15<double>&);
template UpdateResult fuseMeasurement(Mat15<float>&, const RowMeasurement<float>&, const AidGate&, AidStatus&,
                                      Vec15<float>&);
template UpdateResult fuseMeasurement(Mat15<double>&, const RowMeasurement<double>&, const AidGate&, AidStatus&,
                                      Vec15<double>&);

}  // namespace irbnav::core
