// Horizontal EKF nodelet: a thin adapter over estimation::HorizontalEstimator (section IV-A),
// the cycle that the replay and the offline simulator run too. Its delayed core fuses every IMU
// sample (prediction, attitude) and every pole/lines message (the two edges, none when the
// tracker lost the pole) at its own stamp, ~horizon_s behind; at each pole/lines message the
// output predictor brings that estimate to the image's stamp for the controller. It starts
// from the lines and restarts from them after vision has been lost for ~reinit_after_lost_s or
// a gap too long to predict over.
//
// Topics (node namespace): sub pole/lines (pole_quad/PoleLines), mikrokopter/imu
// (sensor_msgs/Imu, the bridge's paper-frame FRD convention unless ~imu_frame says rep103_flu;
// converted in ros_conventions.h only), estimation/altitude (FilterState, for the z of the
// odometry/tf only); pub estimation/horizontal (pole_quad/FilterState in the paper's W,
// frame ~paper_frame, stamp = the image stamp fused; updates/rejections count LINE updates;
// the output predictor), estimation/horizontal_delayed (the same from the delayed core),
// estimation/horizontal/odometry (nav_msgs/Odometry, REP-103 ~pole_frame -> ~base_frame) and
// the same as a tf2 transform, or with ~tf_mode odom_child the pole frame under ~odom_frame
// (odom -> pole, from another source's odom -> base_link at the image's stamp; a stamp it has
// no transform for publishes none and is counted). Yaw: the filter does not estimate it; the line
// update uses 0 (the paper's assumption of a yaw held facing the pole) unless ~use_imu_yaw. The
// calibration (fx, fy, u0, v0 of the line model) is camera/camera_info's, applied at the next
// cycle; lines before the first valid one are not fused (an IMU-only step, counted).
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Imu.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/Marker.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "pole_quad/FilterState.h"
#include "pole_quad/HorizontalEkfConfig.h"
#include "pole_quad/PoleLines.h"
#include "pole_quad/estimation/horizontal_estimator.h"
#include "pole_quad/geometry/lens_model.h"
#include "ros_adapters/camera_info_unchanged.h"
#include "ros_adapters/filter_nodelet_io.h"
#include "ros_adapters/horizontal_ekf_params_ros.h"
#include "ros_adapters/nodelet_setup.h"

namespace pole_quad {

namespace est = pole_quad::estimation;

class HorizontalEkfNodelet
    : public nodelets_ros::CheckedNodelet<nodelets_ros::horizontalEkfConfigErrors> {
 private:
  void start(ros::NodeHandle& nh, ros::NodeHandle& pnh) override {
    params_ = nodelets_ros::load(pnh, est::horizontalEkfParamTable());
    const std::string imu_frame_error = imu_.readFrame(pnh);
    if (!imu_frame_error.empty()) NODELET_ERROR("horizontal EKF: %s", imu_frame_error.c_str());
    cycle_params_ = nodelets_ros::load(pnh, est::horizontalCycleParamTable());
    estimator_ = est::HorizontalEstimator(params_, cycle_params_);
    const params::HorizontalEkfNodeSettings settings =
        nodelets_ros::load(pnh, params::horizontalEkfNodeSettingsTable());
    if (settings.publish_tf) tf_broadcaster_ = std::make_unique<tf2_ros::TransformBroadcaster>();
    if (settings.publish_tf && settings.tf_mode == "odom_child") {
      odom_frame_ = settings.odom_frame;
      tf_buffer_ = std::make_unique<tf2_ros::Buffer>();
      tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_, nh);
    }

    output_.advertise(nh, "estimation/horizontal", settings);
    delayed_output_.advertise(nh, "estimation/horizontal_delayed", settings.paper_frame);
    // The pole for rviz (rviz/pole_quad.rviz): a latched cylinder of the configured diameter
    // standing on the origin of ~pole_frame, published once.
    const double marker_height_m = settings.pole_marker_height_m;
    marker_pub_ = nh.advertise<visualization_msgs::Marker>("estimation/pole_marker", 1, true);
    visualization_msgs::Marker pole;
    pole.header.frame_id = settings.pole_frame;
    pole.ns = "pole";
    pole.type = visualization_msgs::Marker::CYLINDER;
    pole.action = visualization_msgs::Marker::ADD;
    pole.pose.position.z = 0.5 * marker_height_m;  // REP-103 pole frame: z up
    pole.pose.orientation.w = 1.0;
    pole.scale.x = pole.scale.y = params_.pole.diameter_m;
    pole.scale.z = marker_height_m;
    pole.color.r = pole.color.g = pole.color.b = 0.8f;
    pole.color.a = 1.0f;
    marker_pub_.publish(pole);
    const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
    imu_sub_ = nh.subscribe("mikrokopter/imu", 10, &HorizontalEkfNodelet::imuCallback, this, hints);
    lines_sub_ = nh.subscribe("pole/lines", 5, &HorizontalEkfNodelet::linesCallback, this, hints);
    camera_info_sub_ =
        nh.subscribe("camera/camera_info", 1, &HorizontalEkfNodelet::cameraInfoCallback, this);
    altitude_sub_ = nh.subscribe("estimation/altitude", 2, &HorizontalEkfNodelet::altitudeCallback,
                                 this, hints);

    reconfigure_.start(pnh, [this](HorizontalEkfConfig& c, uint32_t) {
      std::lock_guard<std::mutex> lock(mutex_);
      nodelets_ros::applyReconfigurable(c, est::horizontalEkfParamTable(), &params_);
      cycle_params_.fuse_imu_attitude = c.fuse_imu_attitude;
      estimator_.setParams(params_, cycle_params_);  // applied at the next cycle
    });
    diagnostics_.start(nh, pnh, getName(), "horizontal_ekf", "Horizontal EKF", this,
                       &HorizontalEkfNodelet::diagnose);
  }

  void imuCallback(const sensor_msgs::Imu::ConstPtr& m) {
    est::ImuSample s;
    const bool ok = imu_.convert(*m, &s);
    std::lock_guard<std::mutex> lock(mutex_);
    if (!imu_.count(ok)) return;
    estimator_.addImu(s);
    publishDelayed();
  }

  void publishDelayed() {
    for (const est::HorizontalEstimator::DelayedFrame& d : estimator_.takeDelayed()) {
      static const std::vector<std::string> names = delayedStateNames();
      delayed_output_.publish(d.stamp_s, names, d.x, d.P, d.line_updates, d.line_rejections);
    }
  }

  void cameraInfoCallback(const sensor_msgs::CameraInfo::ConstPtr& m) {
    {
      // The camera repeats its calibration with every image: the applied one, nothing to do.
      std::lock_guard<std::mutex> lock(mutex_);
      if (nodelets_ros::repeatsCalibration(camera_info_, *m)) return;
    }
    geometry::CameraIntrinsics c;
    const std::string error = geometry::cameraFromCalibration(
        m->K.data(), m->D, m->distortion_model, static_cast<int>(m->width),
        static_cast<int>(m->height), &c);
    std::lock_guard<std::mutex> lock(mutex_);
    if (!error.empty()) {
      NODELET_ERROR_THROTTLE(5.0, "horizontal EKF: camera_info refused: %s", error.c_str());
      return;
    }
    const geometry::CameraIntrinsics& p = params_.camera;
    camera_info_ = m;  // what params_.camera is (from now on)
    if (have_camera_ && p.fx == c.fx && p.fy == c.fy && p.u0 == c.u0 && p.v0 == c.v0) return;
    params_.camera = c;
    estimator_.setParams(params_, cycle_params_);  // applied at the next cycle
    have_camera_ = true;
  }

  void altitudeCallback(const FilterState::ConstPtr& m) {
    if (m->state.size() < 2 || m->covariance.size() < 4) return;
    std::lock_guard<std::mutex> lock(mutex_);
    altitude_z_m_ = m->state[0];
    altitude_vz_mps_ = m->state[1];
    altitude_var_ = m->covariance[0];
    have_altitude_ = true;
  }

  void linesCallback(const PoleLines::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    est::LineMeasurement z;
    z.stamp_s = m->header.stamp.toSec();
    const PoleLine* edges[2] = {&m->left, &m->right};
    for (int i = 0; i < 2; ++i) {
      z.lines[i].alpha = edges[i]->alpha;
      z.lines[i].beta = edges[i]->beta;
      for (int k = 0; k < 4; ++k) z.covariance[i](k / 2, k % 2) = edges[i]->covariance[k];
    }
    const bool lines = m->status != PoleLines::STATUS_LOST;
    if (lines && !have_camera_) ++lines_without_camera_info_;
    const est::HorizontalEstimator::FrameResult r = estimator_.addFrame(z, lines && have_camera_);
    if (r.restarted_after_lost) {
      NODELET_WARN("horizontal EKF: vision lost for %.2f s; restarting from the next lines",
                   r.lost_for_s);
    }
    if (r.outcome == est::HorizontalEstimator::FrameOutcome::kInitialized) {
      NODELET_INFO("horizontal EKF: initialised from the lines at x %.2f m, y %.2f m",
                   estimator_.filter().state()[0], estimator_.filter().state()[1]);
    }
    if (r.publish()) publish(m->header.stamp);
    publishDelayed();
  }

  void publish(const ros::Time& stamp) {
    const est::HorizontalEkf& ekf = estimator_.filter();
    const est::HorizontalEkf::State& x = ekf.state();
    const est::HorizontalEkf::Covariance& P = ekf.covariance();
    nodelets_ros::AltitudeForPose alt;
    alt.have = have_altitude_;
    alt.z_m = altitude_z_m_;
    alt.vz_mps = altitude_vz_mps_;
    alt.z_var = altitude_var_;
    const ros_conventions::PaperPose pose = nodelets_ros::horizontalOdometryPose(
        x, P, alt, estimator_.latestImu().attitude_rad.z(), cycle_params_.use_imu_yaw ? 0.01 : 1e6);
    const nav_msgs::OdometryConstPtr o =
        output_.publish(stamp, est::HorizontalEkf::stateNames(), x, P, ekf.lineCounters(), pose);
    if (!tf_broadcaster_) return;
    geometry_msgs::TransformStamped tf;
    tf.header = o->header;
    tf.child_frame_id = o->child_frame_id;
    ros_conventions::fillTransform(pose, &tf);
    if (tf_buffer_) {
      // odom -> pole = (odom -> base_link) (pole -> base_link)^-1 at the same stamp, so that
      // base_link keeps its one parent, the other source's odom.
      geometry_msgs::TransformStamped odom_base;
      try {
        // No waiting in the 100 Hz callback: a stamp the source has not reached yet is skipped.
        odom_base = tf_buffer_->lookupTransform(odom_frame_, tf.child_frame_id, stamp);
      } catch (const tf2::TransformException& e) {
        ++odom_unavailable_;
        NODELET_WARN_THROTTLE(5.0, "horizontal EKF: no %s -> %s for the pole frame's tf: %s",
                              odom_frame_.c_str(), tf.child_frame_id.c_str(), e.what());
        return;
      }
      tf = ros_conventions::parentOfSibling(odom_base, tf);
    }
    tf_broadcaster_->sendTransform(tf);
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& st) {
    std::lock_guard<std::mutex> lock(mutex_);
    span_.begin();
    const est::HorizontalEkf& ekf = estimator_.filter();
    const est::HorizontalEstimator::Counters& n = estimator_.counters();
    const double cycle_rate = span_.rate(n.frames, &last_cycles_);
    const double imu_rate = span_.rate(imu_.received(), &last_imu_);
    st.add("cycle_rate_hz", cycle_rate);
    st.add("imu_rate_hz", imu_rate);
    st.add("initialized", ekf.initialized());
    st.add("initialisations", n.initialisations);
    st.add("restarts", n.restarts_after_lost + n.restarts_after_gap);
    st.add("restarts_after_lost_vision", n.restarts_after_lost);
    st.add("restarts_after_gap", n.restarts_after_gap);
    st.add("init_failures", n.init_failures);
    st.add("cycles_without_imu", n.frames_without_imu);
    // Frames whose IMU sample was younger than ~imu_delay_s (none older kept, or a slow link).
    st.add("cycles_with_recent_imu", n.frames_with_recent_imu);
    // Inputs later than ~horizon_s behind the newest stamp: refused, not fused out of order.
    st.add("frames_too_late", n.frames_too_late);
    st.add("imu_too_late", n.imu_too_late);
    st.add("non_finite_stamps", n.non_finite_stamps);
    // Stamps that stepped back (or far ahead) restarted the horizon and both filters.
    st.add("clock_steps", n.clock_steps);
    st.add("inputs_waiting", estimator_.pending());
    st.add("imu_refused", imu_.refused());
    st.add("published", n.published);
    st.add("lines_without_camera_info", lines_without_camera_info_);
    // ~tf_mode odom_child: estimates without the other source's odom -> base_link at their stamp.
    if (tf_buffer_) st.add("tf_odom_unavailable", odom_unavailable_);
    st.add("predict", ekf.predictCounters().summary());
    st.add("lines", ekf.lineCounters().summary());
    st.add("attitude", ekf.attitudeCounters().summary());
    // IMU samples the core's gate refused (estimation/imu_gate.h): spikes and absurd values.
    st.add("imu_gate", ekf.imuCounters().summary());
    st.add("imu_rejected_by_gate", ekf.imuCounters().rejected());
    st.add("reinitialisations_from_gated_lines", ekf.reinitializations());
    st.add("attitude_reanchors_to_imu", ekf.attitudeReanchors());
    if (ekf.initialized()) {
      st.add("x_m", ekf.state()[0]);
      st.add("y_m", ekf.state()[1]);
    }
    if (!have_camera_) {
      st.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no camera_info");
    } else if (!estimator_.haveImu()) {
      st.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "no IMU");
    } else if (!ekf.initialized()) {
      st.summary(diagnostic_msgs::DiagnosticStatus::WARN, "waiting for pole lines");
    } else {
      st.summaryf(diagnostic_msgs::DiagnosticStatus::OK, "running at %.0f Hz", cycle_rate);
    }
  }

  // The delayed states' names: those of estimation/horizontal, then any state appended.
  static std::vector<std::string> delayedStateNames() {
    std::vector<std::string> n = {"x_m", "y_m", "vx_mps", "vy_mps", "roll_rad", "pitch_rad"};
    for (int i = static_cast<int>(n.size()); i < est::HorizontalEkf::kStateSize; ++i) {
      n.push_back("state_" + std::to_string(i));
    }
    return n;
  }
  std::mutex mutex_;  // guards the filter and the state below against the callback threads
  est::HorizontalEkfParams params_;
  est::HorizontalCycleParams cycle_params_;
  est::HorizontalEstimator estimator_;
  nodelets_ros::ImuInput imu_;
  bool have_altitude_ = false, have_camera_ = false;
  sensor_msgs::CameraInfo::ConstPtr camera_info_;  // params_.camera's message (null before)
  uint64_t lines_without_camera_info_ = 0;
  double altitude_z_m_ = 0.0, altitude_vz_mps_ = 0.0, altitude_var_ = 1e6;
  uint64_t last_cycles_ = 0, last_imu_ = 0;
  nodelets_ros::DiagnosticsSpan span_;

  nodelets_ros::FilterOutput output_;
  nodelets_ros::DelayedStateOutput delayed_output_;
  ros::Publisher marker_pub_;
  ros::Subscriber imu_sub_, lines_sub_, altitude_sub_, camera_info_sub_;
  std::unique_ptr<tf2_ros::TransformBroadcaster> tf_broadcaster_;  // when ~publish_tf
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;                     // with ~tf_mode odom_child only
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  std::string odom_frame_;
  uint64_t odom_unavailable_ = 0;
  nodelets_ros::ReconfigureServer<HorizontalEkfConfig> reconfigure_;
  nodelets_ros::PeriodicDiagnostics diagnostics_;
};

}  // namespace pole_quad

PLUGINLIB_EXPORT_CLASS(pole_quad::HorizontalEkfNodelet, nodelet::Nodelet)
