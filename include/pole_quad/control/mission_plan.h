// A scripted flight (the demo mission and the software-in-the-loop tests): a list of
// set-points, each held from its time on, counted from the moment external control is
// enabled, and an end time at which control is handed back. Points are in whatever frame the
// caller names (the mission node publishes them as geometry_msgs/PointStamped).
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

namespace pole_quad {
namespace control {

struct MissionStep {
  double t_s = 0.0;                                   // from this time on [s after enable]
  Eigen::Vector3d point_m = Eigen::Vector3d::Zero();  // set-point [m]
  std::string label;                                  // phase name, logged and published
};

class MissionPlan {
 public:
  // An empty string if the plan can be flown, else what is wrong with it: no steps, a
  // non-finite value, a negative or decreasing time, or an end not after the last step.
  static std::string validate(const std::vector<MissionStep>& steps, double end_s);

  // Throws std::invalid_argument with validate()'s message for a plan that cannot be flown.
  MissionPlan(std::vector<MissionStep> steps, double end_s);

  // Index of the step in force at t (the last one whose time has come); -1 before the first.
  int activeStep(double t_s) const;
  bool finished(double t_s) const { return t_s >= end_s_; }
  const std::vector<MissionStep>& steps() const { return steps_; }
  double endS() const { return end_s_; }

 private:
  std::vector<MissionStep> steps_;
  double end_s_;
};

}  // namespace control
}  // namespace pole_quad
