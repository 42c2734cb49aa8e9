// A synthetic recorded flight for the evaluator's tests: a known trajectory in the paper's
// W, estimates = truth + white noise with matching covariances, and Vicon = the same
// trajectory seen through a known Vicon-world transform, body-to-marker offset and stamp
// latency, which the evaluator must recover.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "pole_quad/evaluation/flight_log.h"
#include "pole_quad/geometry/frame_conventions.h"
#include "pole_quad/geometry/rotations.h"

namespace pole_quad {
namespace evaluation {
namespace synthetic {

struct Config {
  double duration_s = 30.0;
  double start_s = 100.0;  // absolute stamp of the first message [s]
  double estimate_rate_hz = 100.0, altitude_rate_hz = 70.0, vicon_rate_hz = 100.0;
  double vicon_latency_s = 0.017;  // Vicon stamp = true time + latency
  // The pole frame (z up) in the Vicon world: p_vicon = Rz(yaw) p_pole + pole_in_vicon.
  double yaw_vicon_deg = 30.0;
  Eigen::Vector3d pole_in_vicon_m = Eigen::Vector3d(0.5, -2.0, 0.1);  // [m]
  Eigen::Vector3d marker_offset_m = Eigen::Vector3d(0.03, -0.02, 0.05);
  double motion_scale = 1.0;  // 0: hover (tiny motion)
  double attitude_amplitude_rad = 0.15;
  double position_sigma_m = 0.01, velocity_sigma_mps = 0.02, attitude_sigma_rad = 0.01;
  double vicon_sigma_m = 0.0005;
  double pitch_bias_rad = 0.0;  // a constant error of the estimated pitch
  bool ground_truth = false;    // also the simulator's exact truth (sim/ground_truth)
  double vicon_phase = 0.55;  // Vicon sample k at (k + phase) / rate: its clock is not the camera's
  unsigned seed = 7;
};

struct Truth {
  Eigen::Vector3d p, v;
  double roll, pitch;
};

inline Truth truthAt(const Config& c, double t) {
  const double w1 = 2 * M_PI * 0.2, w2 = 2 * M_PI * 0.13, w3 = 2 * M_PI * 0.1;
  const double s = c.motion_scale;
  Truth tr;
  tr.p << -1.2 + s * 0.3 * std::sin(w1 * t), s * 0.2 * std::sin(w2 * t + 1.0),
      -1.0 + s * 0.15 * std::sin(w3 * t);
  tr.v << s * 0.3 * w1 * std::cos(w1 * t), s * 0.2 * w2 * std::cos(w2 * t + 1.0),
      s * 0.15 * w3 * std::cos(w3 * t);
  // Hover keeps a little attitude motion (the vehicle trims against disturbances).
  const double a = c.attitude_amplitude_rad * (c.motion_scale > 0 ? 1.0 : 0.2);
  tr.roll = a * std::sin(2 * M_PI * 0.3 * t);
  tr.pitch = 0.8 * a * std::sin(2 * M_PI * 0.23 * t + 0.5);
  return tr;
}

// W R vicon = S Rz(yaw)^T, W T = -S Rz(yaw)^T pole_in_vicon.
inline Eigen::Matrix3d worldFromVicon(const Config& c) {
  return geometry::paperToRep() *
         Eigen::AngleAxisd(c.yaw_vicon_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ())
             .toRotationMatrix()
             .transpose();
}
inline Eigen::Vector3d worldTranslation(const Config& c) {
  return -worldFromVicon(c) * c.pole_in_vicon_m;
}

inline FlightLog make(const Config& c) {
  FlightLog log;
  log.name = "synthetic";
  log.start_time_s = c.start_s;
  log.end_time_s = c.start_s + c.duration_s;
  std::mt19937 rng(c.seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  const int nh = static_cast<int>(c.duration_s * c.estimate_rate_hz);
  for (int k = 0; k < nh; ++k) {
    const double t = k / c.estimate_rate_hz;
    const Truth tr = truthAt(c, t);
    HorizontalSample h;
    h.t = c.start_s + t;
    h.x << tr.p.x() + c.position_sigma_m * n01(rng), tr.p.y() + c.position_sigma_m * n01(rng),
        tr.v.x() + c.velocity_sigma_mps * n01(rng), tr.v.y() + c.velocity_sigma_mps * n01(rng),
        tr.roll + c.attitude_sigma_rad * n01(rng),
        tr.pitch + c.pitch_bias_rad + c.attitude_sigma_rad * n01(rng);
    Eigen::Matrix<double, 6, 1> d;
    d << c.position_sigma_m, c.position_sigma_m, c.velocity_sigma_mps, c.velocity_sigma_mps,
        c.attitude_sigma_rad, c.attitude_sigma_rad;
    h.P = d.cwiseAbs2().asDiagonal();
    log.horizontal.push_back(h);
    TrackSample tk;
    tk.t = h.t;
    tk.status = 2;
    log.tracks.push_back(tk);
  }
  const int na = static_cast<int>(c.duration_s * c.altitude_rate_hz);
  for (int k = 0; k < na; ++k) {
    const double t = (k + 0.3) / c.altitude_rate_hz;
    const Truth tr = truthAt(c, t);
    AltitudeSample a;
    a.t = c.start_s + t;
    a.x << tr.p.z() + c.position_sigma_m * n01(rng), tr.v.z() + c.velocity_sigma_mps * n01(rng);
    a.P = Eigen::Vector2d(c.position_sigma_m * c.position_sigma_m,
                          c.velocity_sigma_mps * c.velocity_sigma_mps)
              .asDiagonal();
    log.altitude.push_back(a);
  }
  const Eigen::Matrix3d R = worldFromVicon(c);
  const Eigen::Vector3d T = worldTranslation(c);
  const int nv = static_cast<int>(c.duration_s * c.vicon_rate_hz);
  for (int k = 0; k < nv; ++k) {
    const double t = (k + c.vicon_phase) / c.vicon_rate_hz;
    const Truth tr = truthAt(c, t);
    const Eigen::Matrix3d wrb = geometry::worldFromBody(tr.roll, tr.pitch, 0.0);
    const Eigen::Matrix3d M = R.transpose() * wrb * geometry::paperToRep();  // marker = FLU
    PoseSample v;
    v.t = c.start_s + t + c.vicon_latency_s;
    v.position_m = R.transpose() * (tr.p - T) - M * c.marker_offset_m;
    v.position_m += c.vicon_sigma_m * Eigen::Vector3d(n01(rng), n01(rng), n01(rng));
    v.orientation = Eigen::Quaterniond(M);
    log.vicon.push_back(v);
  }
  if (c.ground_truth) {
    for (int k = 0; k < nv; ++k) {
      const double t = (k + 0.25) / c.vicon_rate_hz;
      const Truth tr = truthAt(c, t);
      TruthSample g;
      g.t = c.start_s + t;
      g.position_m = tr.p;
      g.velocity_mps = tr.v;
      g.roll_rad = tr.roll;
      g.pitch_rad = tr.pitch;
      log.ground_truth.push_back(g);
    }
  }
  SetpointSample sp;
  sp.t = c.start_s;
  sp.position_m = Eigen::Vector3d(-1.2, 0.0, -1.0);
  log.setpoints.push_back(sp);
  return log;
}

}  // namespace synthetic
}  // namespace evaluation
}  // namespace pole_quad
