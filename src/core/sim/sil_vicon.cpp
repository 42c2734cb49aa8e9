#include "pole_quad/sim/sil_vicon.h"

#include "pole_quad/geometry/frame_conventions.h"
#include "pole_quad/geometry/rotations.h"

namespace pole_quad {
namespace sim {

SilVicon::SilVicon(const ViconParams& params, std::uint32_t seed) : p_(params), rng_(seed) {}

Eigen::Isometry3d SilVicon::viconFromPole() const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(p_.pole_yaw_in_vicon_rad, Eigen::Vector3d::UnitZ()).matrix();
  t.translation() = p_.pole_in_vicon_m;
  return t;
}

Eigen::Isometry3d SilVicon::poleFromBase(const PlantState& s) {
  // The ROS frames (pole, base_link) of the paper's (W, B), as the nodelets publish them.
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = geometry::rotationToRep(geometry::worldFromBody(s.roll_rad, s.pitch_rad, s.yaw_rad));
  t.translation() = geometry::vectorToRep(s.position_m);
  return t;
}

Eigen::Isometry3d SilVicon::exactViconFromMarker(const PlantState& s) const {
  Eigen::Isometry3d base_from_marker = Eigen::Isometry3d::Identity();
  base_from_marker.translation() = p_.marker_in_body_m;
  return viconFromPole() * poleFromBase(s) * base_from_marker;
}

Eigen::Vector3d SilVicon::paperPositionFromVicon(const Eigen::Isometry3d& vicon_from_marker) const {
  Eigen::Isometry3d marker_from_base = Eigen::Isometry3d::Identity();
  marker_from_base.translation() = -p_.marker_in_body_m;
  const Eigen::Isometry3d pole_from_base =
      viconFromPole().inverse() * vicon_from_marker * marker_from_base;
  return geometry::vectorToPaper(pole_from_base.translation());
}

void SilVicon::observe(double t_s, const PlantState& s) {
  if (!(p_.rate_hz > 0.0)) return;
  if (next_sample_s_ < 0.0) next_sample_s_ = t_s;
  if (t_s + 1e-9 < next_sample_s_) return;
  next_sample_s_ += 1.0 / p_.rate_hz;
  if (next_sample_s_ < t_s) next_sample_s_ = t_s + 1.0 / p_.rate_hz;  // after a long gap
  ViconPose v;
  v.measured_s = t_s;
  v.stamp_s = t_s + p_.latency_s;
  v.vicon_from_marker = exactViconFromMarker(s);
  const Eigen::Vector3d dp(n01_(rng_), n01_(rng_), n01_(rng_));
  const Eigen::Vector3d dr(n01_(rng_), n01_(rng_), n01_(rng_));
  v.vicon_from_marker.translation() += p_.position_sigma_m * dp;
  const Eigen::Vector3d rv = p_.rotation_sigma_rad * dr;
  if (rv.norm() > 0.0) {
    v.vicon_from_marker.linear() =
        (v.vicon_from_marker.linear() * Eigen::AngleAxisd(rv.norm(), rv.normalized()).matrix())
            .eval();
  }
  queue_.push_back(v);
  while (queue_.size() > 1000) queue_.pop_front();  // nobody polls: keep memory bounded
}

bool SilVicon::poll(double t_s, ViconPose* out) {
  if (queue_.empty() || queue_.front().stamp_s > t_s + 1e-9) return false;
  *out = queue_.front();
  queue_.pop_front();
  return true;
}

}  // namespace sim
}  // namespace pole_quad
