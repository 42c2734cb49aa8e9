// vehicle_frames: broadcasts the vehicle's fixed frames (camera, IMU, sonar, the paper's z-down
// frames) as static transforms from one calibration file, so every frame_id the stack stamps is
// connected to base_link. Parsing and checks are in the core (geometry/vehicle_frames.h).
//   ~frames_file (string, default $(find pole_quad)/config/vehicle_frames.yaml)
// A file that fails a check is a start-up error (exit 2, the check named on stderr).
#include <geometry_msgs/TransformStamped.h>
#include <ros/package.h>
#include <ros/ros.h>
#include <tf2_ros/static_transform_broadcaster.h>

#include <vector>

#include "pole_quad/geometry/vehicle_frames.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "vehicle_frames");
  ros::NodeHandle pnh("~");
  std::string path;
  pnh.param<std::string>("frames_file", path,
                         ros::package::getPath("pole_quad") + "/config/vehicle_frames.yaml");
  const pole_quad::geometry::VehicleFramesResult r = pole_quad::geometry::loadVehicleFrames(path);
  if (!r.ok()) {
    for (const std::string& e : r.errors)
      ROS_FATAL("vehicle_frames: %s: %s", path.c_str(), e.c_str());
    return 2;
  }
  std::vector<geometry_msgs::TransformStamped> msgs;
  const ros::Time now = ros::Time::now();  // static transforms: the stamp is not a measurement
  for (const pole_quad::geometry::MountedFrame& f : r.frames) {
    geometry_msgs::TransformStamped t;
    t.header.stamp = now;
    t.header.frame_id = f.parent;
    t.child_frame_id = f.name;
    t.transform.translation.x = f.translation_m.x();
    t.transform.translation.y = f.translation_m.y();
    t.transform.translation.z = f.translation_m.z();
    const Eigen::Quaterniond q = f.rotation();
    t.transform.rotation.w = q.w();
    t.transform.rotation.x = q.x();
    t.transform.rotation.y = q.y();
    t.transform.rotation.z = q.z();
    msgs.push_back(t);
  }
  tf2_ros::StaticTransformBroadcaster broadcaster;
  broadcaster.sendTransform(msgs);
  ROS_INFO("vehicle_frames: %zu static frames from %s", msgs.size(), path.c_str());
  ros::spin();
  return 0;
}
