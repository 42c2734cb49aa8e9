// Parameters of the software-in-the-loop world (sil_world.h): the simulated RC pilot who
// flies the vehicle whenever external control is off, the Vicon motion-capture model, and the
// fault switches. The vehicle, sensors and camera reuse the offline simulator's
// structs (plant_params.h, pole_renderer_params.h), so both simulators share one set of models.
#pragma once

#include <Eigen/Dense>

#include "pole_quad/geometry/camera_model.h"
#include "pole_quad/geometry/pole_model.h"
#include "pole_quad/mikrokopter/mikrokopter_params.h"
#include "pole_quad/sim/plant_params.h"
#include "pole_quad/sim/pole_renderer_params.h"

namespace pole_quad {
namespace sim {

// A calm human pilot holding the vehicle near its start pose from what he sees (the truth):
// a PD on position giving a tilt, a PD on height giving throttle about the hover throttle,
// both delayed by a reaction time and smoothed by a first-order hand lag. With eq. 23's own
// 0.2 s attitude rise this is a slow, well-damped loop (natural frequency about 1.4 rad/s), as
// an RC pilot hovering by eye is: under the plant's disturbance it holds 2-3 cm RMS.
struct SilPilotParams {
  double position_kp_per_s2 = 2.0;  // [m/s^2 per m] desired acceleration per metre of error
  double position_kd_per_s = 2.4;   // [m/s^2 per m/s] damping on the true velocity
  double max_tilt_rad = 0.15;       // [rad] the pilot's largest roll/pitch stick (8.6 deg)
  double height_kp_per_s2 = 2.0;    // [m/s^2 per m] vertical acceleration per metre of error
  double height_kd_per_s = 2.0;     // [m/s^2 per m/s]
  double reaction_time_s = 0.3;     // [s] after a hand-back, sticks centred (hover) this long
  double hand_lag_s = 0.15;         // [s] first-order lag of the sticks behind the PD output
  // While the computer flies, the pilot's hands are off the nick/roll sticks (centred) and his
  // throttle stick rests this far above the hover throttle [normalised thrust]: the stock
  // firmware applies min(external gas, stick), so this is the computer's climb headroom, and
  // what the vehicle gets at a hand-back until the pilot reacts.
  double extern_throttle_margin = 0.1;
};

// Vicon motion capture as the vicon_bridge driver publishes it: the pose of the marker frame
// (rigidly attached to base_link, offset by marker_in_body_m) in the Vicon world (z up), at
// rate_hz, with white noise, stamped latency_s after the instant it describes. The Vicon world
// is NOT the pole frame: the pole frame's origin sits at pole_in_vicon_m and is yawed by
// pole_yaw_in_vicon_rad about the common z-up axis (the evaluator must estimate this).
struct ViconParams {
  double rate_hz = 100.0;                                             // [Hz]
  double latency_s = 0.018;                                           // [s] stamp minus true time
  double position_sigma_m = 0.0005;                                   // [m] per axis, white
  double rotation_sigma_rad = 0.0017453;                              // [rad] per axis (0.1 deg)
  Eigen::Vector3d pole_in_vicon_m = Eigen::Vector3d(3.2, -1.5, 0.0);  // [m] pole origin in Vicon
  double pole_yaw_in_vicon_rad = 0.52359877559829887;                 // [rad] 30 deg about z
  Eigen::Vector3d marker_in_body_m = Eigen::Vector3d(0.03, -0.02, 0.06);  // [m] in base_link FLU
};

struct SilWorldParams {
  // Start in hover here (paper's W, z down) [m]: 2 m from the pole axis, 1 m high.
  Eigen::Vector3d start_position_m = Eigen::Vector3d(-2.0, 0.0, -1.0);
  double step_s = 0.001;  // [s] plant integration step (the node steps at 1 kHz)
  PlantParams plant;      // eq. 23 attitude, white disturbance, battery
  ImuModelParams imu;     // the FlightCtrl's attitude/rate/accelerometer noise
  // The FlightCtrl's angles are gyro-integrated with a slow accelerometer correction: their
  // error (imu.attitude_sigma_rad, imu.yaw_sigma_rad) wanders with this correlation time
  // instead of being white per sample. White 0.5 deg at 61 Hz would give the bridge, which
  // differentiates successive angles when the map has no gyro channels, 0.75 rad/s of rate
  // noise that no real FlightCtrl shows. [s]; <= 0 = white, as the offline simulator.
  double attitude_error_correlation_s = 2.0;
  SonarModelParams sonar;  // 20 Hz, dropouts, 2 m range
  geometry::CameraIntrinsics camera;
  geometry::PoleParams pole;
  RenderParams render = fastRender();  // fast background mode, as closed_loop_sim uses
  // How the FlightCtrl turns ExternControl units back into angles and throttle: must equal the
  // bridge's scaling (config/mikrokopter.yaml), since the firmware's is the inverse of it.
  mikrokopter::CommandScaling command;
  SilPilotParams pilot;
  ViconParams vicon;
  // The FlightCtrl's stick mixing (simulated_flight_ctrl_params.h): true, the stock firmware
  // (external nick/roll added to the pilot's sticks, thrust = min(external, stick throttle));
  // false, the external command replaces the sticks.
  bool external_adds_to_sticks = true;

  static RenderParams fastRender() {
    RenderParams r;
    r.fast_background = true;
    return r;
  }
};

}  // namespace sim
}  // namespace pole_quad
