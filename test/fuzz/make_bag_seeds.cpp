// Writes the seed corpus of the bag fuzz target (corpus_bag/): three small flights of every
// message type we record - uncompressed, bz2 and lz4 chunks, several chunks each - with the
// rosbag C++ API (message definitions left empty, see put()). Usage: make_bag_seeds <output
// directory>. Kept small (a 4x3 image) so that the committed seeds stay a few kilobytes and
// mutations reach every record type.
#include <geometry_msgs/PointStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <sensor_msgs/BatteryState.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/Range.h>
#include <std_msgs/String.h>

#include <boost/make_shared.hpp>
#include <cstdio>
#include <string>

#include "pole_quad/AttitudeThrustCommand.h"
#include "pole_quad/FilterState.h"
#include "pole_quad/PoleLines.h"

namespace {

// bag.write with a connection header whose message_definition is empty: the definitions (2-7
// kB per type, stored twice) would make up nearly all of a seed; readers and instantiate<T>()
// go by type and MD5 sum only.
template <typename T>
void put(rosbag::Bag* bag, const std::string& topic, const ros::Time& t, const T& msg) {
  auto header = boost::make_shared<ros::M_string>();
  (*header)["type"] = ros::message_traits::datatype<T>();
  (*header)["md5sum"] = ros::message_traits::md5sum<T>();
  (*header)["message_definition"] = "";
  (*header)["callerid"] = "/seed";
  (*header)["latching"] = "0";
  bag->write(topic, t, msg, header);
}

void writeFlight(const std::string& path, rosbag::compression::CompressionType compression) {
  rosbag::Bag bag;
  bag.open(path, rosbag::bagmode::Write);
  bag.setCompression(compression);
  bag.setChunkThreshold(768);  // several chunks in a tiny bag
  for (int k = 0; k < 2; ++k) {
    const ros::Time t(100.0 + 0.01 * k);
    std_msgs::Header h;
    h.stamp = t;
    h.seq = k;
    h.frame_id = "camera_optical";
    sensor_msgs::Image img;
    img.header = h;
    img.width = 4;
    img.height = 3;
    img.encoding = "mono8";
    img.step = 4;
    img.data.assign(12, static_cast<uint8_t>(40 * k));
    put(&bag, "camera/image_raw", t, img);
    sensor_msgs::CameraInfo info;
    info.header = h;
    info.width = 320;
    info.height = 240;
    info.distortion_model = "plumb_bob";
    info.D.assign(5, 0.0);
    info.K = {{270, 0, 160, 0, 270, 120, 0, 0, 1}};
    put(&bag, "camera/camera_info", t, info);
    pole_quad::PoleLines lines;
    lines.header = h;
    lines.status = pole_quad::PoleLines::STATUS_TRACKING;
    lines.left.alpha = 0.01;
    lines.left.beta = 140.0;
    lines.right.beta = 180.0;
    put(&bag, "pole/lines", t, lines);
    sensor_msgs::Imu imu;
    imu.header = h;
    imu.header.frame_id = "mk_body_frd";
    imu.linear_acceleration.z = -9.81;
    imu.orientation.w = 1.0;
    put(&bag, "mikrokopter/imu", t, imu);
    sensor_msgs::Range range;
    range.header = h;
    range.range = 0.6f;
    range.min_range = 0.1f;
    range.max_range = 3.0f;
    put(&bag, "mikrokopter/sonar", t, range);
    sensor_msgs::BatteryState battery;
    battery.header = h;
    battery.voltage = 11.8f;
    put(&bag, "mikrokopter/battery", t, battery);
    pole_quad::FilterState state;
    state.header = h;
    state.header.frame_id = "pole_ned";
    state.names = {"x_m", "y_m"};
    state.state = {-1.2, 0.0};
    state.covariance = {0.01, 0.0, 0.0, 0.01};
    put(&bag, "estimation/horizontal", t, state);
    pole_quad::AttitudeThrustCommand cmd;
    cmd.header = h;
    cmd.thrust = 0.5;
    cmd.valid = true;
    put(&bag, "mikrokopter/attitude_thrust_command", t, cmd);
    geometry_msgs::TransformStamped vicon;
    vicon.header = h;
    vicon.header.frame_id = "world";
    vicon.child_frame_id = "quad";
    vicon.transform.translation.x = -1.2;
    vicon.transform.rotation.w = 1.0;
    put(&bag, "vicon/quad/quad", t, vicon);
    nav_msgs::Odometry odom;
    odom.header = h;
    odom.pose.pose.orientation.w = 1.0;
    put(&bag, "odometry", t, odom);
    geometry_msgs::PointStamped sp;
    sp.header = h;
    sp.point.x = -1.2;
    put(&bag, "control/setpoint", t, sp);
    std_msgs::String mode;
    mode.data = "servoing";
    put(&bag, "control/mode", t, mode);
  }
  bag.close();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_bag_seeds <output directory>\n");
    return 2;
  }
  const std::string dir = argv[1];
  writeFlight(dir + "/flight_uncompressed.bag", rosbag::compression::Uncompressed);
  writeFlight(dir + "/flight_bz2.bag", rosbag::compression::BZ2);
  writeFlight(dir + "/flight_lz4.bag", rosbag::compression::LZ4);
  std::printf("wrote 3 seed bags to %s\n", dir.c_str());
  return 0;
}
