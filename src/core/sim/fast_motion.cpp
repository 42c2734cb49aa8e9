#include "pole_quad/sim/fast_motion.h"

#include <algorithm>
#include <cmath>

namespace pole_quad {
namespace sim {
namespace {
constexpr double k2Pi = 6.283185307179586;
constexpr double kRadToDeg = 57.29577951308232;
constexpr double kFrameS = 0.01;  // 100 Hz
constexpr double kFx = 270.0;     // the default camera's focal length [px]

// Yaw of the start-stop sweeps: at rest, then a sweep at a constant rate, alternately to
// one side and back, at 15 and then 20 px a frame, so that each start and stop is a jump in
// image velocity the constant-velocity prediction cannot foresee.
double startStopYaw(double t_s) {
  constexpr double kHalfSweep = 0.22;  // [rad]
  constexpr int kRest = 15;            // frames at rest between sweeps
  const double speeds[2] = {15.0, 20.0};
  double frame = t_s / kFrameS;
  double yaw = -kHalfSweep;
  for (int seg = 0;; ++seg) {
    const double rate = speeds[(seg / 2) % 2] / kFx;  // [rad/frame]
    const double n = std::ceil(2.0 * kHalfSweep / rate);
    const double dir = seg % 2 == 0 ? 1.0 : -1.0;
    if (frame < kRest) return yaw;
    frame -= kRest;
    if (frame < n) return std::max(-kHalfSweep, std::min(kHalfSweep, yaw + dir * rate * frame));
    frame -= n;
    yaw = dir * kHalfSweep;
  }
}
}  // namespace

const char* toString(FastScenario s) {
  switch (s) {
    case FastScenario::kPan:
      return "pan";
    case FastScenario::kRoll:
      return "roll";
    case FastScenario::kBlur:
      return "blur";
    case FastScenario::kLowContrast:
      return "low_contrast";
    case FastScenario::kOccludedEdge:
      return "occluded_edge";
    case FastScenario::kStartStop:
      return "start_stop";
  }
  return "?";
}

bool fastScenarioFromName(const std::string& name, FastScenario* s) {
  for (int i = 0; i < kFastScenarioCount; ++i)
    if (name == toString(static_cast<FastScenario>(i))) {
      *s = static_cast<FastScenario>(i);
      return true;
    }
  return false;
}

namespace {
RenderParams paramsOf(FastScenario which) {
  RenderParams p;
  // The far pole well right of the near one: 9 deg (the default) puts a bright gap of the
  // near pole's width between them, a look-alike of a brighter pole the bootstrap may take.
  p.second_pole_azimuth_deg = 28.0;
  switch (which) {
    case FastScenario::kBlur:
      p.exposure_s = 0.0015;
      break;
    case FastScenario::kLowContrast:
      p.pole_ambient_grey = 105.0;
      p.pole_diffuse_grey = 30.0;
      p.exposure_gain = 0.85;
      break;
    case FastScenario::kOccludedEdge:
      p.occluder_top_fraction = 0.30;
      p.occluder_bottom_fraction = 0.65;
      p.occluder_follows_left_edge = true;
      // Up to the edge, not into the pole: the edge is hidden on those rows.
      p.occluder_right_offset_px = 1.0;
      break;
    default:
      break;
  }
  return p;
}
}  // namespace

FastMotionSequence::FastMotionSequence(FastScenario which, std::uint32_t seed)
    : which_(which),
      params_(paramsOf(which)),
      renderer_(geometry::CameraIntrinsics(), geometry::PoleParams(), params_, seed) {
  // The paper's sway, but sideways only 5 cm: with the yaw sweeps the pole stays in view.
  base_.amp_y_m = 0.05;
}

VehiclePose FastMotionSequence::poseAt(double t) const {
  VehiclePose q = base_.at(t);
  switch (which_) {
    case FastScenario::kRoll:
      // 12 deg at 2.65 Hz: 200 deg/s, 2 deg a frame at the zero crossings.
      q.roll_rad = 0.2094 * std::sin(k2Pi * 2.65 * t);
      q.yaw_rad = 0.15 * std::sin(k2Pi * 2.0 * t);
      break;
    case FastScenario::kStartStop:
      q.yaw_rad = startStopYaw(t);
      break;
    default:
      // 0.3 rad at 4.9 Hz: a peak of 9.2 rad/s, 25 px a frame. From a turning point, where
      // the image is still: the first frame is the bootstrap's, not a test of it.
      q.yaw_rad = 0.3 * std::cos(k2Pi * 4.9 * t);
      break;
  }
  return q;
}

bool FastMotionSequence::truthAt(int k, std::array<geometry::ImageLine, 2>* lines) const {
  auto pose = [&](double t) {
    const VehiclePose q = poseAt(t);
    return PoleRenderer::cameraPoseFromVehicle(q.x_m, q.y_m, q.z_m, q.roll_rad, q.pitch_rad,
                                               q.yaw_rad);
  };
  std::array<geometry::ImageLine, 2> a, b;
  if (!renderer_.truthLines(pose(kFrameS * k), &a)) return false;
  if (params_.exposure_s <= 0.0) {
    *lines = a;
    return true;
  }
  if (!renderer_.truthLines(pose(kFrameS * (k + 1)), &b)) return false;
  // The renderer moves each row's edge linearly between the two poses: the mean over the
  // exposure is the line interpolated at its middle, in (beta, tan alpha).
  const double f = 0.5 * params_.exposure_s / params_.pose_interval_s;
  for (int i = 0; i < 2; ++i) {
    (*lines)[i].beta = a[i].beta + f * (b[i].beta - a[i].beta);
    const double ta = std::tan(a[i].alpha), tb = std::tan(b[i].alpha);
    (*lines)[i].alpha = std::atan(ta + f * (tb - ta));
  }
  return true;
}

bool FastMotionSequence::frame(int k, std::mt19937& rng, RenderedFrame* out) const {
  auto pose = [&](double t) {
    const VehiclePose q = poseAt(t);
    return PoleRenderer::cameraPoseFromVehicle(q.x_m, q.y_m, q.z_m, q.roll_rad, q.pitch_rad,
                                               q.yaw_rad);
  };
  if (!renderer_.render(pose(kFrameS * k), pose(kFrameS * (k + 1)), rng, out)) return false;
  if (out->pole_in_front && !truthAt(k, &out->truth)) return false;
  return true;
}

void FastMotionSequence::motion(int k, double* shift_px, double* rotation_deg) const {
  *shift_px = 0.0;
  *rotation_deg = 0.0;
  std::array<geometry::ImageLine, 2> a, b;
  if (k < 1 || !truthAt(k - 1, &a) || !truthAt(k, &b)) return;
  const geometry::CameraIntrinsics& c = renderer_.camera();
  for (int i = 0; i < 2; ++i) {
    for (double v : {0.0, c.height - 1.0})
      *shift_px = std::max(*shift_px, std::abs(b[i].columnAt(v, c.v0) - a[i].columnAt(v, c.v0)));
    *rotation_deg = std::max(*rotation_deg, std::abs(b[i].alpha - a[i].alpha) * kRadToDeg);
  }
}

}  // namespace sim
}  // namespace pole_quad
