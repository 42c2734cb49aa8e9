// Altitude KF nodelet: a thin adapter over estimation::AltitudeEstimator (section IV-B,
// eq. 21-22), the cycle that the replay and the offline simulator run too. Each IMU sample
// predicts (its z specific force rotated by the IMU's roll and pitch); each sonar echo
// corrects, in stamp order (a delayed core ~horizon_s behind, and an output predictor that
// brings it to the newest input); the filter starts at the first acceptable echo.
//
// Topics (node namespace): sub mikrokopter/imu (sensor_msgs/Imu, converted in
// ros_conventions.h; ~imu_frame as the horizontal EKF's), mikrokopter/sonar (sensor_msgs/Range,
// raw range along body z; the core applies the calibration); pub estimation/altitude
// (pole_quad/FilterState [z_m, vz_mps] in the paper's W, z down, stamp = the latest IMU or
// sonar stamp fused; updates/rejections count sonar echoes), estimation/altitude/odometry
// (nav_msgs/Odometry in REP-103: height as +z of ~pole_frame, x and y unknown) and
// estimation/altitude_delayed (the delayed core's states). An input stamped more than
// ~horizon_s before the newest is refused (counted).
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/Range.h>
#include <pluginlib/class_list_macros.hpp>

#include <deque>
#include <mutex>
#include <string>
#include <vector>

#include "pole_quad/AltitudeKfConfig.h"
#include "pole_quad/estimation/altitude_estimator.h"
#include "ros_adapters/altitude_kf_params_ros.h"
#include "ros_adapters/filter_nodelet_io.h"
#include "ros_adapters/nodelet_setup.h"

namespace pole_quad {

namespace est = pole_quad::estimation;

class AltitudeKfNodelet
    : public nodelets_ros::CheckedNodelet<nodelets_ros::altitudeKfConfigErrors> {
 private:
  void start(ros::NodeHandle& nh, ros::NodeHandle& pnh) override {
    params_ = nodelets_ros::load(pnh, est::altitudeKfParamTable());
    estimator_ = est::AltitudeEstimator(params_);
    const std::string imu_frame_error = imu_.readFrame(pnh);
    if (!imu_frame_error.empty()) NODELET_ERROR("altitude KF: %s", imu_frame_error.c_str());
    const auto settings = nodelets_ros::load(pnh, params::altitudeKfNodeSettingsTable());
    output_.advertise(nh, "estimation/altitude", settings);
    delayed_output_.advertise(nh, "estimation/altitude_delayed", settings.paper_frame);
    const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
    imu_sub_ = nh.subscribe("mikrokopter/imu", 10, &AltitudeKfNodelet::imuCallback, this, hints);
    sonar_sub_ =
        nh.subscribe("mikrokopter/sonar", 10, &AltitudeKfNodelet::sonarCallback, this, hints);

    reconfigure_.start(pnh, [this](AltitudeKfConfig& c, uint32_t) {
      std::lock_guard<std::mutex> lock(mutex_);
      nodelets_ros::applyReconfigurable(c, est::altitudeKfParamTable(), &params_);
      estimator_.setParams(params_);  // applied at the next input
    });
    diagnostics_.start(nh, pnh, getName(), "altitude_kf", "Altitude KF", this,
                       &AltitudeKfNodelet::diagnose);
  }

  void imuCallback(const sensor_msgs::Imu::ConstPtr& m) {
    est::ImuSample s;
    const bool ok = imu_.convert(*m, &s);
    std::lock_guard<std::mutex> lock(mutex_);
    if (!imu_.count(ok)) return;
    const bool was_initialized = estimator_.filter().initialized();
    publishAll(estimator_.addImu(s), m->header.stamp);
    publishDelayed();
    if (was_initialized && !estimator_.filter().initialized()) {
      NODELET_WARN("altitude KF: a gap too long to predict over; restarting from the next echo");
    }
  }

  void sonarCallback(const sensor_msgs::Range::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++sonar_received_;
    publishAll(estimator_.addSonar(m->header.stamp.toSec(), m->range), m->header.stamp);
    publishDelayed();
  }

  // Built once, not at every update (81/s): each message copies them anyway.
  static const std::vector<std::string>& stateNames() {
    static const std::vector<std::string> names = {"z_m", "vz_mps"};
    return names;
  }

  void publishDelayed() {
    const est::OutcomeCounters& sonar = estimator_.delayedFilter().sonarCounters();
    for (const est::AltitudeEstimator::Update& u : estimator_.takeDelayed()) {
      delayed_output_.publish(u.stamp_s, stateNames(), u.x, u.P,
                              sonar.count(est::Outcome::kAccepted), sonar.rejected());
    }
  }

  // msg_stamp: the input's own stamp, published unchanged for updates at that instant (a
  // double holds a ROS wall time only to ~0.2 us).
  void publishAll(const std::deque<est::AltitudeEstimator::Update>& updates,
                  const ros::Time& msg_stamp) {
    for (const est::AltitudeEstimator::Update& u : updates) {
      if (u.initialized) {
        NODELET_INFO("altitude KF: initialised at height %.2f m", -estimator_.filter().state()[0]);
      }
      publish(u.stamp_s == msg_stamp.toSec() ? msg_stamp : ros::Time(u.stamp_s), u);
    }
  }

  void publish(const ros::Time& stamp, const est::AltitudeEstimator::Update& u) {
    const est::AltitudeKf::State& x = u.x;
    const est::AltitudeKf::Covariance& P = u.P;
    const ros_conventions::PaperPose pose =
        nodelets_ros::altitudeOdometryPose(x, P, estimator_.latestImu().attitude_rad);
    output_.publish(stamp, stateNames(), x, P, estimator_.filter().sonarCounters(), pose);
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& st) {
    std::lock_guard<std::mutex> lock(mutex_);
    span_.begin();
    const double imu_rate = span_.rate(imu_.received(), &last_imu_);
    const double sonar_rate = span_.rate(sonar_received_, &last_sonar_);
    const est::AltitudeKf& kf = estimator_.filter();
    const est::AltitudeEstimator::Counters& n = estimator_.counters();
    st.add("imu_rate_hz", imu_rate);
    st.add("sonar_rate_hz", sonar_rate);
    st.add("initialized", kf.initialized());
    st.add("initialisations", n.initialisations);
    st.add("restarts", n.restarts_after_gap);
    st.add("imu_refused", imu_.refused());
    st.add("sonar_without_imu", n.echoes_without_imu);
    // Echoes that came before the IMU sample of their stamp and waited for it (stamp order).
    st.add("sonar_held_for_imu", n.echoes_held);
    st.add("sonar_dropped_no_imu", n.echoes_dropped);
    // Inputs later than ~horizon_s behind the newest stamp: refused, not fused out of order.
    st.add("inputs_too_late", n.too_late);
    st.add("non_finite_stamps", n.non_finite_stamps);
    // Stamps that stepped back (or far ahead) restarted the horizon and the filter.
    st.add("clock_steps", n.clock_steps);
    st.add("inputs_waiting", estimator_.pending());
    st.add("published", n.published);
    st.add("predict", kf.predictCounters().summary());
    // IMU samples the core's gate refused (estimation/imu_gate.h): spikes and absurd values.
    st.add("imu_gate", kf.imuCounters().summary());
    st.add("imu_rejected_by_gate", kf.imuCounters().rejected());
    st.add("sonar", kf.sonarCounters().summary());
    if (kf.initialized()) st.add("height_m", -kf.state()[0]);
    if (!estimator_.haveImu()) {
      st.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "no IMU");
    } else if (!kf.initialized()) {
      st.summary(diagnostic_msgs::DiagnosticStatus::WARN, "waiting for a sonar echo");
    } else if (span_.seconds() > 0.0 && sonar_rate == 0.0) {
      st.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no sonar: IMU-only prediction");
    } else {
      st.summaryf(diagnostic_msgs::DiagnosticStatus::OK, "height %.2f m", -kf.state()[0]);
    }
  }

  std::mutex mutex_;  // guards the filter and the state below against the callback threads
  est::AltitudeKfParams params_;
  est::AltitudeEstimator estimator_;
  nodelets_ros::ImuInput imu_;
  uint64_t sonar_received_ = 0;
  uint64_t last_imu_ = 0, last_sonar_ = 0;
  nodelets_ros::DiagnosticsSpan span_;

  nodelets_ros::FilterOutput output_;
  nodelets_ros::DelayedStateOutput delayed_output_;
  ros::Subscriber imu_sub_, sonar_sub_;
  nodelets_ros::ReconfigureServer<AltitudeKfConfig> reconfigure_;
  nodelets_ros::PeriodicDiagnostics diagnostics_;
};

}  // namespace pole_quad

PLUGINLIB_EXPORT_CLASS(pole_quad::AltitudeKfNodelet, nodelet::Nodelet)
