#include "pole_quad/evaluation/vicon_alignment.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>

#include "pole_quad/evaluation/time_series.h"
#include "pole_quad/geometry/frame_conventions.h"
#include "pole_quad/geometry/rotations.h"

namespace pole_quad {
namespace evaluation {

namespace {

// FRD (the paper's B) -> FLU (marker, REP-103 base_link): S, a rotation of pi about x.
Eigen::Matrix3d fluFromFrd() { return geometry::paperToRep(); }

// The nearest rotation to a 3x3 matrix (chordal mean of a sum of rotations).
Eigen::Matrix3d projectToRotation(const Eigen::Matrix3d& m) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) d(2, 2) = -1.0;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

// W R vicon for a levelled Vicon world (z up) whose x axis is at yaw in the pole frame's:
// S Rz(yaw).
Eigen::Matrix3d levelRotation(double yaw) {
  return fluFromFrd() * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

struct Pairs {
  std::vector<Eigen::Vector3d> p;   // estimate positions in W
  std::vector<Eigen::Vector3d> m;   // marker positions
  std::vector<Eigen::Matrix3d> M;   // marker orientations
  std::vector<Eigen::Matrix3d> B;   // W R B from the estimated roll, pitch (yaw 0)
  std::vector<Eigen::Vector2d> rp;  // estimated roll, pitch
};

Pairs pairsAt(const std::vector<EstimatePose>& est, const std::vector<PoseSample>& vicon,
              const std::vector<double>& stamps, double offset, double max_span) {
  Pairs out;
  out.p.reserve(est.size());
  out.m.reserve(est.size());
  out.M.reserve(est.size());
  out.B.reserve(est.size());
  out.rp.reserve(est.size());
  for (const EstimatePose& e : est) {
    PoseSample s;
    if (!interpolatePose(vicon, stamps, e.t + offset, max_span, &s)) continue;
    out.p.push_back(e.position_m);
    out.m.push_back(s.position_m);
    out.M.push_back(s.orientation.toRotationMatrix());
    out.B.push_back(geometry::worldFromBody(e.roll_rad, e.pitch_rad, 0.0));
    out.rp.emplace_back(e.roll_rad, e.pitch_rad);
  }
  return out;
}

struct Fit {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d T = Eigen::Vector3d::Zero();
  Eigen::Vector3d o = Eigen::Vector3d::Zero();
  double cost = std::numeric_limits<double>::infinity();           // mean squared residual [m^2]
  double attitude_cost = std::numeric_limits<double>::infinity();  // roll/pitch [rad^2]
};

Fit fitPairs(const Pairs& pr, const AlignmentParams& ap, bool use_positions) {
  Fit f;
  const std::size_t n = pr.p.size();
  if (n < 3) return f;
  f.o = ap.estimate_marker_offset ? Eigen::Vector3d::Zero() : ap.fixed_marker_offset_m;
  if (!ap.estimate_transform) {
    f.R = ap.fixed_rotation;
    f.T = ap.fixed_translation_m;
  }
  const int iterations = std::max(1, ap.refit_iterations);
  for (int it = 0; it < iterations; ++it) {
    if (ap.estimate_transform) {
      if (use_positions && ap.level_vicon) {
        // S p = Rz(yaw) src + S T: the yaw of the horizontal components' 2-D Procrustes fit.
        const Eigen::Matrix3d s = fluFromFrd();
        Eigen::Vector3d ms = Eigen::Vector3d::Zero(), md = Eigen::Vector3d::Zero();
        for (std::size_t i = 0; i < n; ++i) {
          ms += pr.m[i] + pr.M[i] * f.o;
          md += s * pr.p[i];
        }
        ms /= static_cast<double>(n);
        md /= static_cast<double>(n);
        double sc = 0.0, ss = 0.0;
        for (std::size_t i = 0; i < n; ++i) {
          const Eigen::Vector3d a = pr.m[i] + pr.M[i] * f.o - ms, b = s * pr.p[i] - md;
          sc += a.x() * b.x() + a.y() * b.y();
          ss += a.x() * b.y() - a.y() * b.x();
        }
        f.R = levelRotation(std::atan2(ss, sc));
        f.T = s * md - f.R * ms;
      } else if (use_positions) {
        Eigen::Matrix3Xd src(3, n), dst(3, n);
        for (std::size_t i = 0; i < n; ++i) {
          src.col(i) = pr.m[i] + pr.M[i] * f.o;
          dst.col(i) = pr.p[i];
        }
        const Eigen::Matrix4d h = Eigen::umeyama(src, dst, false);
        f.R = h.topLeftCorner<3, 3>();
        f.T = h.topRightCorner<3, 1>();
      } else {
        // W R B = R M S for every sample: R = mean of B S^T M^T.
        Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
        for (std::size_t i = 0; i < n; ++i)
          sum += pr.B[i] * fluFromFrd().transpose() * pr.M[i].transpose();
        if (ap.level_vicon) {
          // The yaw maximising trace(R^T sum) over R = S Rz(yaw).
          const Eigen::Matrix3d c = fluFromFrd().transpose() * sum;
          f.R = levelRotation(std::atan2(c(1, 0) - c(0, 1), c(0, 0) + c(1, 1)));
        } else {
          f.R = projectToRotation(sum);
        }
      }
    }
    // Linear least squares in the translation (when estimated) and the marker offset
    // (when estimated, ridge-regularised) with the rotation fixed.
    const bool est_t = ap.estimate_transform, est_o = ap.estimate_marker_offset;
    if (!est_t && !est_o) break;
    Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Zero();
    for (std::size_t i = 0; i < n; ++i) {
      Eigen::Matrix<double, 3, 6> J;
      J.leftCols<3>() = Eigen::Matrix3d::Identity();
      J.rightCols<3>() = f.R * pr.M[i];
      Eigen::Vector3d r = pr.p[i] - f.R * pr.m[i];
      if (!est_t) r -= f.T;
      if (!est_o) r -= f.R * pr.M[i] * f.o;
      A += J.transpose() * J;
      b += J.transpose() * r;
    }
    A.bottomRightCorner<3, 3>() +=
        ap.marker_offset_ridge * static_cast<double>(n) * Eigen::Matrix3d::Identity();
    Eigen::Matrix<double, 6, 1> sol = Eigen::Matrix<double, 6, 1>::Zero();
    if (est_t && est_o) {
      sol = A.ldlt().solve(b);
    } else if (est_t) {
      sol.head<3>() = A.topLeftCorner<3, 3>().ldlt().solve(b.head<3>());
    } else {
      sol.tail<3>() = A.bottomRightCorner<3, 3>().ldlt().solve(b.tail<3>());
    }
    if (est_t) f.T = sol.head<3>();
    if (est_o) f.o = sol.tail<3>();
    if (!est_t || (!use_positions && !est_o)) break;  // nothing left to alternate with
  }
  double sq = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    sq += (pr.p[i] - f.R * (pr.m[i] + pr.M[i] * f.o) - f.T).squaredNorm();
  }
  f.cost = sq / static_cast<double>(n);
  double sa = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    sa += (rollPitchOf(f.R * pr.M[i] * fluFromFrd()) - pr.rp[i]).squaredNorm();
  }
  f.attitude_cost = sa / static_cast<double>(n);
  return f;
}

// Second-largest RMS extent of the estimated trajectory about its mean [m].
double secondExtent(const std::vector<EstimatePose>& est) {
  if (est.size() < 3) return 0.0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& e : est) mean += e.position_m;
  mean /= static_cast<double>(est.size());
  Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
  for (const auto& e : est) c += (e.position_m - mean) * (e.position_m - mean).transpose();
  c /= static_cast<double>(est.size());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(c);
  return std::sqrt(std::max(0.0, es.eigenvalues()[1]));
}

}  // namespace

Eigen::Vector2d rollPitchOf(const Eigen::Matrix3d& r) {
  return geometry::eulerFromWorldFromBody(r).head<2>();
}

bool interpolatePose(const std::vector<PoseSample>& vicon, const std::vector<double>& stamps,
                     double q, double max_span_s, PoseSample* out) {
  std::size_t i = 0;
  double w = 0.0;
  if (!bracket(stamps, q, max_span_s, &i, &w)) return false;
  const PoseSample& a = vicon[i];
  const PoseSample& b = vicon[i + 1];
  out->t = q;
  out->position_m = (1.0 - w) * a.position_m + w * b.position_m;
  out->orientation = a.orientation.slerp(w, b.orientation);
  return true;
}

ViconAlignment alignVicon(const std::vector<EstimatePose>& est,
                          const std::vector<PoseSample>& vicon, const EvaluationParams& params) {
  const AlignmentParams& ap = params.alignment;
  ViconAlignment a;
  std::vector<double> stamps;
  stamps.reserve(vicon.size());
  for (const auto& v : vicon) stamps.push_back(v.t);
  if (vicon.size() < 2 || !isSorted(stamps)) {
    a.message = vicon.size() < 2 ? "fewer than two Vicon samples" : "Vicon stamps not in order";
    return a;
  }
  if (est.size() < 3) {
    a.message = "fewer than three estimates to align with";
    return a;
  }
  const double max_span = gapThreshold(stamps, params.gap_factor, params.gap_min_s);
  bool use_positions = true;
  switch (ap.rotation_method) {
    case AlignmentParams::RotationMethod::kPositions:
      use_positions = true;
      break;
    case AlignmentParams::RotationMethod::kAttitude:
      use_positions = false;
      break;
    case AlignmentParams::RotationMethod::kAuto:
      use_positions = secondExtent(est) >= ap.min_extent_for_positions_m;
      break;
  }
  a.rotation_method = !ap.estimate_transform ? "given"
                      : ap.level_vicon       ? (use_positions ? "yaw_positions" : "yaw_attitude")
                      : use_positions        ? "umeyama"
                                             : "attitude";

  const bool by_attitude = ap.offset_from == AlignmentParams::OffsetFrom::kAttitude;
  // By attitude: the best constant rotation for the attitudes alone at each candidate offset,
  // so that position errors (an unmodelled marker offset, the filter's bias) cannot pull it.
  AlignmentParams attitude_only = ap;
  attitude_only.estimate_transform = ap.estimate_transform;
  attitude_only.estimate_marker_offset = false;
  auto costAt = [&](double d) {
    const Pairs pr = pairsAt(est, vicon, stamps, d, max_span);
    if (by_attitude) return fitPairs(pr, attitude_only, false).attitude_cost;
    return fitPairs(pr, ap, use_positions).cost;
  };
  double best = ap.fixed_offset_s;
  if (ap.estimate_offset) {
    // Coarse grid, then the fine grid around the coarse minimum, then a parabola through
    // the fine minimum and its neighbours.
    const double step = std::max(1e-5, ap.offset_step_s);
    const double coarse = 5.0 * step;
    const int nc = static_cast<int>(std::floor(ap.max_offset_s / coarse));
    double best_c = 0.0, best_cost = std::numeric_limits<double>::infinity();
    for (int k = -nc; k <= nc; ++k) {
      const double d = k * coarse;
      const double c = costAt(d);
      a.offset_grid_s.push_back(d);
      a.offset_cost.push_back(c);
      if (c < best_cost) {
        best_cost = c;
        best_c = d;
      }
    }
    if (!std::isfinite(best_cost)) {
      a.message = "no Vicon sample overlaps the estimates in time (within the offset range)";
      return a;
    }
    std::vector<double> fd, fc;
    for (int k = -10; k <= 10; ++k) {
      const double d = best_c + k * step * 0.5;
      if (std::abs(d) > ap.max_offset_s + 1e-12) continue;
      fd.push_back(d);
      fc.push_back(costAt(d));
    }
    const std::size_t kmin =
        static_cast<std::size_t>(std::min_element(fc.begin(), fc.end()) - fc.begin());
    best = fd[kmin];
    if (kmin > 0 && kmin + 1 < fc.size() && std::isfinite(fc[kmin - 1]) &&
        std::isfinite(fc[kmin + 1])) {
      const double den = fc[kmin - 1] - 2.0 * fc[kmin] + fc[kmin + 1];
      if (den > 0.0) best += 0.5 * (fc[kmin - 1] - fc[kmin + 1]) / den * (fd[1] - fd[0]);
    }
    a.offset_at_limit = std::abs(best) >= ap.max_offset_s - coarse;
    if (a.offset_at_limit) {
      a.message = "time offset at the edge of the search range (+-" +
                  std::to_string(static_cast<int>(ap.max_offset_s * 1000.0)) +
                  " ms): widen it or check the clocks";
    }
  }
  const Pairs pr = pairsAt(est, vicon, stamps, best, max_span);
  const Fit f = fitPairs(pr, ap, use_positions);
  if (!std::isfinite(f.cost)) {
    a.message = "fewer than three estimates overlap Vicon";
    return a;
  }
  a.ok = true;
  a.time_offset_s = best;
  a.rotation = f.R;
  a.translation_m = f.T;
  a.marker_offset_m = f.o;
  a.residual_rms_m = std::sqrt(f.cost);
  a.samples = static_cast<int>(pr.p.size());
  return a;
}

Eigen::Vector3d bodyPosition(const PoseSample& s, const ViconAlignment& a) {
  return a.rotation * (s.position_m + s.orientation.toRotationMatrix() * a.marker_offset_m) +
         a.translation_m;
}

Eigen::Matrix3d bodyRotation(const PoseSample& s, const ViconAlignment& a) {
  return a.rotation * s.orientation.toRotationMatrix() * fluFromFrd();
}

std::vector<TruthSample> viconTruth(const std::vector<PoseSample>& vicon, const ViconAlignment& a,
                                    const EvaluationParams& params) {
  std::vector<TruthSample> out(vicon.size());
  std::vector<double> stamps;
  stamps.reserve(vicon.size());
  for (const auto& v : vicon) stamps.push_back(v.t);
  const double max_span = gapThreshold(stamps, params.gap_factor, params.gap_min_s);
  const double dt = medianSpacing(stamps);
  const int k =
      dt > 0.0 ? std::max(1, static_cast<int>(std::lround(params.velocity_half_window_s / dt))) : 1;
  for (std::size_t i = 0; i < vicon.size(); ++i) {
    TruthSample& s = out[i];
    s.t = vicon[i].t - a.time_offset_s;
    s.position_m = bodyPosition(vicon[i], a);
    const Eigen::Vector2d rp = rollPitchOf(bodyRotation(vicon[i], a));
    s.roll_rad = rp[0];
    s.pitch_rad = rp[1];
  }
  // Velocity: the least-squares slope of the positions in +-k samples (a first-order
  // Savitzky-Golay filter), lower noise than the end-point difference; never across a gap.
  const long n = static_cast<long>(vicon.size());
  for (long i = 0; i < n; ++i) {
    long lo = i, hi = i;
    while (lo > 0 && i - lo < k && stamps[lo] - stamps[lo - 1] <= max_span) --lo;
    while (hi + 1 < n && hi - i < k && stamps[hi + 1] - stamps[hi] <= max_span) ++hi;
    TruthSample& s = out[i];
    // A one-sided window (at a gap or an end) is biased on a curve: refuse it.
    if (i - lo != hi - i || hi == lo) {
      s.velocity_valid = false;
      s.velocity_mps.setZero();
      continue;
    }
    double tm = 0.0;
    for (long j = lo; j <= hi; ++j) tm += stamps[j];
    tm /= static_cast<double>(hi - lo + 1);
    double stt = 0.0;
    Eigen::Vector3d spt = Eigen::Vector3d::Zero();
    for (long j = lo; j <= hi; ++j) {
      const double dt_j = stamps[j] - tm;
      stt += dt_j * dt_j;
      spt += dt_j * out[j].position_m;
    }
    if (!(stt > 0.0)) {
      s.velocity_valid = false;
      s.velocity_mps.setZero();
      continue;
    }
    s.velocity_mps = spt / stt;
  }
  return out;
}

}  // namespace evaluation
}  // namespace pole_quad
