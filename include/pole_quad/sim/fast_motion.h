// Rendered footage that is hard for the line tracker on purpose, each frame with its truth:
// the pole sweeping across the image at up to 25 px a frame (yaw), rolling by up to 2 deg a
// frame, and the same sweep with motion blur, with low contrast and with one edge partly
// occluded (a bracket moving with the pole). The camera is the 320x240 PS3 Eye at 100 Hz.
// With motion blur the truth is the line at the middle of the exposure, where the blurred
// edge's gradient peaks.
#pragma once

#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "pole_quad/sim/pole_renderer.h"
#include "pole_quad/sim/render_motion.h"

namespace pole_quad {
namespace sim {

enum class FastScenario : std::uint8_t {
  kPan = 0,       // yaw sweep, up to 25 px a frame, over the paper's sinusoid
  kRoll,          // roll, up to 2 deg a frame of image rotation, with a slower sweep
  kBlur,          // kPan with a 1.5 ms exposure: edges smeared over up to 3.8 px
  kLowContrast,   // kPan with the pole 30-60 grey levels from the background
  kOccludedEdge,  // kPan with a bracket over 35 % of the left edge's rows
  kStartStop,     // sweeps that start and stop abruptly (15 and 20 px a frame from rest)
};
constexpr int kFastScenarioCount = 6;
const char* toString(FastScenario s);
// By name ("pan", "roll", ...); false for an unknown name.
bool fastScenarioFromName(const std::string& name, FastScenario* s);

class FastMotionSequence {
 public:
  explicit FastMotionSequence(FastScenario which, std::uint32_t seed = 1);
  FastScenario scenario() const { return which_; }
  // Frame k at t = k / 100 s; truth as described above. False for a non-finite pose.
  bool frame(int k, std::mt19937& rng, RenderedFrame* out) const;
  // Exact inter-frame motion of frame k's truth from frame k-1's: the largest column change
  // of either edge over the image rows [px], and of its angle [deg].
  void motion(int k, double* shift_px, double* rotation_deg) const;
  const PoleRenderer& renderer() const { return renderer_; }

 private:
  VehiclePose poseAt(double t_s) const;
  bool truthAt(int k, std::array<geometry::ImageLine, 2>* lines) const;

  FastScenario which_;
  SinusoidalMotion base_;
  RenderParams params_;
  PoleRenderer renderer_;
};

}  // namespace sim
}  // namespace pole_quad
