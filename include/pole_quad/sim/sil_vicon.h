// Vicon motion capture of the software-in-the-loop world: the true pose of a marker frame on
// the vehicle, expressed in a z-up Vicon world that is offset and yawed from the pole frame,
// sampled at 100 Hz with sub-millimetre noise and delivered with a fixed latency (the stamp
// lags the instant it describes), as vicon_bridge publishes it. Parameters in sil_params.h.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <deque>
#include <random>

#include "pole_quad/sim/quadrotor_plant.h"
#include "pole_quad/sim/sil_params.h"

namespace pole_quad {
namespace sim {

struct ViconPose {
  double stamp_s = 0.0;     // delivery time = measured instant + latency [s]
  double measured_s = 0.0;  // the instant the pose describes [s]
  Eigen::Isometry3d vicon_from_marker = Eigen::Isometry3d::Identity();
};

class SilVicon {
 public:
  SilVicon(const ViconParams& params, std::uint32_t seed);

  // The fixed transform Vicon world <- pole frame (REP-103 "pole": x, y horizontal, z up).
  Eigen::Isometry3d viconFromPole() const;
  // pole <- base_link (REP-103, FLU) of a plant state in the paper's W/B (z down).
  static Eigen::Isometry3d poleFromBase(const PlantState& s);
  // The exact Vicon world <- marker transform for a state (no noise, no latency).
  Eigen::Isometry3d exactViconFromMarker(const PlantState& s) const;
  // Inverse: the vehicle's position in the paper's W from a Vicon marker pose.
  Eigen::Vector3d paperPositionFromVicon(const Eigen::Isometry3d& vicon_from_marker) const;

  // Samples the state at t_s if a sample is due (rate_hz); it becomes deliverable at
  // t_s + latency_s.
  void observe(double t_s, const PlantState& s);
  // Pops the next sample deliverable by t_s; false when none.
  bool poll(double t_s, ViconPose* out);
  const ViconParams& params() const { return p_; }

 private:
  ViconParams p_;
  std::mt19937 rng_;
  std::normal_distribution<double> n01_{0.0, 1.0};
  double next_sample_s_ = -1.0;
  std::deque<ViconPose> queue_;
};

}  // namespace sim
}  // namespace pole_quad
