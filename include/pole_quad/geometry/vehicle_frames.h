// Where the sensors sit on the vehicle: one calibration file (config/vehicle_frames.yaml) of
// fixed frames, each a child of a named parent with a translation [m] and roll-pitch-yaw [deg]
// as URDF writes them (extrinsic x-y-z, i.e. R = Rz(yaw) Ry(pitch) Rx(roll)), so that the camera,
// IMU and sonar frames the nodelets stamp their messages with are connected to base_link.
// Parsing and every check live here, ROS-free; the vehicle_frames node only broadcasts them.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace pole_quad {
namespace geometry {

struct MountedFrame {
  std::string name, parent;
  Eigen::Vector3d translation_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d rpy_deg = Eigen::Vector3d::Zero();
  // parent_R_frame from rpy_deg.
  Eigen::Quaterniond rotation() const;
};

struct VehicleFramesResult {
  std::vector<MountedFrame> frames;
  std::vector<std::string> errors;  // empty: the file is usable
  bool ok() const { return errors.empty(); }
};

// The YAML text: `frames:` a list of {name, parent, xyz: [3], rpy_deg: [3]}. Refused, each with
// its own message: a missing or empty name or parent, a name used twice, a frame its own parent
// or in a cycle, xyz/rpy_deg not three finite numbers, a translation over 5 m (a unit slip:
// millimetres typed as metres). Frames need not reach a common root: a parent the file does not
// define (base_link, pole) is published by someone else.
VehicleFramesResult parseVehicleFrames(const std::string& yaml_text);
VehicleFramesResult loadVehicleFrames(const std::string& path);

// The chain of frames from `frame` up to the first one the file does not define (its root, e.g.
// base_link), `frame` first. Empty when `frame` is not in the list.
std::vector<std::string> chainToRoot(const std::vector<MountedFrame>& frames,
                                     const std::string& frame);

}  // namespace geometry
}  // namespace pole_quad
