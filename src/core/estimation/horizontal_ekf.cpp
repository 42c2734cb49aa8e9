#include "pole_quad/estimation/horizontal_ekf.h"

#include <cmath>

#include "pole_quad/estimation/chi_square.h"
#include "pole_quad/estimation/kalman_update.h"
#include "pole_quad/estimation/time_policy.h"
#include "pole_quad/geometry/pole_projection.h"
#include "pole_quad/geometry/rotations.h"

namespace pole_quad {
namespace estimation {

namespace {

double wrapHalfPi(double a) {
  // alpha lives in (-pi/2, pi/2): a line and its reverse are the same line.
  while (a > M_PI / 2) a -= M_PI;
  while (a <= -M_PI / 2) a += M_PI;
  return a;
}

}  // namespace

const std::vector<std::string>& HorizontalEkf::stateNames() {
  static const std::vector<std::string> names = {
      "x_m", "y_m", "vx_mps", "vy_mps", "roll_rad", "pitch_rad", "b_roll_rad", "b_pitch_rad"};
  return names;
}

HorizontalEkf::HorizontalEkf(const HorizontalEkfParams& params) { setParams(params); }

void HorizontalEkf::setParams(const HorizontalEkfParams& params) {
  params_ = params;
  imu_gate_.setParams(params.imu_gate);
  updateGates();
}

void HorizontalEkf::updateGates() { gate2_ = chiSquareQuantile(params_.gate_probability, 2); }

void HorizontalEkf::initialize(double t, const State& x, const Covariance& P) {
  time_ = t;
  x_ = x;
  P_ = 0.5 * (P + P.transpose());
  last_input_.setZero();
  gating_ = false;
  attitude_gating_ = false;
  last_attitude_sample_s_ = -1e300;
  last_lines_accepted_s_ = t;
  last_transition_.setIdentity();
  initialized_ = true;
}

void HorizontalEkf::initializePhysical(double t, const PhysicalState& x,
                                       const PhysicalCovariance& P) {
  State x8 = State::Zero();
  x8.head<kPhysicalStateSize>() = x;
  Covariance P8 = Covariance::Zero();
  P8.topLeftCorner<kPhysicalStateSize, kPhysicalStateSize>() = P;
  initialize(t, x8, P8);
  resetBias(false);
}

void HorizontalEkf::resetBias(bool correlate_with_attitude) {
  const double sb2 = params_.fc_attitude_bias_sigma_rad * params_.fc_attitude_bias_sigma_rad;
  for (int axis = 0; axis < 2; ++axis) {
    const int a = kRoll + axis, b = kBiasRoll + axis;
    x_[b] = 0.0;
    P_.row(b).setZero();
    P_.col(b).setZero();
    P_(b, b) = sb2;
    if (correlate_with_attitude) {
      // The angle was set to the FC's, m = angle + b + v: its error is b + v, so it carries b's
      // variance on top of the white part and is anti-correlated with b's error.
      P_(a, a) += sb2;
      P_(a, b) = P_(b, a) = -sb2;
    }
  }
}

void HorizontalEkf::reset() {
  initialized_ = false;
  gating_ = false;
  attitude_gating_ = false;
  last_input_.setZero();
}

bool HorizontalEkf::initializeFromLines(const LineMeasurement& z, const ImuSample& imu) {
  if (!z.valid[0] || !z.valid[1] || !imu.finite() || !std::isfinite(z.stamp_s)) return false;
  const geometry::CameraIntrinsics& cam = params_.camera;
  const double r = 0.5 * params_.pole.diameter_m;
  const double width_px = z.lines[1].beta - z.lines[0].beta;
  if (!(width_px > 0.5) || !(r > 0.0)) return false;
  const double roll = imu.attitude_rad[0], pitch = imu.attitude_rad[1], yaw = imu.attitude_rad[2];

  // Pinhole guess: range from the pole's apparent width, bearing from its centre column.
  const double half_angle = std::atan(0.5 * width_px / cam.fx);
  const double range = r / std::sin(half_angle);
  const double bearing =
      yaw + std::atan((0.5 * (z.lines[0].beta + z.lines[1].beta) - cam.u0) / cam.fx);
  Eigen::Vector2d p(-range * std::cos(bearing), -range * std::sin(bearing));

  // Gauss-Newton on the four line parameters for (x, y), attitude held at the IMU's.
  Eigen::Vector4d meas(z.lines[0].alpha, z.lines[0].beta, z.lines[1].alpha, z.lines[1].beta);
  const Eigen::Vector4d w(1.0 / params_.line_alpha_sigma_rad, 1.0 / params_.line_beta_sigma_px,
                          1.0 / params_.line_alpha_sigma_rad, 1.0 / params_.line_beta_sigma_px);
  for (int it = 0; it < 10; ++it) {
    geometry::PoleView view;
    if (!geometry::projectPoleEdges(cam, params_.pole, p.x(), p.y(), roll, pitch, yaw, &view)) {
      return false;
    }
    Eigen::Vector4d res = meas - Eigen::Vector4d(view.lines[0].alpha, view.lines[0].beta,
                                                 view.lines[1].alpha, view.lines[1].beta);
    res[0] = wrapHalfPi(res[0]);
    res[2] = wrapHalfPi(res[2]);
    const Eigen::Matrix<double, 4, 2> J = w.asDiagonal() * view.jacobian.leftCols<2>();
    const Eigen::Vector2d step =
        (J.transpose() * J).ldlt().solve(J.transpose() * w.cwiseProduct(res));
    if (!step.allFinite()) return false;
    p += step;
    if (step.norm() < 1e-7) break;
  }
  if (!p.allFinite() || p.norm() <= r) return false;

  State x0;
  x0 << p.x(), p.y(), 0.0, 0.0, roll, pitch, 0.0, 0.0;
  Covariance P0 = Covariance::Zero();
  const double sp = params_.initial_position_sigma_m, sv = params_.initial_velocity_sigma_mps,
               sa = params_.initial_attitude_sigma_rad;
  P0.diagonal() << sp * sp, sp * sp, sv * sv, sv * sv, sa * sa, sa * sa, 0.0, 0.0;
  initialize(z.stamp_s, x0, P0);
  resetBias(true);
  // The sample's attitude is in the state now: fusing it again would count it twice.
  last_attitude_sample_s_ = imu.stamp_s;
  return true;
}

HorizontalEkf::Input HorizontalEkf::input(const ImuSample& imu,
                                          Eigen::Matrix<double, 4, 6>* db_dx) const {
  const double roll = x_[kRoll], pitch = x_[kPitch], yaw = imu.attitude_rad[2];
  const Eigen::Matrix3d rx = geometry::rotX(roll), ry = geometry::rotY(pitch),
                        rz = geometry::rotZ(yaw);
  const Eigen::Vector3d rz_f = rz * imu.specific_force_mps2;
  // Eq. 12: a_W = WRB f_B + g e_z.
  const Eigen::Vector3d a = rx * ry * rz_f + Eigen::Vector3d(0, 0, params_.gravity_mps2);
  const Eigen::Vector3d da_droll = geometry::rotXDerivative(roll) * ry * rz_f;
  const Eigen::Vector3d da_dpitch = rx * geometry::rotYDerivative(pitch) * rz_f;
  // Eq. 4, first two rows, and their derivatives.
  const Eigen::Vector3d& w = imu.body_rates_radps;
  const double sr = std::sin(roll), cr = std::cos(roll), tp = std::tan(pitch), cp = std::cos(pitch);
  const double roll_rate = w[0] + sr * tp * w[1] + cr * tp * w[2];
  const double pitch_rate = cr * w[1] - sr * w[2];
  db_dx->setZero();
  db_dx->block<2, 1>(0, kRoll) = da_droll.head<2>();
  db_dx->block<2, 1>(0, kPitch) = da_dpitch.head<2>();
  (*db_dx)(2, kRoll) = cr * tp * w[1] - sr * tp * w[2];
  (*db_dx)(2, kPitch) = (sr * w[1] + cr * w[2]) / (cp * cp);
  (*db_dx)(3, kRoll) = -sr * w[1] - cr * w[2];
  return Input(a.x(), a.y(), roll_rate, pitch_rate);
}

Outcome HorizontalEkf::predict(double t, const ImuSample& imu) {
  if (!initialized_) {
    predict_counters_.add(Outcome::kNotInitialized);
    return Outcome::kNotInitialized;
  }
  last_imu_outcome_ = imu_gate_.check(imu);
  if (!imu.finite()) {
    predict_counters_.add(Outcome::kNonFinite);
    return Outcome::kNonFinite;
  }
  const ImuSample* use = &imu;
  if (last_imu_outcome_ != Outcome::kAccepted) {
    // Refused (counted by the gate): coast on the last accepted sample.
    if (!imu_gate_.hasAccepted()) {
      return propagate(t, last_input_, Eigen::Matrix<double, 4, 6>::Zero());
    }
    use = &imu_gate_.lastAccepted();
  }
  Eigen::Matrix<double, 4, 6> db_dx;
  const Input b = input(*use, &db_dx);
  return propagate(t, b, db_dx);
}

Outcome HorizontalEkf::predict(double t, const Input& b) {
  if (!initialized_) {
    predict_counters_.add(Outcome::kNotInitialized);
    return Outcome::kNotInitialized;
  }
  return propagate(t, b, Eigen::Matrix<double, 4, 6>::Zero());
}

Outcome HorizontalEkf::propagate(double t, const Input& b,
                                 const Eigen::Matrix<double, 4, 6>& db_dx) {
  const double dt = t - time_;
  const Outcome o =
      classifyTimeStep(initialized_, std::isfinite(t) && b.allFinite() && db_dx.allFinite(), dt,
                       params_.max_predict_dt_s);
  predict_counters_.add(o);
  if (o != Outcome::kAccepted) return o;
  last_input_ = b;
  if (dt <= kSameTimeS) return o;

  // Eq. 11: A and B.
  const double dt2 = 0.5 * dt * dt;
  Eigen::Matrix<double, kStateSize, 4> B = Eigen::Matrix<double, kStateSize, 4>::Zero();
  B(kX, 0) = dt2;
  B(kY, 1) = dt2;
  B(kVx, 0) = dt;
  B(kVy, 1) = dt;
  B(kRoll, 2) = dt;
  B(kPitch, 3) = dt;
  Covariance F = Covariance::Identity();
  F(kX, kVx) = dt;
  F(kY, kVy) = dt;
  // b: first-order Gauss-Markov, b' = phi b + w_b, stationary sigma_b.
  const double sb = params_.fc_attitude_bias_sigma_rad;
  const double phi = std::exp(-dt / params_.fc_attitude_bias_tau_s);
  const double qb = sb * sb * (1.0 - phi * phi);
  F(kBiasRoll, kBiasRoll) = F(kBiasPitch, kBiasPitch) = phi;
  // Rates that are differences of the FC's angles carry b's change: the true angle moves by the
  // FC's change minus b's, -(phi - 1) b - w_b, so it shares w_b with b (correlated noise).
  const bool coupled = params_.euler_rates_from_fc_angles;
  if (coupled) F(kRoll, kBiasRoll) = F(kPitch, kBiasPitch) = 1.0 - phi;
  x_ = F * x_ + B * b;  // eq. 10
  Eigen::Matrix<double, 4, kStateSize> db_dx8 = Eigen::Matrix<double, 4, kStateSize>::Zero();
  db_dx8.leftCols<6>() = db_dx;
  F += B.lazyProduct(db_dx8);  // lazyProduct(): see kalman_update.h
  last_transition_ = F;

  // Eq. 13 from densities: white acceleration (integrated twice) and Euler-rate noise.
  const double qa = params_.accel_noise_density * params_.accel_noise_density;
  const double qr = params_.euler_rate_noise_density * params_.euler_rate_noise_density;
  Covariance Q = Covariance::Zero();
  for (int axis = 0; axis < 2; ++axis) {
    Q(kX + axis, kX + axis) = qa * dt * dt * dt / 3.0;
    Q(kX + axis, kVx + axis) = Q(kVx + axis, kX + axis) = qa * dt * dt / 2.0;
    Q(kVx + axis, kVx + axis) = qa * dt;
  }
  Q(kRoll, kRoll) = Q(kPitch, kPitch) = qr * dt;
  const double pw = params_.position_random_walk, vw = params_.velocity_random_walk,
               aw = params_.attitude_random_walk;
  Q.diagonal() +=
      dt * (State() << pw * pw, pw * pw, vw * vw, vw * vw, aw * aw, aw * aw, 0.0, 0.0).finished();
  for (int axis = 0; axis < 2; ++axis) {
    const int a = kRoll + axis, bi = kBiasRoll + axis;
    Q(bi, bi) += qb;
    if (coupled) {
      Q(a, a) += qb;
      Q(a, bi) -= qb;
      Q(bi, a) -= qb;
    }
  }
  const Covariance FP = F.lazyProduct(P_);
  const Covariance propagated = FP.lazyProduct(F.transpose()) + Q;
  P_ = 0.5 * (propagated + propagated.transpose());  // from a copy: see kalman_update.h
  time_ = t;
  return o;
}

Outcome HorizontalEkf::bringTo(double t) {
  if (!initialized_) return Outcome::kNotInitialized;
  if (!std::isfinite(t)) return Outcome::kNonFinite;
  if (t < time_ - kSameTimeS) return Outcome::kStale;
  if (t > time_ + kSameTimeS) return propagate(t, last_input_, Eigen::Matrix<double, 4, 6>::Zero());
  return Outcome::kAccepted;
}

std::array<Outcome, 2> HorizontalEkf::updateLines(const LineMeasurement& z, double yaw_rad) {
  std::array<Outcome, 2> out = {Outcome::kAccepted, Outcome::kAccepted};
  Outcome pre = bringTo(z.stamp_s);
  if (pre == Outcome::kAccepted && !std::isfinite(yaw_rad)) pre = Outcome::kNonFinite;
  // The heading is not estimated (eq. 16). Its error moves BOTH edges of a frame the same way;
  // with yaw_error_shared_by_edges it enters as a nuisance state d_yaw ~ N(0, yaw_sigma^2)
  // shared by the frame's two edge updates and dropped afterwards (marginalised: the next
  // frame's error is independent). Each edge keeps its own 2-D update and gate; when both pass,
  // this equals one 4-D update whose noise correlates the two betas. Otherwise (the default)
  // fx * yaw_sigma is added to each beta independently, which also blurs the edges' separation,
  // the range x (estimation_params.h says why that is still the default).
  using AugState = Eigen::Matrix<double, kStateSize + 1, 1>;
  using AugCov = Eigen::Matrix<double, kStateSize + 1, kStateSize + 1>;
  constexpr int kYaw = kStateSize;
  AugState xa = AugState::Zero();
  AugCov Pa = AugCov::Zero();
  xa.head<kStateSize>() = x_;
  Pa.topLeftCorner<kStateSize, kStateSize>() = P_;
  const bool shared = params_.yaw_error_shared_by_edges;
  const double yaw_px = params_.camera.fx * params_.yaw_sigma_rad;
  Pa(kYaw, kYaw) = shared ? params_.yaw_sigma_rad * params_.yaw_sigma_rad : 0.0;
  bool changed = false;
  for (int i = 0; i < 2; ++i) {
    if (!z.valid[i]) {
      out[i] = Outcome::kNotInitialized;  // nothing offered for this edge: not counted
      continue;
    }
    if (pre != Outcome::kAccepted) {
      out[i] = pre;
      line_counters_.add(pre);
      continue;
    }
    const geometry::ImageLine& l = z.lines[i];
    Eigen::Matrix2d R;
    if (params_.use_tracker_covariance) {
      const double fa = params_.line_sigma_floor_fraction * params_.line_alpha_sigma_rad;
      const double fb = params_.line_sigma_floor_fraction * params_.line_beta_sigma_px;
      R = z.covariance[i];
      R(0, 0) += fa * fa;
      R(1, 1) += fb * fb;
    } else {
      R = Eigen::Vector2d(params_.line_alpha_sigma_rad * params_.line_alpha_sigma_rad,
                          params_.line_beta_sigma_px * params_.line_beta_sigma_px)
              .asDiagonal();
    }
    if (!shared) R(1, 1) += yaw_px * yaw_px;
    if (!std::isfinite(l.alpha) || !std::isfinite(l.beta) || !R.allFinite() ||
        !std::isfinite(Pa(kYaw, kYaw))) {
      out[i] = Outcome::kNonFinite;
      line_counters_.add(out[i]);
      continue;
    }
    // Re-linearise for each edge: the second sees the first's correction.
    const double yaw = yaw_rad + xa[kYaw];
    geometry::PoleView view, ahead, behind;
    // d(alpha, beta)/d yaw by central difference: yaw is an input of projectPoleEdges, not
    // one of the variables its analytic Jacobian is for. 1e-5 rad moves beta by ~3e-3 px.
    constexpr double kDyaw = 1e-5;
    if (!geometry::projectPoleEdges(params_.camera, params_.pole, xa[kX], xa[kY], xa[kRoll],
                                    xa[kPitch], yaw, &view) ||
        (shared && (!geometry::projectPoleEdges(params_.camera, params_.pole, xa[kX], xa[kY],
                                                xa[kRoll], xa[kPitch], yaw + kDyaw, &ahead) ||
                    !geometry::projectPoleEdges(params_.camera, params_.pole, xa[kX], xa[kY],
                                                xa[kRoll], xa[kPitch], yaw - kDyaw, &behind)))) {
      out[i] = Outcome::kNoView;
      line_counters_.add(out[i]);
      continue;
    }
    const Eigen::Vector2d innovation(wrapHalfPi(l.alpha - view.lines[i].alpha),
                                     l.beta - view.lines[i].beta);
    Eigen::Matrix<double, 2, kStateSize + 1> H = Eigen::Matrix<double, 2, kStateSize + 1>::Zero();
    H.col(kX) = view.jacobian.block<2, 1>(2 * i, 0);
    H.col(kY) = view.jacobian.block<2, 1>(2 * i, 1);
    H.col(kRoll) = view.jacobian.block<2, 1>(2 * i, 2);
    H.col(kPitch) = view.jacobian.block<2, 1>(2 * i, 3);
    if (shared) {
      H(0, kYaw) = wrapHalfPi(ahead.lines[i].alpha - behind.lines[i].alpha) / (2.0 * kDyaw);
      H(1, kYaw) = (ahead.lines[i].beta - behind.lines[i].beta) / (2.0 * kDyaw);
    }
    const auto r = kalmanUpdate<kStateSize + 1, 2>(&xa, &Pa, innovation, H, R, gate2_);
    out[i] = r.outcome;
    if (r.outcome == Outcome::kAccepted) {
      last_line_nis_[i] = r.nis;
      changed = true;
    }
    line_counters_.add(out[i]);
  }
  if (changed) {
    x_ = xa.head<kStateSize>();
    P_ = Pa.topLeftCorner<kStateSize, kStateSize>();
    last_lines_accepted_s_ = time_;
  }
  return out;
}

Outcome HorizontalEkf::updateAttitude(double t, double roll, double pitch) {
  Outcome o = bringTo(t);
  if (o == Outcome::kAccepted && (!std::isfinite(roll) || !std::isfinite(pitch))) {
    o = Outcome::kNonFinite;
  }
  if (o == Outcome::kAccepted) {
    // Eq. 20 (the printed H_IMU has its ones one column early; roll and pitch are the
    // fifth and sixth states of eq. 10).
    // The FC's angle is the true one plus its error b (the attitude-offset states of
    // ethzasl_msf's pose sensor enter its measurement the same way, additively in the
    // measurement model with a flag that stops them being corrected).
    Eigen::Matrix<double, 2, kStateSize> H = Eigen::Matrix<double, 2, kStateSize>::Zero();
    H(0, kRoll) = H(0, kBiasRoll) = 1.0;
    H(1, kPitch) = H(1, kBiasPitch) = 1.0;
    const double s2 = params_.imu_attitude_sigma_rad * params_.imu_attitude_sigma_rad;
    const Eigen::Matrix2d R = Eigen::Vector2d(s2, s2).asDiagonal();
    const Eigen::Vector2d innovation(roll - x_[kRoll] - x_[kBiasRoll],
                                     pitch - x_[kPitch] - x_[kBiasPitch]);
    const bool hold = params_.bias_learning_without_lines_s > 0.0 &&
                      time_ - last_lines_accepted_s_ > params_.bias_learning_without_lines_s;
    State keep = State::Ones();
    if (hold) keep[kBiasRoll] = keep[kBiasPitch] = 0.0;
    o = kalmanUpdate<kStateSize, 2>(&x_, &P_, innovation, H, R, gate2_, &keep).outcome;
    if (hold && o == Outcome::kAccepted) ++bias_held_updates_;
  }
  attitude_counters_.add(o);
  return o;
}

HorizontalEkf::CycleResult HorizontalEkf::step(double t, const ImuSample& imu,
                                               const LineMeasurement* lines,
                                               bool fuse_imu_attitude) {
  CycleResult r;
  r.predict = predict(t, imu);
  r.imu = initialized_ ? last_imu_outcome_ : imu_gate_.check(imu);
  const bool imu_ok = r.imu == Outcome::kAccepted;
  // A refused sample's yaw and attitude are not used either.
  const ImuSample& good = imu_ok || !imu_gate_.hasAccepted() ? imu : imu_gate_.lastAccepted();
  if (lines != nullptr) {
    r.lines = updateLines(*lines, good.attitude_rad[2]);
    bool offered = false, all_gated = true, any_accepted = false;
    for (int i = 0; i < 2; ++i) {
      if (!lines->valid[i]) continue;
      offered = true;
      all_gated &= r.lines[i] == Outcome::kGated || r.lines[i] == Outcome::kNoView;
      any_accepted |= r.lines[i] == Outcome::kAccepted;
    }
    if (offered && all_gated) {
      if (!gating_) {
        gating_ = true;
        gated_since_s_ = t;
      } else if (params_.reinit_after_gated_s > 0.0 &&
                 t - gated_since_s_ >= params_.reinit_after_gated_s && good.finite() &&
                 initializeFromLines(*lines, good)) {
        // The state no longer predicts what the tracker keeps seeing: trust the lines (the only
        // absolute reference) rather than coast until vision is declared lost.
        ++reinitializations_;
        r.reinitialized = true;
      }
    } else if (any_accepted) {
      gating_ = false;
    }
  }
  // NaN stamps compare false: such a sample is offered, and refused as non-finite.
  const bool repeated = imu.stamp_s <= last_attitude_sample_s_;
  if (fuse_imu_attitude && repeated) {
    r.attitude_already_fused = true;
    ++attitude_repeats_;
  } else if (fuse_imu_attitude) {
    // Offered once, whatever the outcome: a refused sample is counted once too. (A restart
    // from these lines has marked the sample it took its attitude from.)
    if (std::isfinite(imu.stamp_s)) last_attitude_sample_s_ = imu.stamp_s;
    if (imu_ok || !imu.finite()) {
      r.attitude = updateAttitude(t, imu.attitude_rad[0], imu.attitude_rad[1]);
      if (r.attitude == Outcome::kGated) {
        if (!attitude_gating_) {
          attitude_gating_ = true;
          attitude_gated_since_s_ = t;
        } else if (params_.reanchor_attitude_after_gated_s > 0.0 &&
                   t - attitude_gated_since_s_ >= params_.reanchor_attitude_after_gated_s) {
          // The state's attitude left the IMU's (a bad input got in): the gate would keep the
          // one attitude reference out for good and the wrong tilt would drive the velocity.
          const double sa = params_.initial_attitude_sigma_rad;
          x_[kRoll] = imu.attitude_rad[0];
          x_[kPitch] = imu.attitude_rad[1];
          P_.row(kRoll).setZero();
          P_.col(kRoll).setZero();
          P_.row(kPitch).setZero();
          P_.col(kPitch).setZero();
          P_(kRoll, kRoll) = P_(kPitch, kPitch) = sa * sa;
          resetBias(true);
          ++attitude_reanchors_;
          r.attitude_reanchored = true;
          attitude_gating_ = false;
        }
      } else if (r.attitude == Outcome::kAccepted) {
        attitude_gating_ = false;
      }
    } else {
      r.attitude = r.imu;
      attitude_counters_.add(r.attitude);
    }
  }
  return r;
}

}  // namespace estimation
}  // namespace pole_quad
