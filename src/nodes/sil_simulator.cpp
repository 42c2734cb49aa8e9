// Software-in-the-loop simulator (launch/sim.launch): one node that IS the vehicle's sensors
// and flight controller for the unchanged onboard stack. A ROS shell around the core's
// sim::SilWorld (plant, IMU, sonar, camera, RC pilot, Vicon) and, with ~autopilot mikrokopter
// (the default), sim::SimulatedFlightCtrl on a pseudo-terminal (sim::SilPtyLink) that the
// MikroKopter bridge opens as its serial port; with ~autopilot mavlink,
// sim::SimulatedMavlinkAutopilot (a PX4) that the MAVLink bridge reaches over UDP on loopback
// (~mavlink_link udp: ~mavlink_udp_port ours, ~mavlink_bridge_port the bridge's) or on the same
// kind of pseudo-terminal (~mavlink_link pty, at ~link_path). Stepped at ~tick_s (1 kHz) in real
// time on the steady clock.
//
// Topics (node namespace unless ~):
//   pub camera/image_raw + camera/camera_info (image_transport; mono8, ~frame_id, stamp = the
//       frame's exposure instant; intrinsics from ~camera_info_url, the driver's calibration)
//   pub /vicon/<~vicon_subject>/<~vicon_segment> (geometry_msgs/TransformStamped, frame
//       vicon_world -> vicon/<subject>/<segment>, stamp lagging the pose by the latency)
//   pub sim/ground_truth (nav_msgs/Odometry, pole -> base_link, REP-103, exact)
//   pub /diagnostics; sub ~inject_fault (std_msgs/String, one command per message):
//     blank_camera S | occlude S | drop_frames FRACTION | delay_frames MAX_S |
//     corrupt_serial FRACTION | disconnect S | imu_absurd N | garbage N | bad_crc N |
//     truncated N | hang S | imu_spike N | freeze_camera S | freeze_imu S |
//     distractor_edge S | rc_takeover S | rc_mode_switch S | drift_blackout S (fractions and
//     delays 0 = off). With ~autopilot mavlink: disconnect S drops the link both ways (UDP) or
//     closes the PTY, rc_mode_switch S (= rc_takeover S) takes OFFBOARD away, bad_crc N and
//     garbage N act on the autopilot's frames; corrupt_serial, truncated and hang are refused.
#include <camera_info_manager/camera_info_manager.h>
#include <cv_bridge/cv_bridge.h>
#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/TransformStamped.h>
#include <image_transport/image_transport.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <std_msgs/String.h>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <deque>
#include <memory>
#include <mutex>
#include <thread>

#include "pole_quad/geometry/lens_model.h"
#include "pole_quad/sim/fault_command.h"
#include "pole_quad/sim/sil_pty_link.h"
#include "pole_quad/sim/sil_world.h"
#include "pole_quad/sim/simulated_flight_ctrl.h"
#include "pole_quad/sim/simulated_mavlink_autopilot.h"
#include "ros_adapters/calibration_url_ros.h"
#include "ros_adapters/mikrokopter_params_ros.h"
#include "ros_adapters/ros_conventions.h"

namespace {

namespace mk = pole_quad::mikrokopter;
namespace sim = pole_quad::sim;
using Clock = std::chrono::steady_clock;

Eigen::Vector3d readVector(const ros::NodeHandle& pnh, const std::string& name,
                           const Eigen::Vector3d& def) {
  Eigen::Vector3d v = def;
  pnh.param(name + "/x", v.x(), v.x());
  pnh.param(name + "/y", v.y(), v.y());
  pnh.param(name + "/z", v.z(), v.z());
  return v;
}

// The MAVLink autopilot's UDP end on loopback: bound to our port, every message one datagram to
// the bridge's port; non-blocking.
class UdpLink {
 public:
  ~UdpLink() { close(); }
  bool open(int local_port, int remote_port, std::string* error) {
    fd_ = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<uint16_t>(local_port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (fd_ < 0 || ::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof(a)) != 0 ||
        ::fcntl(fd_, F_SETFL, O_NONBLOCK) != 0) {
      *error = "UDP 127.0.0.1:" + std::to_string(local_port) + ": " + std::strerror(errno);
      close();
      return false;
    }
    remote_.sin_family = AF_INET;
    remote_.sin_port = htons(static_cast<uint16_t>(remote_port));
    remote_.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    return true;
  }
  void close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }
  // One datagram (0: none waiting).
  std::size_t read(uint8_t* buf, std::size_t capacity) {
    const ssize_t n = fd_ >= 0 ? ::recv(fd_, buf, capacity, 0) : -1;
    return n > 0 ? static_cast<std::size_t>(n) : 0;
  }
  void send(const std::vector<uint8_t>& m) {
    // ECONNREFUSED while the bridge is not up yet: nothing to do, the next one tries again.
    if (fd_ >= 0 && ::sendto(fd_, m.data(), m.size(), 0, reinterpret_cast<sockaddr*>(&remote_),
                             sizeof(remote_)) < 0) {
      ++send_errors;
    }
  }
  uint64_t send_errors = 0;

 private:
  int fd_ = -1;
  sockaddr_in remote_{};
};

struct PendingImage {
  double release_s = 0.0;
  sensor_msgs::ImagePtr image;
};

class SilSimulator {
 public:
  SilSimulator(ros::NodeHandle& nh, ros::NodeHandle& pnh) : nh_(nh), pnh_(pnh), it_(nh) {}

  // Reads the parameters and builds the world; false (with the reason logged) if one is wrong.
  bool init() {
    sim::SilWorldParams wp;
    int seed = 1;
    pnh_.param("seed", seed, seed);
    pnh_.param("tick_s", tick_s_, tick_s_);
    pnh_.param("camera_rate_hz", camera_rate_hz_, camera_rate_hz_);
    pnh_.param("truth_rate_hz", truth_rate_hz_, truth_rate_hz_);
    pnh_.param<std::string>("frame_id", frame_id_, "camera_optical");
    if (!(tick_s_ > 0.0 && tick_s_ <= 0.01) || !(camera_rate_hz_ > 0.0 && camera_rate_hz_ <= 500) ||
        !(truth_rate_hz_ > 0.0)) {
      ROS_FATAL(
          "sil_simulator: ~tick_s (%g, want (0, 0.01]), ~camera_rate_hz (%g, want (0, 500])"
          " or ~truth_rate_hz (%g, want > 0) out of range",
          tick_s_, camera_rate_hz_, truth_rate_hz_);
      return false;
    }
    // Start pose in the pole frame (REP-103: y left, z = height) -> the paper's W (z down).
    double sx = -2.0, sy = 0.0, sh = 1.0;
    pnh_.param("start_x_m", sx, sx);
    pnh_.param("start_y_m", sy, sy);
    pnh_.param("start_height_m", sh, sh);
    if (!(std::hypot(sx, sy) > 0.3) || !(sh > 0.1 && sh < 1.9)) {
      ROS_FATAL(
          "sil_simulator: start pose (%g, %g, height %g) refused: want > 0.3 m from the pole"
          " axis and a height in (0.1, 1.9) m (the sonar reaches 2 m)",
          sx, sy, sh);
      return false;
    }
    wp.start_position_m = pole_quad::ros_conventions::vectorToPaper(Eigen::Vector3d(sx, sy, sh));

    // The camera: the calibration the driver would publish (the tracker and the EKF take it from
    // camera/camera_info, as on the vehicle).
    std::string url, name;
    pnh_.param<std::string>("camera_info_url", url,
                            "package://pole_quad/config/camera_ps3eye_320x240.yaml");
    pnh_.param<std::string>("camera_name", name, "ps3eye");
    ros::NodeHandle cam_nh(nh_, "camera");
    cinfo_ = std::make_unique<camera_info_manager::CameraInfoManager>(cam_nh, name, url);
    // Its parser aborts on some malformed matrices: check the file's shapes first.
    const std::vector<std::string> shape =
        pole_quad::nodelets_ros::calibrationUrlErrors(*cinfo_, url, name);
    for (const std::string& e : shape) ROS_FATAL("sil_simulator: %s", e.c_str());
    if (!shape.empty()) return false;
    if (!cinfo_->isCalibrated()) {
      ROS_FATAL("sil_simulator: ~camera_info_url '%s' gives no calibration", url.c_str());
      return false;
    }
    info_ = cinfo_->getCameraInfo();
    // K and D: a calibration with distortion renders that lens (sim::LensPostProcess), and the
    // same camera_info goes out with every frame.
    const std::string camera_error = pole_quad::geometry::cameraFromCalibration(
        info_.K.data(), info_.D, info_.distortion_model, static_cast<int>(info_.width),
        static_cast<int>(info_.height), &wp.camera);
    if (!camera_error.empty()) {
      ROS_FATAL("sil_simulator: camera calibration from '%s': %s", url.c_str(),
                camera_error.c_str());
      return false;
    }
    pnh_.param("pole_diameter_m", wp.pole.diameter_m, wp.pole.diameter_m);
    if (!(wp.pole.diameter_m > 0.0)) {
      ROS_FATAL("sil_simulator: ~pole_diameter_m = %g, must be > 0", wp.pole.diameter_m);
      return false;
    }
    pnh_.param("render/noise_sigma_grey", wp.render.noise_sigma_grey, wp.render.noise_sigma_grey);
    pnh_.param("plant/accel_noise_density", wp.plant.accel_noise_density,
               wp.plant.accel_noise_density);
    pnh_.param("plant/gust_sigma_mps2", wp.plant.gust_sigma_mps2, wp.plant.gust_sigma_mps2);
    pnh_.param("pilot/reaction_time_s", wp.pilot.reaction_time_s, wp.pilot.reaction_time_s);
    pnh_.param("pilot/extern_throttle_margin", wp.pilot.extern_throttle_margin,
               wp.pilot.extern_throttle_margin);

    // Vicon.
    sim::ViconParams& v = wp.vicon;
    pnh_.param("vicon/rate_hz", v.rate_hz, v.rate_hz);
    pnh_.param("vicon/latency_s", v.latency_s, v.latency_s);
    pnh_.param("vicon/position_sigma_m", v.position_sigma_m, v.position_sigma_m);
    double rot_deg = v.rotation_sigma_rad * 180.0 / M_PI,
           yaw_deg = v.pole_yaw_in_vicon_rad * 180.0 / M_PI;
    pnh_.param("vicon/rotation_sigma_deg", rot_deg, rot_deg);
    pnh_.param("vicon/pole_yaw_in_vicon_deg", yaw_deg, yaw_deg);
    v.rotation_sigma_rad = rot_deg * M_PI / 180.0;
    v.pole_yaw_in_vicon_rad = yaw_deg * M_PI / 180.0;
    v.pole_in_vicon_m = readVector(pnh_, "vicon/pole_in_vicon_m", v.pole_in_vicon_m);
    v.marker_in_body_m = readVector(pnh_, "vicon/marker_in_body_m", v.marker_in_body_m);
    std::string subject = "pole_quad", segment = "pole_quad";
    pnh_.param("vicon/subject", subject, subject);
    pnh_.param("vicon/segment", segment, segment);
    vicon_child_ = "vicon/" + subject + "/" + segment;
    if (!(v.rate_hz > 0.0) || !(v.latency_s >= 0.0)) {
      ROS_FATAL("sil_simulator: ~vicon/rate_hz (%g) must be > 0, ~vicon/latency_s (%g) >= 0",
                v.rate_hz, v.latency_s);
      return false;
    }

    // The FlightCtrl: the same Analog map and command scaling as the bridge (mikrokopter.yaml).
    sim::SimulatedFlightCtrlParams fp;
    pnh_.param("baud", fp.baud, fp.baud);
    pnh_.param("extern_timeout_s", fp.extern_timeout_s, fp.extern_timeout_s);
    pnh_.param("debug_subscription_s", fp.debug_subscription_s, fp.debug_subscription_s);
    pnh_.param("extern_timeout_any_frame", fp.extern_timeout_any_frame,
               fp.extern_timeout_any_frame);
    pnh_.param("external_adds_to_sticks", fp.external_adds_to_sticks, fp.external_adds_to_sticks);
    wp.external_adds_to_sticks = fp.external_adds_to_sticks;
    if (!(fp.extern_timeout_s > 0.0)) {
      ROS_FATAL("sil_simulator: ~extern_timeout_s = %g, must be > 0", fp.extern_timeout_s);
      return false;
    }
    fp.seed = static_cast<uint64_t>(seed);
    fp.analog = pole_quad::mikrokopter_ros::loadAnalogMap(pnh_);
    wp.command = pole_quad::mikrokopter_ros::loadCommandScaling(pnh_);

    pnh_.param<std::string>("autopilot", autopilot_, "mikrokopter");
    if (autopilot_ != "mikrokopter" && autopilot_ != "mavlink") {
      ROS_FATAL("sil_simulator: ~autopilot '%s' is neither mikrokopter nor mavlink",
                autopilot_.c_str());
      return false;
    }
    world_ = std::make_unique<sim::SilWorld>(wp, static_cast<std::uint32_t>(seed));
    std::string link_path;
    pnh_.param<std::string>("link_path", link_path, "/tmp/pole_quad_mk_sim_tty");
    if (autopilot_ == "mikrokopter") {
      fc_ = std::make_unique<sim::SimulatedFlightCtrl>(fp);
      fc_->setCommandHandler([this](const mk::ExternControl& e, double t) {
        world_->setExternControl(e);
        ++commands_;
        if (e.valid()) last_command_t_ = t;
      });
      fc_->setSampleSource([this](double) { return world_->flightCtrlSample(); });
    } else if (!initMavlink()) {
      return false;
    }
    if (!udp_) {
      pty_ = std::make_unique<sim::SilPtyLink>(link_path);
      if (!pty_->open()) {
        ROS_FATAL("sil_simulator: %s", pty_->error().c_str());
        return false;
      }
      pnh_.setParam("slave_path", pty_->slavePath());
    }
    // The Vicon world -> pole transform, for tools and tests that check against it (the
    // evaluator is meant to estimate it, not read it).
    const Eigen::Isometry3d vp = world_->vicon().viconFromPole();
    const Eigen::Quaterniond q(vp.linear());
    pnh_.setParam("truth/vicon_from_pole",
                  std::vector<double>{vp.translation().x(), vp.translation().y(),
                                      vp.translation().z(), q.x(), q.y(), q.z(), q.w()});

    camera_pub_ = it_.advertiseCamera("camera/image_raw", 4);
    vicon_pub_ = nh_.advertise<geometry_msgs::TransformStamped>("/" + vicon_child_, 20);
    truth_pub_ = nh_.advertise<nav_msgs::Odometry>("sim/ground_truth", 20);
    fault_sub_ = pnh_.subscribe("inject_fault", 20, &SilSimulator::faultCallback, this);

    diag_.setHardwareID("sil_simulator");  // period: ~diagnostic_period (diagnostic_updater's)
    diag_.add("sil_simulator", this, &SilSimulator::diagnose);

    const std::string where = udp_ ? "UDP 127.0.0.1:" + std::to_string(udp_port_) +
                                         " -> bridge port " + std::to_string(bridge_port_)
                                   : pty_->slavePath() + " (link " + link_path + ")";
    ROS_INFO(
        "sil_simulator: %s on %s, camera %dx%d at %.0f Hz, start (%.2f, %.2f) m, height %.2f m,"
        " seed %d",
        fc_ ? "FlightCtrl" : "MAVLink autopilot (PX4)", where.c_str(), wp.camera.width,
        wp.camera.height, camera_rate_hz_, sx, sy, sh, seed);
    return true;
  }

  // ~autopilot mavlink: the simulated PX4 and its link.
  bool initMavlink() {
    sim::SimulatedMavlinkAutopilotParams ap;
    std::string link = "udp";
    pnh_.param<std::string>("mavlink_link", link, link);
    pnh_.param("mavlink_udp_port", udp_port_, udp_port_);
    pnh_.param("mavlink_bridge_port", bridge_port_, bridge_port_);
    pnh_.param("mavlink/offboard_loss_timeout_s", ap.offboard_loss_timeout_s,
               ap.offboard_loss_timeout_s);
    pnh_.param("mavlink/offboard_stream_min_s", ap.offboard_stream_min_s, ap.offboard_stream_min_s);
    pnh_.param("mavlink/boot_offset_s", ap.boot_offset_s, ap.boot_offset_s);
    if (link != "udp" && link != "pty") {
      ROS_FATAL("sil_simulator: ~mavlink_link '%s' is neither udp nor pty", link.c_str());
      return false;
    }
    if (!(ap.offboard_loss_timeout_s > 0.0) || !(ap.offboard_stream_min_s >= 0.0) ||
        !(ap.boot_offset_s >= 0.0)) {
      ROS_FATAL(
          "sil_simulator: ~mavlink/offboard_loss_timeout_s (%g, want > 0),"
          " ~mavlink/offboard_stream_min_s (%g) or ~mavlink/boot_offset_s (%g, want >= 0) out of"
          " range",
          ap.offboard_loss_timeout_s, ap.offboard_stream_min_s, ap.boot_offset_s);
      return false;
    }
    mav_ = std::make_unique<sim::SimulatedMavlinkAutopilot>(world_.get(), ap);
    if (link == "pty") return true;
    if (udp_port_ < 1 || udp_port_ > 65535 || bridge_port_ < 1 || bridge_port_ > 65535 ||
        udp_port_ == bridge_port_) {
      ROS_FATAL(
          "sil_simulator: ~mavlink_udp_port %d and ~mavlink_bridge_port %d: want two"
          " different ports in [1, 65535]",
          udp_port_, bridge_port_);
      return false;
    }
    udp_ = std::make_unique<UdpLink>();
    std::string error;
    if (!udp_->open(udp_port_, bridge_port_, &error)) {
      ROS_FATAL("sil_simulator: %s", error.c_str());
      return false;
    }
    return true;
  }

  void run() {
    const auto tick =
        std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(tick_s_));
    start_ = Clock::now();
    ros_start_ = ros::Time::now();
    Clock::time_point next = start_;
    std::vector<uint8_t> rx(4096);
    std::string tx;
    double next_frame_s = 0.0, next_truth_s = 0.0, last_release_s = 0.0;
    while (ros::ok()) {
      next += tick;
      std::this_thread::sleep_until(next);
      const Clock::time_point now = Clock::now();
      if (now - next > 5 * tick) {
        ++late_ticks_;
        next = now;  // do not try to catch up in a burst: the world integrates the gap
      }
      const double t = std::chrono::duration<double>(now - start_).count();
      std::vector<sensor_msgs::ImagePtr> images;
      std::vector<geometry_msgs::TransformStamped> vicon;
      nav_msgs::Odometry truth;
      bool publish_truth = false;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        t_ = t;
        if (pty_ && !pty_->isOpen() && reopen_at_s_ >= 0.0 && t >= reopen_at_s_) {
          reopen_at_s_ = -1.0;
          if (pty_->open()) {
            if (fc_) fc_->resetLink();
            if (mav_) mav_->resetLink();
            pnh_.setParam("slave_path", pty_->slavePath());
            ROS_WARN("sil_simulator: serial link back on %s", pty_->slavePath().c_str());
          } else {
            ROS_ERROR("sil_simulator: %s; retrying in 0.5 s", pty_->error().c_str());
            reopen_at_s_ = t + 0.5;
          }
        }
        const std::uint64_t hand_backs = world_->stats().hand_backs;
        if (fc_) {
          const std::size_t n = pty_->read(rx.data(), rx.size());
          if (n > 0) fc_->receive(rx.data(), n, t);
          // The firmware reads the pilot's external-control switch from the RC receiver.
          fc_->setRcSwitch(world_->rcSwitchOn());
          world_->step(t, fc_->externalActive());
        } else {
          stepMavlink(t, &rx);  // steps the world too
        }
        if (world_->stats().hand_backs != hand_backs) {
          last_hand_back_t_ = t;
          hand_back_latency_s_ = last_command_t_ >= 0.0 ? t - last_command_t_ : -1.0;
        }
        if (fc_) {
          tx.clear();
          fc_->step(t, tx);
          pty_->write(tx);
        }

        if (t + 1e-9 >= next_frame_s) {
          // A hardware-timed camera: after a stall of this process the frames that fell due
          // are caught up, one per tick, so the rate holds on a loaded machine; only a stall
          // longer than 0.1 s loses frames.
          next_frame_s += 1.0 / camera_rate_hz_;
          if (next_frame_s < t - 0.1) next_frame_s = t + 1.0 / camera_rate_hz_;
          renderFrame(t, &last_release_s);
        }
        while (!pending_.empty() && pending_.front().release_s <= t) {
          images.push_back(pending_.front().image);
          pending_.pop_front();
        }
        sim::ViconPose vp;
        while (world_->pollVicon(&vp)) vicon.push_back(viconMsg(vp));
        if (t + 1e-9 >= next_truth_s) {
          next_truth_s += 1.0 / truth_rate_hz_;
          if (next_truth_s < t - 0.1) next_truth_s = t + 1.0 / truth_rate_hz_;
          truth = truthMsg();
          publish_truth = true;
        }
      }
      for (const auto& im : images) {
        sensor_msgs::CameraInfoPtr info(new sensor_msgs::CameraInfo(info_));
        info->header = im->header;
        camera_pub_.publish(im, info);
        ++images_published_;
      }
      for (const auto& m : vicon) {
        vicon_pub_.publish(m);
        ++vicon_published_;
      }
      if (publish_truth) truth_pub_.publish(truth);
      diag_.update();
    }
  }

 private:
  ros::Time rosTime(double t_s) const { return ros_start_ + ros::Duration(t_s); }

  // Called with mutex_ held: the MAVLink link's bytes in, the autopilot (and the world) to t,
  // its messages out. While a disconnect fault holds the UDP link down both directions drop.
  void stepMavlink(double t, std::vector<uint8_t>* rx) {
    const bool down = t < link_down_until_s_;
    if (udp_) {
      for (;;) {
        const std::size_t n = udp_->read(rx->data(), rx->size());
        if (n == 0) break;
        if (down) {
          ++datagrams_dropped_;
        } else {
          mav_->receive(rx->data(), n, t);
        }
      }
    } else {
      const std::size_t n = pty_->read(rx->data(), rx->size());
      if (n > 0) mav_->receive(rx->data(), n, t);
    }
    mav_out_.clear();
    mav_->step(t, &mav_out_);
    last_command_t_ = mav_->lastSetpointS();
    if (udp_) {
      for (const auto& m : mav_out_) {
        if (down) {
          ++datagrams_dropped_;
        } else {
          udp_->send(m);
        }
      }
    } else {
      std::string bytes;
      for (const auto& m : mav_out_) bytes.append(m.begin(), m.end());
      pty_->write(bytes);
    }
  }

  // Called with mutex_ held, at the exposure instant t.
  void renderFrame(double t, double* last_release_s) {
    sim::SilImage f = world_->renderImage();
    if (world_->drawFrameDropped()) return;
    std_msgs::Header h;
    h.stamp = rosTime(f.stamp_s);
    h.frame_id = frame_id_;
    PendingImage p;
    p.image = cv_bridge::CvImage(h, "mono8", f.image).toImageMsg();
    // A random transfer delay, but first in first out (a USB camera does not reorder frames).
    p.release_s = std::max(t + world_->drawFrameDelayS(), *last_release_s);
    *last_release_s = p.release_s;
    pending_.push_back(p);
    if (pending_.size() > 100) pending_.pop_front();
  }

  geometry_msgs::TransformStamped viconMsg(const sim::ViconPose& vp) const {
    geometry_msgs::TransformStamped m;
    m.header.stamp = rosTime(vp.stamp_s);
    m.header.frame_id = "vicon_world";
    m.child_frame_id = vicon_child_;
    const Eigen::Quaterniond q(vp.vicon_from_marker.linear());
    m.transform.translation.x = vp.vicon_from_marker.translation().x();
    m.transform.translation.y = vp.vicon_from_marker.translation().y();
    m.transform.translation.z = vp.vicon_from_marker.translation().z();
    m.transform.rotation.x = q.x();
    m.transform.rotation.y = q.y();
    m.transform.rotation.z = q.z();
    m.transform.rotation.w = q.w();
    return m;
  }

  nav_msgs::Odometry truthMsg() const {
    const sim::PlantState& s = world_->truth();
    pole_quad::ros_conventions::PaperPose p;
    p.position_m = s.position_m;
    p.velocity_mps = s.velocity_mps;
    p.attitude_rad = Eigen::Vector3d(s.roll_rad, s.pitch_rad, s.yaw_rad);
    p.position_cov.setZero();
    p.velocity_cov.setZero();
    p.attitude_var.setZero();
    nav_msgs::Odometry o;
    o.header.stamp = rosTime(s.t);
    o.header.frame_id = "pole";
    o.child_frame_id = "base_link";
    pole_quad::ros_conventions::fillOdometry(p, &o);
    return o;
  }

  void faultCallback(const std_msgs::String::ConstPtr& msg) {
    const sim::FaultParse p = sim::parseFaultCommand(msg->data);
    if (!p.ok) {
      ROS_ERROR("sil_simulator: %s", p.error.c_str());
      std::lock_guard<std::mutex> lock(mutex_);
      ++faults_refused_;
      return;
    }
    const double value = p.command.value;
    const int n = static_cast<int>(p.command.count);
    std::lock_guard<std::mutex> lock(mutex_);
    const sim::FaultKind k = p.command.kind;
    if (!fc_ && (k == sim::FaultKind::kCorruptSerial || k == sim::FaultKind::kTruncated ||
                 k == sim::FaultKind::kHang)) {
      ROS_ERROR(
          "sil_simulator: fault '%s' refused: the MikroKopter FlightCtrl's, not simulated"
          " by the MAVLink autopilot",
          msg->data.c_str());
      ++faults_refused_;
      return;
    }
    switch (k) {
      case sim::FaultKind::kBlankCamera:
        world_->blankCamera(value);
        break;
      case sim::FaultKind::kOcclude:
        world_->occludePole(value);
        break;
      case sim::FaultKind::kDropFrames:
        world_->setFrameDropFraction(value);
        break;
      case sim::FaultKind::kDelayFrames:
        world_->setFrameDelayMax(value);
        break;
      case sim::FaultKind::kCorruptSerial:
        fc_->setByteCorruption(value);
        break;
      case sim::FaultKind::kDisconnect:
        if (udp_) {
          link_down_until_s_ = t_ + value;
        } else {
          pty_->close();
          reopen_at_s_ = t_ + value;
        }
        break;
      case sim::FaultKind::kImuAbsurd:
        world_->injectAbsurdImu(n);
        break;
      case sim::FaultKind::kImuSpike:
        world_->injectImuSpike(n);
        break;
      case sim::FaultKind::kGarbage:
        if (fc_) {
          fc_->injectGarbage(static_cast<std::size_t>(p.command.count));
        } else {
          mav_->injectGarbage(static_cast<std::size_t>(p.command.count));
        }
        break;
      case sim::FaultKind::kBadCrc:
        if (fc_) {
          fc_->injectBadCrc(n);
        } else {
          mav_->injectBadCrc(n);
        }
        break;
      case sim::FaultKind::kTruncated:
        fc_->injectTruncated(n);
        break;
      case sim::FaultKind::kHang:
        fc_->hang(t_ + value);
        break;
      case sim::FaultKind::kFreezeCamera:
        world_->freezeCamera(value);
        break;
      case sim::FaultKind::kFreezeImu:
        world_->freezeImu(value);
        break;
      case sim::FaultKind::kDistractor:
        world_->showDistractor(value);
        break;
      case sim::FaultKind::kRcTakeover:
      case sim::FaultKind::kRcModeSwitch:
        // The MikroKopter's external-control switch, or PX4's mode switch out of OFFBOARD
        // (SimulatedMavlinkAutopilot reads the same RC switch).
        world_->rcTakeover(value);
        break;
      case sim::FaultKind::kDriftBlackout:
        world_->driftBlackout(sim::kDriftBlackoutSpeedMps, value);
        break;
      case sim::FaultKind::kFcAttitudeBias:
        world_->setFcAttitudeBias(value * M_PI / 180.0, p.command.value2 * M_PI / 180.0);
        break;
    }
    ++faults_injected_;
    last_fault_ = msg->data;
    last_fault_t_ = t_;
    ROS_WARN("sil_simulator: fault injected at t = %.3f s: '%s'", t_, msg->data.c_str());
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& st) {
    std::lock_guard<std::mutex> lock(mutex_);
    const double span = t_ - diag_t_;
    auto rate = [span](uint64_t now, uint64_t before) {
      return span > 0.0 ? static_cast<double>(now - before) / span : 0.0;
    };
    const sim::SilWorldStats& w = world_->stats();
    const sim::SimulatedFlightCtrlStats f = fc_ ? fc_->stats() : sim::SimulatedFlightCtrlStats();
    const bool external = fc_ ? fc_->externalActive() : world_->externalActive();
    st.add("autopilot", autopilot_);
    st.add("sim_time_s", t_);
    st.add("step_rate_hz", rate(w.steps, diag_steps_));
    st.add("late_ticks", late_ticks_);
    st.add("camera_rate_hz", rate(images_published_, diag_images_));
    st.add("vicon_rate_hz", rate(vicon_published_, diag_vicon_));
    st.add("external_control_active", external);
    st.add("hand_backs_to_pilot", w.hand_backs);
    if (fc_) {
      st.add("debug_frame_rate_hz", rate(f.debug_frames_sent, diag_d_));
      st.add("commands_received", f.commands_received);
      // The firmware's own state, for tests that assert what the FlightCtrl did, not only what
      // the stack believed.
      st.add("fc_rc_switch", fc_->rcSwitch());
      st.add("fc_watchdog_age_s", fc_->watchdogAgeS(t_));
      st.add("fc_extern_timeout_s", fc_->params().extern_timeout_s);
      st.add("serial_link", pty_->isOpen() ? (pty_->peerSeen() ? "open, bridge talking"
                                                               : "open, "
                                                                 "silent")
                                           : "closed (fault disconnect)");
      st.add("serial_opens", pty_->opens());
      st.add("fc_rx_rejected_frames", fc_->rxStats().totalRejectedFrames());
    } else {
      // The autopilot's own state (PX4's main mode, its failsafes), whatever the bridge believed.
      const sim::SimulatedMavlinkAutopilotStats& a = mav_->stats();
      st.add("px4_main_mode", mav_->mainMode());
      st.add("offboard", mav_->offboard());
      st.add("imu_rate_hz", rate(a.imu_sent, diag_d_));
      st.add("setpoints_received", a.setpoints_received);
      st.add("setpoint_stream_start_t_s", mav_->streamStartS());
      st.add("offboard_entry_t_s", mav_->lastOffboardEntryS());
      st.add("mode_requests", a.mode_requests);
      st.add("offboard_refused", a.offboard_refused);
      st.add("offboard_entries", a.offboard_entries);
      st.add("offboard_loss_failsafes", a.offboard_loss_failsafes);
      st.add("rc_mode_switch_hand_backs", a.rc_mode_switch_hand_backs);
      st.add("mode_hand_backs", a.mode_hand_backs);
      st.add("stream_restarts", a.stream_restarts);
      st.add("interval_requests", a.interval_requests);
      st.add("timesync_answered", a.timesync_answered);
      st.add("mavlink_frames_received", a.frames_received);
      st.add("mavlink_rejected_bad_crc", a.rejected_bad_crc);
      st.add("mavlink_rejected_unknown_id", a.rejected_unknown_id);
      st.add("mavlink_rejected_bad_value", a.rejected_bad_value);
      st.add("mavlink_not_for_us", a.not_for_us);
      const bool up = udp_ ? t_ >= link_down_until_s_ : pty_->isOpen();
      st.add("mavlink_link",
             std::string(udp_ ? "udp " : "pty ") + (up ? "up" : "down (fault disconnect)"));
      if (udp_) {
        st.add("datagrams_dropped", datagrams_dropped_);
        st.add("udp_send_errors", udp_->send_errors);
      } else {
        st.add("serial_opens", pty_->opens());
      }
    }
    st.add("fc_last_command_t_s", last_command_t_);
    st.add("fc_last_hand_back_t_s", last_hand_back_t_);
    st.add("fc_hand_back_after_last_command_s", hand_back_latency_s_);
    st.add("rc_takeovers", w.rc_takeovers);
    st.add("images_frozen", w.images_frozen);
    st.add("images_distracted", w.images_distracted);
    st.add("imu_frozen_samples", w.imu_frozen_samples);
    st.add("drift_blackouts", w.drift_blackouts);
    st.add("drift_onset_t_s", world_->driftOnsetTime());
    st.add("drift_onset_distance_m", world_->driftOnsetDistance());
    st.add("drift_onset_speed_mps", world_->driftOnsetSpeed());
    st.add("images_blanked", w.images_blanked);
    st.add("images_occluded", w.images_occluded);
    st.add("frames_dropped", w.frames_dropped);
    st.add("frames_delayed", w.frames_delayed);
    st.add("absurd_imu_samples", w.absurd_samples);
    st.add("spike_imu_samples", w.spike_samples);
    st.add("corrupted_bytes_sent", f.corrupted_bytes_sent);
    st.add("garbage_bytes_sent", fc_ ? f.garbage_bytes_sent : mav_->stats().garbage_bytes_sent);
    st.add("bad_crc_frames_sent", fc_ ? f.bad_crc_frames_sent : mav_->stats().bad_crc_frames_sent);
    st.add("truncated_frames_sent", f.truncated_frames_sent);
    st.add("faults_injected", faults_injected_);
    st.add("faults_refused", faults_refused_);
    st.add("last_fault", last_fault_.empty()
                             ? "none"
                             : last_fault_ + " at t = " + std::to_string(last_fault_t_) + " s");
    const sim::PlantState& s = world_->truth();
    st.add("truth_distance_to_pole_m", s.position_m.head<2>().norm());
    st.add("truth_height_m", -s.position_m.z());
    std::string active;
    if (world_->cameraBlanked()) active += "blank_camera ";
    if (world_->poleOccluded()) active += "occlude ";
    if (world_->frameDropFraction() > 0.0) active += "drop_frames ";
    if (world_->frameDelayMaxS() > 0.0) active += "delay_frames ";
    if (fc_ && fc_->byteCorruption() > 0.0) active += "corrupt_serial ";
    if ((pty_ && !pty_->isOpen()) || (udp_ && t_ < link_down_until_s_)) active += "disconnect ";
    if (world_->absurdImuPending() > 0) active += "imu_absurd ";
    if (world_->imuSpikePending() > 0) active += "imu_spike ";
    if (world_->cameraFrozen()) active += "freeze_camera ";
    if (world_->imuFrozen()) active += "freeze_imu ";
    if (world_->distractorShown()) active += "distractor_edge ";
    if (!world_->rcSwitchOn()) active += "rc_takeover ";
    if (world_->driftShoving()) active += "drift_blackout ";
    if (!world_->fcAttitudeBias().isZero()) active += "fc_attitude_bias ";
    st.add("faults_active", active.empty() ? "none" : active);
    st.add("ground_contacts", w.ground_contacts);
    if (world_->onGround()) {
      st.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "vehicle on the ground (crashed)");
    } else if (!active.empty()) {
      st.summary(diagnostic_msgs::DiagnosticStatus::WARN, "faults active: " + active);
    } else {
      st.summary(diagnostic_msgs::DiagnosticStatus::OK,
                 external ? "flying, external control" : "flying, RC pilot");
    }
    diag_t_ = t_;
    diag_steps_ = w.steps;
    diag_images_ = images_published_;
    diag_vicon_ = vicon_published_;
    diag_d_ = fc_ ? f.debug_frames_sent : mav_->stats().imu_sent;
  }

  ros::NodeHandle nh_, pnh_;
  image_transport::ImageTransport it_;
  image_transport::CameraPublisher camera_pub_;
  ros::Publisher vicon_pub_, truth_pub_;
  ros::Subscriber fault_sub_;
  diagnostic_updater::Updater diag_;
  std::unique_ptr<camera_info_manager::CameraInfoManager> cinfo_;
  sensor_msgs::CameraInfo info_;
  std::unique_ptr<sim::SilWorld> world_;
  std::unique_ptr<sim::SimulatedFlightCtrl> fc_;
  std::unique_ptr<sim::SilPtyLink>
      pty_;  // the FlightCtrl's, or the autopilot's with mavlink_link pty
  std::unique_ptr<sim::SimulatedMavlinkAutopilot> mav_;
  std::unique_ptr<UdpLink> udp_;
  std::vector<sim::SimulatedMavlinkAutopilot::Message> mav_out_;
  std::string autopilot_ = "mikrokopter";
  int udp_port_ = 14580, bridge_port_ = 14540;
  double link_down_until_s_ = -1.0;
  uint64_t datagrams_dropped_ = 0;
  std::deque<PendingImage> pending_;
  std::mutex mutex_;  // world_, fc_, pty_ and the counters between the loop and callbacks
  std::string frame_id_, vicon_child_, last_fault_;
  double tick_s_ = 0.001, camera_rate_hz_ = 100.0, truth_rate_hz_ = 100.0;
  double t_ = 0.0, reopen_at_s_ = -1.0, last_fault_t_ = 0.0, diag_t_ = 0.0;
  // Simulator seconds of the last valid ExternControl and of the last hand-back (-1 = none).
  double last_command_t_ = -1.0, last_hand_back_t_ = -1.0;
  double hand_back_latency_s_ = -1.0;  // the last hand-back minus the valid command before it
  Clock::time_point start_;
  ros::Time ros_start_;
  uint64_t commands_ = 0, late_ticks_ = 0, images_published_ = 0, vicon_published_ = 0;
  uint64_t faults_injected_ = 0, faults_refused_ = 0;
  uint64_t diag_steps_ = 0, diag_images_ = 0, diag_vicon_ = 0, diag_d_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "sil_simulator");
  ros::NodeHandle nh, pnh("~");
  SilSimulator sim(nh, pnh);
  if (!sim.init()) return 1;
  ros::AsyncSpinner spinner(1);
  spinner.start();
  sim.run();
  return 0;
}
