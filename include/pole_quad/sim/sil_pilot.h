// The simulated RC pilot of the software-in-the-loop world: holds the vehicle near a target
// pose by eye (from the truth) whenever the FlightCtrl is not under external control, with a
// human's reaction time and hand lag (parameters in sil_params.h). Outputs eq. 23's stick
// input (via the plant's stick-per-radian gain) and the throttle.
#pragma once

#include <Eigen/Dense>

#include "pole_quad/sim/quadrotor_plant.h"
#include "pole_quad/sim/sil_params.h"

namespace pole_quad {
namespace sim {

class SilPilot {
 public:
  SilPilot(const SilPilotParams& params, const PlantParams& plant);
  void setTarget(const Eigen::Vector3d& position_m) { target_ = position_m; }
  const Eigen::Vector3d& target() const { return target_; }
  // Called when the pilot gets the vehicle back (and at start): he needs reaction_time_s before
  // he acts; until then nick/roll are centred and the throttle stick stays where it was.
  void takeOver(double t_s);
  // One step at t_s from the truth; dt_s > 0. Returns the pilot's sticks. During his reaction
  // time after takeOver the sticks stay where they were.
  StickCommand step(double t_s, double dt_s, const PlantState& truth, double stick_per_rad);
  // His sticks while the computer flies: nick/roll centred, throttle extern_throttle_margin
  // above hover (sil_params.h). Also where takeOver starts from.
  StickCommand handsOff(const PlantState& truth);
  const StickCommand& sticks() const { return sticks_; }

 private:
  double hoverThrottle(double battery_v) const;

  SilPilotParams p_;
  PlantParams plant_;
  Eigen::Vector3d target_ = Eigen::Vector3d(-2.0, 0.0, -1.0);
  double active_from_s_ = 0.0;
  // Lagged desired roll, pitch [rad] and throttle offset [-].
  double roll_rad_ = 0.0, pitch_rad_ = 0.0, throttle_offset_ = 0.0;
  StickCommand sticks_;
};

}  // namespace sim
}  // namespace pole_quad
