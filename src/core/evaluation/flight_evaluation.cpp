#include "pole_quad/evaluation/flight_evaluation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "pole_quad/estimation/chi_square.h"

namespace pole_quad {
namespace evaluation {

namespace {

std::string fmt(const char* f, double a, double b = 0.0, double c = 0.0) {
  char buf[256];
  std::snprintf(buf, sizeof(buf), f, a, b, c);
  return buf;
}

template <typename S>
std::vector<double> stampsOf(const std::vector<S>& v) {
  std::vector<double> t;
  t.reserve(v.size());
  for (const auto& s : v) t.push_back(s.t);
  return t;
}

// Truth interpolated at q (seconds, absolute); false across gaps or outside.
bool truthAt(const std::vector<TruthSample>& truth, const std::vector<double>& stamps, double q,
             double max_span, TruthSample* out) {
  std::size_t i = 0;
  double w = 0.0;
  if (!bracket(stamps, q, max_span, &i, &w)) return false;
  const TruthSample& a = truth[i];
  const TruthSample& b = truth[i + 1];
  out->t = q;
  out->position_m = (1 - w) * a.position_m + w * b.position_m;
  out->velocity_mps = (1 - w) * a.velocity_mps + w * b.velocity_mps;
  out->velocity_valid = a.velocity_valid && b.velocity_valid;
  out->roll_rad = (1 - w) * a.roll_rad + w * b.roll_rad;
  out->pitch_rad = (1 - w) * a.pitch_rad + w * b.pitch_rad;
  return true;
}

bool altitudeAt(const std::vector<AltitudeSample>& alt, const std::vector<double>& stamps, double q,
                double max_span, AltitudeSample* out) {
  std::size_t i = 0;
  double w = 0.0;
  if (!bracket(stamps, q, max_span, &i, &w)) return false;
  out->t = q;
  out->x = (1 - w) * alt[i].x + w * alt[i + 1].x;
  out->P = (1 - w) * alt[i].P + w * alt[i + 1].P;
  return true;
}

// truth_var: the truth's own noise variance per state, added to the filter's in the
// consistency figures (Vicon's; zero for the exact truth).
struct Accumulator {
  StateVector sq = StateVector::Zero(), sum = StateVector::Zero(), in3 = StateVector::Zero();
  StateVector nees = StateVector::Zero();
  Eigen::Matrix<int, 8, 1> n = Eigen::Matrix<int, 8, 1>::Zero();
  StateVector truth_var = StateVector::Zero();
  void add(const TraceSample& s, int first, int count) {
    for (int i = first; i < first + count; ++i) {
      const double e = s.estimate[i] - s.truth[i];
      if (!std::isfinite(e)) continue;
      const double var = s.sigma[i] * s.sigma[i] + truth_var[i];
      sq[i] += e * e;
      sum[i] += e;
      if (e * e <= 9.0 * var) in3[i] += 1.0;
      nees[i] += var > 0.0 ? e * e / var : std::numeric_limits<double>::infinity();
      ++n[i];
    }
  }
};

void shiftGaps(std::vector<Gap>* gaps, double t0, double a, double b) {
  std::vector<Gap> kept;
  for (Gap g : *gaps) {
    if (g.end_s < a || g.start_s > b) continue;
    g.start_s -= t0;
    g.end_s -= t0;
    kept.push_back(g);
  }
  *gaps = kept;
}

}  // namespace

const std::array<const char*, 8>& tableStateNames() {
  static const std::array<const char*, 8> n = {"x_m",    "y_m",    "z_m",      "vx_mps",
                                               "vy_mps", "vz_mps", "roll_rad", "pitch_rad"};
  return n;
}

const std::array<const char*, 6>& controlStateNames() {
  static const std::array<const char*, 6> n = {"x_m", "y_m", "z_m", "vx_mps", "vy_mps", "vz_mps"};
  return n;
}

FlightEvaluation evaluateFlight(const FlightLog& log, const EvaluationParams& p) {
  FlightEvaluation ev;
  ev.name = log.name;
  ev.problems = log.notes;
  const double t0 = log.start_time_s;
  const double a = t0 + std::max(0.0, p.interval_start_s);
  const double b = p.interval_end_s < 0.0 ? log.end_time_s : t0 + p.interval_end_s;
  ev.interval_start_s = a - t0;
  ev.interval_end_s = b - t0;
  if (!(b > a)) ev.problems.push_back(fmt("empty interval [%.2f, %.2f] s", a - t0, b - t0));
  auto inside = [&](double t) { return t >= a && t <= b; };

  if (log.horizontal.empty())
    ev.problems.push_back("no estimation/horizontal: x, y, vx, vy, roll, pitch not evaluated");
  if (log.altitude.empty()) ev.problems.push_back("no estimation/altitude: z, vz not evaluated");
  if (log.tracks.empty()) ev.problems.push_back("no pole/lines: tracker status not evaluated");

  // Non-finite filter outputs are refused (counted, named), never averaged.
  std::vector<HorizontalSample> horizontal;
  std::vector<AltitudeSample> altitude;
  for (const HorizontalSample& h : log.horizontal) {
    if (std::isfinite(h.t) && h.x.allFinite() && h.P.allFinite()) horizontal.push_back(h);
  }
  for (const AltitudeSample& al : log.altitude) {
    if (std::isfinite(al.t) && al.x.allFinite() && al.P.allFinite()) altitude.push_back(al);
  }
  // Stamps may arrive out of order (transport); the tables are in stamp order.
  auto byStamp = [](const auto& x, const auto& y) { return x.t < y.t; };
  std::stable_sort(horizontal.begin(), horizontal.end(), byStamp);
  std::stable_sort(altitude.begin(), altitude.end(), byStamp);
  std::vector<PoseSample> vicon;
  for (const PoseSample& v : log.vicon) {
    if (std::isfinite(v.t) && v.position_m.allFinite() && v.orientation.coeffs().allFinite() &&
        v.orientation.norm() > 1e-6) {
      vicon.push_back(v);
      vicon.back().orientation.normalize();
    }
  }
  std::stable_sort(vicon.begin(), vicon.end(), byStamp);
  if (vicon.size() != log.vicon.size())
    ev.problems.push_back(fmt("Vicon: %.0f messages with non-finite or zero-norm poses ignored",
                              double(log.vicon.size() - vicon.size())));
  if (horizontal.size() != log.horizontal.size())
    ev.problems.push_back(fmt("estimation/horizontal: %.0f messages with non-finite values ignored",
                              double(log.horizontal.size() - horizontal.size())));
  if (altitude.size() != log.altitude.size())
    ev.problems.push_back(fmt("estimation/altitude: %.0f messages with non-finite values ignored",
                              double(log.altitude.size() - altitude.size())));

  const std::vector<double> h_t = stampsOf(horizontal), a_t = stampsOf(altitude);
  const double h_span = gapThreshold(h_t, p.gap_factor, p.gap_min_s);
  const double a_span = gapThreshold(a_t, p.gap_factor, p.gap_min_s);
  ev.horizontal_gaps = findGaps(h_t, h_span);
  ev.altitude_gaps = findGaps(a_t, a_span);
  shiftGaps(&ev.horizontal_gaps, t0, a, b);
  shiftGaps(&ev.altitude_gaps, t0, a, b);
  for (const Gap& g : ev.horizontal_gaps)
    ev.problems.push_back(
        fmt("estimation/horizontal: gap of %.2f s at t = %.2f s", g.length(), g.start_s));
  for (const Gap& g : ev.altitude_gaps)
    ev.problems.push_back(
        fmt("estimation/altitude: gap of %.2f s at t = %.2f s", g.length(), g.start_s));

  // Estimated poses in the interval, for the alignment.
  std::vector<EstimatePose> poses;
  for (const HorizontalSample& h : horizontal) {
    if (!inside(h.t)) continue;
    EstimatePose e;
    e.t = h.t;
    AltitudeSample z;
    const bool have_z = altitudeAt(altitude, a_t, h.t, a_span, &z);
    if (!have_z && !altitude.empty()) continue;
    e.position_m << h.x[0], h.x[1], have_z ? z.x[0] : 0.0;
    e.roll_rad = h.x[4];
    e.pitch_rad = h.x[5];
    poses.push_back(e);
  }

  // The truth: Vicon aligned in time and space, or the simulator's exact truth.
  std::vector<TruthSample> truth;
  const bool have_vicon = vicon.size() >= 2, have_gt = log.ground_truth.size() >= 2;
  bool use_vicon = false, use_gt = false;
  switch (p.truth) {
    case TruthSource::kAuto:
      use_gt = have_gt;
      use_vicon = !have_gt && have_vicon;
      break;
    case TruthSource::kVicon:
      use_vicon = have_vicon;
      break;
    case TruthSource::kGroundTruth:
      use_gt = have_gt;
      break;
  }
  if (p.truth == TruthSource::kVicon && !have_vicon) {
    ev.problems.push_back(
        "no Vicon ground truth: Table I, the consistency figures and the alignment are not "
        "evaluated");
  } else if (p.truth == TruthSource::kAuto && !have_vicon && !have_gt) {
    ev.problems.push_back(
        "no Vicon ground truth: Table I, the consistency figures and the alignment are not "
        "evaluated");
  }
  if (p.truth == TruthSource::kGroundTruth && !have_gt) {
    ev.problems.push_back("no simulator ground truth (sim/ground_truth) in the log");
  }
  if (use_vicon) {
    std::vector<double> v_t = stampsOf(vicon);
    ev.vicon_gaps = findGaps(v_t, gapThreshold(v_t, p.gap_factor, p.gap_min_s));
    ev.alignment = alignVicon(poses, vicon, p);
    if (!ev.alignment.ok) {
      ev.problems.push_back("Vicon alignment failed: " + ev.alignment.message);
    } else {
      if (!ev.alignment.message.empty()) ev.problems.push_back(ev.alignment.message);
      truth = viconTruth(vicon, ev.alignment, p);
      ev.truth_source = "vicon";
      for (Gap& g : ev.vicon_gaps) {
        g.start_s -= ev.alignment.time_offset_s;
        g.end_s -= ev.alignment.time_offset_s;
      }
    }
    shiftGaps(&ev.vicon_gaps, t0, a, b);
    for (const Gap& g : ev.vicon_gaps)
      ev.problems.push_back(
          fmt("Vicon: gap of %.2f s at t = %.2f s (estimates inside it are not evaluated)",
              g.length(), g.start_s));
  } else if (use_gt) {
    truth = log.ground_truth;
    ev.truth_source = "ground_truth";
  }
  // Vicon's noise: positions and attitude as given; the velocity is the least-squares slope
  // over +-k samples of spacing dt, whose noise is sigma_p / sqrt(sum of (t_j - t_mean)^2).
  if (ev.truth_source == "vicon") {
    const double dt = medianSpacing(stampsOf(vicon));
    const int k =
        dt > 0.0 ? std::max(1, static_cast<int>(std::lround(p.velocity_half_window_s / dt))) : 1;
    const double stt = dt * dt * k * (k + 1.0) * (2.0 * k + 1.0) / 3.0;
    const double sp = p.vicon_position_sigma_m, sa = p.vicon_attitude_sigma_rad;
    const double sv = stt > 0.0 ? sp / std::sqrt(stt) : 0.0;
    ev.truth_sigma << sp, sp, sp, sv, sv, sv, sa, sa;
  } else {
    ev.truth_sigma.setZero();
  }
  const std::vector<double> tr_t = stampsOf(truth);
  const double tr_span = gapThreshold(tr_t, p.gap_factor, p.gap_min_s);

  // Set-points (sample and hold), velocity set-points, modes.
  auto latestBefore = [](const auto& v, double t) -> const auto* {
    const typename std::decay_t<decltype(v)>::value_type* last = nullptr;
    for (const auto& s : v) {
      if (s.t > t) break;
      last = &s;
    }
    return last;
  };

  // Horizontal filter: x, y, vx, vy, roll, pitch at its own stamps.
  Accumulator acc;
  acc.truth_var = ev.truth_sigma.cwiseAbs2();
  const double q_h = estimation::chiSquareQuantile(p.nees_probability, 6);
  const double q_a = estimation::chiSquareQuantile(p.nees_probability, 2);
  double nees_h = 0.0, nees_a = 0.0, band_h = 0.0, band_a = 0.0;
  Eigen::Matrix<double, 6, 1> ctrl_sq = Eigen::Matrix<double, 6, 1>::Zero();
  const bool have_modes = !log.modes.empty();
  const bool have_vsp = !log.velocity_setpoints.empty();
  ev.control.servoing_only = have_modes;
  ev.control.velocity_reference =
      have_vsp ? "control/desired_velocity"
               : "zero (the controller's desired velocity is not in the log)";
  ev.control.source = ev.truth_source.empty() ? "estimate" : ev.truth_source;
  for (const HorizontalSample& h : horizontal) {
    if (!inside(h.t)) continue;
    TraceSample s;
    s.t = h.t - t0;
    const int idx[6] = {kX, kY, kVx, kVy, kRoll, kPitch};
    for (int i = 0; i < 6; ++i) {
      s.estimate[idx[i]] = h.x[i];
      s.sigma[idx[i]] = std::sqrt(std::max(0.0, h.P(i, i)));
    }
    AltitudeSample z;
    if (altitudeAt(altitude, a_t, h.t, a_span, &z)) {
      s.estimate[kZ] = z.x[0];
      s.estimate[kVz] = z.x[1];
      s.sigma[kZ] = std::sqrt(std::max(0.0, z.P(0, 0)));
      s.sigma[kVz] = std::sqrt(std::max(0.0, z.P(1, 1)));
    }
    TruthSample g;
    const bool have_truth = !truth.empty() && truthAt(truth, tr_t, h.t, tr_span, &g);
    if (have_truth) {
      s.truth[kX] = g.position_m.x();
      s.truth[kY] = g.position_m.y();
      s.truth[kZ] = g.position_m.z();
      if (g.velocity_valid) {
        s.truth[kVx] = g.velocity_mps.x();
        s.truth[kVy] = g.velocity_mps.y();
        s.truth[kVz] = g.velocity_mps.z();
      }
      s.truth[kRoll] = g.roll_rad;
      s.truth[kPitch] = g.pitch_rad;
      // The horizontal filter's rows of Table I and its NEES.
      acc.add(s, kX, 2);
      acc.add(s, kVx, 2);
      acc.add(s, kRoll, 2);
      if (g.velocity_valid) {
        Eigen::Matrix<double, 6, 1> e;
        for (int i = 0; i < 6; ++i) e[i] = s.estimate[idx[i]] - s.truth[idx[i]];
        Eigen::Matrix<double, 6, 6> pt = h.P;
        for (int i = 0; i < 6; ++i) pt(i, i) += acc.truth_var[idx[i]];
        const double nees = e.dot(pt.ldlt().solve(e));
        if (std::isfinite(nees)) {
          nees_h += nees;
          band_h += nees <= q_h ? 1.0 : 0.0;
          ++ev.consistency.horizontal_samples;
        }
      }
    }
    if (const SetpointSample* sp = latestBefore(log.setpoints, h.t)) s.setpoint = sp->position_m;

    // Table II at the controller's cycle (one per horizontal estimate).
    const ModeSample* mode = have_modes ? latestBefore(log.modes, h.t) : nullptr;
    const bool servoing = !have_modes || (mode != nullptr && mode->mode == "servoing");
    if (servoing && std::isfinite(s.setpoint.x())) {
      const StateVector& v = have_truth ? s.truth : s.estimate;
      Eigen::Vector2d vref = Eigen::Vector2d::Zero();
      if (const VelocitySetpointSample* vs = latestBefore(log.velocity_setpoints, h.t))
        vref = vs->velocity_mps;
      Eigen::Matrix<double, 6, 1> e;
      e << v[kX] - s.setpoint.x(), v[kY] - s.setpoint.y(), v[kZ] - s.setpoint.z(),
          v[kVx] - vref.x(), v[kVy] - vref.y(), v[kVz];
      if (e.allFinite()) {
        ctrl_sq += e.cwiseAbs2();
        ++ev.control.samples;
      }
    }
    ev.horizontal_trace.push_back(s);
  }

  // Altitude filter: z, vz at its own stamps.
  for (const AltitudeSample& al : altitude) {
    if (!inside(al.t)) continue;
    TraceSample s;
    s.t = al.t - t0;
    s.estimate[kZ] = al.x[0];
    s.estimate[kVz] = al.x[1];
    s.sigma[kZ] = std::sqrt(std::max(0.0, al.P(0, 0)));
    s.sigma[kVz] = std::sqrt(std::max(0.0, al.P(1, 1)));
    TruthSample g;
    if (!truth.empty() && truthAt(truth, tr_t, al.t, tr_span, &g)) {
      s.truth[kZ] = g.position_m.z();
      if (g.velocity_valid) s.truth[kVz] = g.velocity_mps.z();
      acc.add(s, kZ, 1);
      acc.add(s, kVz, 1);
      if (g.velocity_valid) {
        const Eigen::Vector2d e(s.estimate[kZ] - s.truth[kZ], s.estimate[kVz] - s.truth[kVz]);
        const Eigen::Matrix2d pt =
            al.P +
            Eigen::Vector2d(acc.truth_var[kZ], acc.truth_var[kVz]).asDiagonal().toDenseMatrix();
        const double nees = e.dot(pt.ldlt().solve(e));
        if (std::isfinite(nees)) {
          nees_a += nees;
          band_a += nees <= q_a ? 1.0 : 0.0;
          ++ev.consistency.altitude_samples;
        }
      }
    }
    if (const SetpointSample* sp = latestBefore(log.setpoints, al.t)) s.setpoint = sp->position_m;
    ev.altitude_trace.push_back(s);
  }

  for (int i = 0; i < 8; ++i) {
    const int n = acc.n[i];
    ev.estimation.samples[i] = n;
    if (n == 0) continue;
    ev.estimation.rms[i] = std::sqrt(acc.sq[i] / n);
    ev.estimation.bias[i] = acc.sum[i] / n;
    ev.estimation.within_3sigma[i] = acc.in3[i] / n;
    ev.estimation.nees[i] = acc.nees[i] / n;
  }
  if (ev.consistency.horizontal_samples > 0) {
    ev.consistency.horizontal_nees_mean = nees_h / ev.consistency.horizontal_samples;
    ev.consistency.horizontal_within_band = band_h / ev.consistency.horizontal_samples;
  }
  if (ev.consistency.altitude_samples > 0) {
    ev.consistency.altitude_nees_mean = nees_a / ev.consistency.altitude_samples;
    ev.consistency.altitude_within_band = band_a / ev.consistency.altitude_samples;
  }
  if (ev.control.samples > 0) ev.control.rms = (ctrl_sq / ev.control.samples).cwiseSqrt();
  if (log.setpoints.empty()) ev.problems.push_back("no control/setpoint: Table II not evaluated");

  // Tracker status in the interval.
  double lost_since = -1.0;
  for (const TrackSample& tk : log.tracks) {
    if (!inside(tk.t)) continue;
    TrackSample rel = tk;
    rel.t -= t0;
    ev.tracks.push_back(rel);
    ++ev.tracker.frames;
    if (tk.status == 0) {
      ++ev.tracker.lost;
      if (lost_since < 0.0) lost_since = tk.t;
      ev.tracker.longest_loss_s = std::max(ev.tracker.longest_loss_s, tk.t - lost_since);
    } else {
      ++ev.tracker.tracked;
      lost_since = -1.0;
    }
  }
  return ev;
}

}  // namespace evaluation
}  // namespace pole_quad
