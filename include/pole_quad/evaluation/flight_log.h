// A recorded flight as the evaluator sees it, free of ROS types: the filters' states with
// their covariances (paper frame W, z down), Vicon marker poses in the Vicon world, the
// set-points, the tracker status and controller mode over time. The bag reader
// (src/ros_adapters/flight_bag.h) fills it; everything after it is ROS-free.
#pragma once

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace pole_quad {
namespace evaluation {

// estimation/horizontal: [x, y, vx, vy, roll, pitch] (eq. 10).
struct HorizontalSample {
  double t = 0.0;  // stamp [s]
  Eigen::Matrix<double, 6, 1> x = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 6> P = Eigen::Matrix<double, 6, 6>::Identity();
};

// estimation/altitude: [z, vz] (eq. 21), z down.
struct AltitudeSample {
  double t = 0.0;
  Eigen::Vector2d x = Eigen::Vector2d::Zero();
  Eigen::Matrix2d P = Eigen::Matrix2d::Identity();
};

// A Vicon marker pose: position and orientation of the marker frame in the Vicon world.
struct PoseSample {
  double t = 0.0;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // world <- marker
};

// Exact truth in the paper's W (simulator only): no alignment needed.
struct TruthSample {
  double t = 0.0;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();
  double roll_rad = 0.0, pitch_rad = 0.0;
  bool velocity_valid = true;  // false where the velocity could not be formed (a gap)
};

struct SetpointSample {
  double t = 0.0;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  // W, z down
};

struct VelocitySetpointSample {
  double t = 0.0;
  Eigen::Vector2d velocity_mps = Eigen::Vector2d::Zero();  // W
};

struct TrackSample {
  double t = 0.0;
  int status = 0;  // pole_quad/PoleLines: 0 lost, 1 bootstrapped, 2 tracking
};

struct ModeSample {
  double t = 0.0;
  std::string mode;  // control/mode: idle | servoing | hold_level | handed_back
};

struct FlightLog {
  std::string name;         // column title (the bag's file name)
  double start_time_s = 0;  // first message of the recording [s]
  double end_time_s = 0;    // last message [s]
  std::vector<HorizontalSample> horizontal;
  std::vector<AltitudeSample> altitude;
  std::vector<PoseSample> vicon;
  std::vector<TruthSample> ground_truth;
  std::vector<SetpointSample> setpoints;
  std::vector<VelocitySetpointSample> velocity_setpoints;
  std::vector<TrackSample> tracks;
  std::vector<ModeSample> modes;
  std::vector<std::string> notes;  // reader's messages (missing topics, refused messages)
};

}  // namespace evaluation
}  // namespace pole_quad
