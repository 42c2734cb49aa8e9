// The simulated vehicle: eq. 23's attitude response to stick commands on roll and pitch,
// thrust tilted into horizontal acceleration (W f = g sin(theta) for small angles, in the
// paper's frames a_x = -g sin(pitch), a_y = g sin(roll) cos(pitch)), vertical dynamics from
// thrust with a battery-dependent gain, and white acceleration noise whose effect does not
// depend on the integration step. Yaw is held at zero by its own loop, as the paper assumes.
#pragma once

#include <Eigen/Dense>
#include <random>

#include "pole_quad/sim/attitude_model.h"
#include "pole_quad/sim/plant_params.h"

namespace pole_quad {
namespace sim {

// What the flight controller receives (ExternControl, after the link).
struct StickCommand {
  double roll_stick = 0.0;   // [stick units], eq. 23's input
  double pitch_stick = 0.0;  // [stick units]
  double thrust = 0.5;       // normalised collective [0..1]
};

struct PlantState {
  double t = 0.0;
  Eigen::Vector3d position_m = Eigen::Vector3d(-1.2, 0.0, -0.6);  // W, z down
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_mps2 = Eigen::Vector3d::Zero();  // true kinematic acceleration
  double roll_rad = 0.0, pitch_rad = 0.0, yaw_rad = 0.0;
  double roll_rate_radps = 0.0, pitch_rate_radps = 0.0;
  double thrust_n = 0.0;
  double battery_v = 12.6;
};

class QuadrotorPlant {
 public:
  QuadrotorPlant(const PlantParams& params, std::uint32_t seed);
  // Starts in hover at the given position, attitude level, thrust balancing gravity.
  void reset(const Eigen::Vector3d& position_m, double t = 0.0);
  void step(double dt_s, const StickCommand& cmd);
  const PlantState& state() const { return s_; }
  const PlantParams& params() const { return params_; }
  // Stick units per radian of steady attitude (1 / eq. 23's DC gain).
  double stickPerRadian() const { return 1.0 / roll_.dcGain(); }
  double batteryVoltage(double t) const;
  // A horizontal acceleration from outside the vehicle (a shove or a gust front), W x, y
  // [m/s^2], applied from the next step until set back to zero; the accelerometer feels it.
  void setExternalAccel(const Eigen::Vector2d& a_mps2) { external_accel_ = a_mps2; }

 private:
  PlantParams params_;
  AttitudeModel roll_, pitch_;
  PlantState s_;
  Eigen::Vector2d gust_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d external_accel_ = Eigen::Vector2d::Zero();
  std::mt19937 rng_;
  std::normal_distribution<double> n01_{0.0, 1.0};
};

}  // namespace sim
}  // namespace pole_quad
