// One linearised Kalman measurement update shared by both filters: chi-square gate on the
// normalised innovation, then the Joseph-form covariance update, which keeps P symmetric
// positive definite in floating point where the short form (I - KH) P drifts.
#pragma once

#include <Eigen/Dense>

#include "pole_quad/estimation/measurement_outcome.h"

namespace pole_quad {
namespace estimation {

template <int N, int M>
struct UpdateResult {
  Outcome outcome = Outcome::kAccepted;
  double nis = 0.0;  // normalised innovation squared, y^T S^-1 y
};

// x, P: state and covariance, updated in place when accepted.
// innovation: z - h(x); H: dh/dx; R: measurement covariance; gate: chi-square threshold
// (<= 0 disables gating).
// keep (optional): a 0/1 mask of the states the update may move; a 0 clears that state's gain
// row (the state held, its variance kept), and the Joseph form stays exact for such a gain,
// which is not the optimal one. PX4's EKF2 pauses its bias states the same way while they are
// unobservable, rather than letting an update move a state nothing distinguishes from another.
template <int N, int M>
UpdateResult<N, M> kalmanUpdate(Eigen::Matrix<double, N, 1>* x, Eigen::Matrix<double, N, N>* P,
                                const Eigen::Matrix<double, M, 1>& innovation,
                                const Eigen::Matrix<double, M, N>& H,
                                const Eigen::Matrix<double, M, M>& R, double gate,
                                const Eigen::Matrix<double, N, 1>* keep = nullptr) {
  UpdateResult<N, M> result;
  if (!innovation.allFinite() || !H.allFinite() || !R.allFinite()) {
    result.outcome = Outcome::kNonFinite;
    return result;
  }
  // lazyProduct(): coefficient-based products. A plain product of fixed-size matrices whose
  // rows + cols + depth reach 20 (here P H^T and K H at N = 9, the Joseph form's N x N ones) goes
  // to Eigen's blocked GEMM kernel, whose packing costs more than the arithmetic at these sizes.
  // None of these products writes into one of its operands.
  const Eigen::Matrix<double, N, M> PHt = P->lazyProduct(H.transpose());
  const Eigen::Matrix<double, M, M> S = H.lazyProduct(PHt) + R;
  const Eigen::LLT<Eigen::Matrix<double, M, M>> llt(S);
  if (llt.info() != Eigen::Success) {
    result.outcome = Outcome::kNonFinite;
    return result;
  }
  result.nis = innovation.dot(llt.solve(innovation));
  if (gate > 0.0 && !(result.nis <= gate)) {
    result.outcome = Outcome::kGated;
    return result;
  }
  Eigen::Matrix<double, N, M> K = llt.solve(PHt.transpose()).transpose();
  if (keep != nullptr) K = keep->asDiagonal() * K;
  *x += K * innovation;
  const Eigen::Matrix<double, N, N> IKH =
      Eigen::Matrix<double, N, N>::Identity() - K.lazyProduct(H);
  const Eigen::Matrix<double, N, N> IKHP = IKH.lazyProduct(*P);
  const Eigen::Matrix<double, N, M> KR = K.lazyProduct(R);
  const Eigen::Matrix<double, N, N> joseph =
      IKHP.lazyProduct(IKH.transpose()) + KR.lazyProduct(K.transpose());
  // Symmetrised from a copy: in place, each upper coefficient would read the lower one already
  // averaged, leaving a quarter of the asymmetry.
  *P = 0.5 * (joseph + joseph.transpose());
  return result;
}

}  // namespace estimation
}  // namespace pole_quad
