// Pole line tracker nodelet: a thin adapter over vision::PoleTrackingCycle (section III-C: the
// predictor, the line tracker and the look-alike edge monitor, as the replay and the offline
// closed loop run them).
// Topics (node namespace): sub camera/image_raw (image_transport, mono8 shared without a copy
// when the camera publishes mono8), optionally estimation/horizontal (pole_quad/FilterState)
// for predicted search lines; pub pole/lines (pole_quad/PoleLines) with the IMAGE'S header
// unchanged, one message per image (status LOST included, so the EKF runs its IMU-only step).
// Parameters: config/pole_tracker.yaml (backend ransac|visp, tracker and bootstrap
// thresholds); cfg/PoleTracker.cfg tunes the thresholds in flight: a change is handed to
// LineTracker::setParams before the next frame, which keeps the track (no re-bootstrap).
// The calibration: camera/camera_info (the driver's camera_info_manager, so a calibration
// stored with set_camera_info applies from the next frame, without a restart). K and the
// plumb_bob D are handed to LineTracker::setCamera: edge samples are undistorted before the
// fit, lines are the ideal image's. Until the first valid camera_info every image is answered
// LOST (counted as frames_without_camera_info, status WARN): no silent default camera.
// Debug image: pole_tracker/debug_image (image_transport, bgr8) draws what the tracker saw
// (vision/debug_overlay.h) at most ~debug_image_rate_hz, only while someone subscribes.
// Stream faults, from the image stamps (camera::StampGapCounter): "frames_missing"
// (an interval above 1.5x the median interval, ~expected_rate_hz before there is one, adds
// round(interval / nominal) - 1) and "images_out_of_order" (a stamp not newer than the newest
// seen); a late image counts first as missing, then as out of order. While either grew in the
// last ~fault_warn_s (2 s) the "Pole tracker" status is WARN and its summary names it.
// Look-alike edges (vision/look_alike_edge_monitor.h): on every tracked frame the monitor looks
// outwards beside both edges for a parallel same-sign edge as strong as the pole's; each frame
// with one publishes pole/look_alike_edge (pole_quad/LookAlikeEdge, the image's header), is
// counted, and keeps the status WARN for ~fault_warn_s.
#include <cv_bridge/cv_bridge.h>
#include <image_transport/image_transport.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/image_encodings.h>
#include <pluginlib/class_list_macros.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <mutex>
#include <stdexcept>

#include "pole_quad/FilterState.h"
#include "pole_quad/LookAlikeEdge.h"
#include "pole_quad/PoleLines.h"
#include "pole_quad/PoleTrackerConfig.h"
#include "pole_quad/camera/stamp_gap_counter.h"
#include "pole_quad/geometry/lens_model.h"
#include "pole_quad/vision/debug_overlay.h"
#include "pole_quad/vision/pole_tracking_cycle.h"
#include "ros_adapters/camera_info_unchanged.h"
#include "ros_adapters/nodelet_setup.h"
#include "ros_adapters/pole_tracker_params_ros.h"

namespace pole_quad {

// A missing calibration or a wrong value refuses the start: the EKF then has no lines and says so.
class PoleTrackerNodelet : public nodelets_ros::CheckedNodelet<nodelets_ros::trackerConfigErrors> {
 private:
  void start(ros::NodeHandle& nh, ros::NodeHandle& pnh) override {
    pole_ = nodelets_ros::load(pnh, geometry::poleParamTable());
    const vision::LinePredictorParams prediction =
        nodelets_ros::load(pnh, vision::linePredictorParamTable());
    params_ = nodelets_ros::load(pnh, vision::visionParamTable());
    const params::TrackerNodeSettings settings =
        nodelets_ros::load(pnh, params::trackerNodeSettingsTable());
    camera::StampGapParams gap_params;
    gap_params.expected_rate_hz = settings.expected_rate_hz;
    if (!std::isfinite(gap_params.expected_rate_hz) || gap_params.expected_rate_hz < 0.0) {
      NODELET_WARN("pole tracker: ~expected_rate_hz %g is not a rate; using the median only",
                   gap_params.expected_rate_hz);
      gap_params.expected_rate_hz = 0.0;
    }
    fault_warn_s_ = settings.fault_warn_s;
    debug_image_rate_hz_ = settings.debug_image_rate_hz;
    gaps_ = camera::StampGapCounter(gap_params);
    try {
      cycle_ = std::make_unique<vision::PoleTrackingCycle>(params_, prediction, camera_, pole_);
    } catch (const std::invalid_argument& e) {
      // A vehicle without ViSP still tracks: fall back to our backend, loudly.
      NODELET_ERROR("pole tracker: %s; using the ransac backend", e.what());
      params_.backend = vision::TrackerBackend::kRansac;
      cycle_ = std::make_unique<vision::PoleTrackingCycle>(params_, prediction, camera_, pole_);
    }

    it_ = std::make_unique<image_transport::ImageTransport>(nh);
    camera_info_sub_ =
        nh.subscribe("camera/camera_info", 1, &PoleTrackerNodelet::cameraInfoCallback, this);
    // Lazy (as image_pipeline's nodelets): images are subscribed only while someone listens to
    // pole/lines (on the vehicle the EKF always does; a tracker left without a consumer costs
    // nothing and its camera may stop streaming).
    const ros::SubscriberStatusCallback connection = [this](const ros::SingleSubscriberPublisher&) {
      updateImageSubscription();
    };
    {
      // Held while advertising: a connection callback on another thread reads lines_pub_.
      std::lock_guard<std::mutex> lock(subscription_mutex_);
      lines_pub_ = nh.advertise<PoleLines>("pole/lines", 5, connection, connection);
      look_alike_pub_ = nh.advertise<LookAlikeEdge>("pole/look_alike_edge", 5);
      const image_transport::SubscriberStatusCallback debug_connection =
          [this](const image_transport::SingleSubscriberPublisher&) { updateImageSubscription(); };
      debug_pub_ =
          it_->advertise("pole_tracker/debug_image", 1, debug_connection, debug_connection);
    }
    state_sub_ = nh.subscribe("estimation/horizontal", 2, &PoleTrackerNodelet::stateCallback, this,
                              ros::TransportHints().tcpNoDelay());
    updateImageSubscription();

    reconfigure_.start(pnh, [this](PoleTrackerConfig& c, uint32_t) {
      std::lock_guard<std::mutex> lock(mutex_);
      use_prediction_ = c.use_prediction;
      vision::VisionParams candidate = params_;
      nodelets_ros::applyReconfigurable(c, vision::visionParamTable(), &candidate);
      // The .cfg ranges clamp each value; the pairs (e.g. min_inliers <= samples_per_line)
      // are checked here, and a refused set keeps the running one.
      const std::vector<std::string> errors = vision::validate(candidate);
      for (const std::string& e : errors) {
        NODELET_ERROR("pole tracker: reconfigure refused: %s; keeping the running parameters",
                      e.c_str());
      }
      if (!errors.empty()) return;
      params_ = candidate;
      rebuild_ = true;
    });

    diagnostics_.start(nh, pnh, getName(), "pole_tracker", "Pole tracker", this,
                       &PoleTrackerNodelet::diagnose);
    NODELET_INFO("pole tracker: %s backend; waiting for camera/camera_info",
                 cycle_->tracker().backendName().c_str());
  }

  void cameraInfoCallback(const sensor_msgs::CameraInfo::ConstPtr& m) {
    {
      // The camera repeats its calibration with every image: the applied one, nothing to do.
      std::lock_guard<std::mutex> lock(mutex_);
      if (nodelets_ros::repeatsCalibration(camera_info_, *m)) return;
    }
    geometry::CameraIntrinsics c;
    std::string error = geometry::cameraFromCalibration(m->K.data(), m->D, m->distortion_model,
                                                        static_cast<int>(m->width),
                                                        static_cast<int>(m->height), &c);
    if (error.empty() &&
        (m->binning_x > 1 || m->binning_y > 1 || (m->roi.width != 0 && m->roi.width != m->width))) {
      error = "binning or a region of interest (not supported)";
    }
    std::lock_guard<std::mutex> lock(mutex_);
    if (!error.empty()) {
      ++camera_info_refused_;
      NODELET_ERROR_THROTTLE(5.0, "pole tracker: camera_info refused: %s; keeping %s",
                             error.c_str(), have_camera_ ? "the last calibration" : "no lines");
      return;
    }
    if (have_camera_ && c == camera_) {
      camera_info_ = m;
      return;
    }
    pending_camera_ = c;
    pending_camera_info_ = m;
    camera_pending_ = true;
  }

  // Under mutex_: a calibration received since the last frame is this frame's.
  void applyPendingCamera() {
    if (!camera_pending_) return;
    camera_pending_ = false;
    try {
      cycle_->setCamera(pending_camera_);
    } catch (const std::invalid_argument& e) {
      ++camera_info_refused_;
      NODELET_ERROR("pole tracker: calibration refused by the tracker (%s)", e.what());
      return;
    }
    camera_ = pending_camera_;
    camera_info_ = pending_camera_info_;
    have_camera_ = true;
    ++camera_infos_applied_;
    NODELET_INFO("pole tracker: calibration %dx%d fx %.1f fy %.1f u0 %.1f v0 %.1f, k1 %.3f k2 %.3f",
                 camera_.width, camera_.height, camera_.fx, camera_.fy, camera_.u0, camera_.v0,
                 camera_.distortion.k1, camera_.distortion.k2);
  }

  void stateCallback(const FilterState::ConstPtr& m) {
    if (m->state.size() < 6) return;
    const vision::PredictorEstimate e =
        vision::PredictorEstimate::fromState(m->header.stamp.toSec(), m->state.data());
    std::lock_guard<std::mutex> lock(mutex_);
    cycle_->setEstimate(e);
  }

  void updateImageSubscription() {
    std::lock_guard<std::mutex> lock(subscription_mutex_);
    if (!it_) return;
    if ((lines_pub_ && lines_pub_.getNumSubscribers() > 0) ||
        (debug_pub_ && debug_pub_.getNumSubscribers() > 0)) {
      if (!image_sub_) {
        image_sub_ =
            it_->subscribe("camera/image_raw", 2, &PoleTrackerNodelet::imageCallback, this);
      }
    } else if (image_sub_) {
      image_sub_.shutdown();
      reset_gaps_ = true;  // the pause while nobody listened is no gap
    }
  }

  void imageCallback(const sensor_msgs::ImageConstPtr& msg) {
    const auto t0 = std::chrono::steady_clock::now();
    PoleLinesPtr out(new PoleLines);
    out->header = msg->header;
    cv_bridge::CvImageConstPtr cv;
    try {
      cv = cv_bridge::toCvShare(msg, sensor_msgs::image_encodings::MONO8);
    } catch (const cv_bridge::Exception& e) {
      NODELET_WARN_THROTTLE(5.0, "pole tracker: image not convertible to mono8 (%s)", e.what());
    } catch (const cv::Exception& e) {
      // cv_bridge lets OpenCV's own exceptions through (a zero-area colour image, big-endian
      // 16-bit colour: fuzzing findings); escaping the callback would stop the manager.
      NODELET_WARN_THROTTLE(5.0, "pole tracker: image not convertible to mono8 (%s)", e.what());
    }
    std::lock_guard<std::mutex> lock(mutex_);
    if (reset_gaps_.exchange(false)) gaps_.reset();
    const camera::StampGapCounter::Step gap = gaps_.update(msg->header.stamp.toSec());
    if (gap.missing > 0 || gap.out_of_order) last_stream_fault_ = ros::WallTime::now();
    applyPendingCamera();
    if (rebuild_) {
      rebuild_ = false;
      try {
        cycle_->setParams(params_);
        ++rebuilds_;
      } catch (const std::invalid_argument& e) {
        NODELET_ERROR("pole tracker: new parameters refused (%s); keeping the old ones", e.what());
      }
    }
    // A failed conversion is handed to the core as an empty image: it counts it as kBadImage.
    vision::TrackingCycleResult f;
    if (have_camera_) {
      cycle_->setUsePrediction(use_prediction_);
      f = cycle_->process(msg->header.stamp.toSec(), cv ? cv->image : cv::Mat());
    } else {
      ++frames_without_camera_info_;
    }
    const vision::TrackResult& r = f.track;
    const bool have_prediction = f.used_prediction;
    out->status = static_cast<uint8_t>(r.status);
    fillLine(r.lines[0], &out->left);
    fillLine(r.lines[1], &out->right);
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    out->processing_time_s = static_cast<float>(dt);
    processing_sum_s_ += dt;
    processing_max_s_ = std::max(processing_max_s_, dt);
    ++frames_since_diag_;
    if (have_prediction) ++predicted_frames_;
    last_status_ = r.status;
    last_reason_ = r.reason;
    lines_pub_.publish(out);
    publishLookAlike(msg->header, f.look_alike);
    publishDebugImage(msg->header, cv, r, have_prediction ? &f.predicted : nullptr, dt);
  }

  // Under mutex_.
  void publishLookAlike(const std_msgs::Header& header, const vision::LookAlikeEdge& e) {
    if (!e.found) return;
    last_look_alike_ = e;
    last_look_alike_wall_ = ros::WallTime::now();
    LookAlikeEdgePtr m(new LookAlikeEdge);
    m->header = header;
    m->edge = static_cast<uint8_t>(e.edge);
    m->offset_px = static_cast<float>(e.offset_px);
    m->strength_ratio = static_cast<float>(e.strength_ratio);
    m->rows_agreeing = static_cast<uint16_t>(e.rows_agreeing);
    m->rows_measured = static_cast<uint16_t>(e.rows_measured);
    look_alike_pub_.publish(m);
  }

  // Under mutex_. Rate-limited by the image stamps (replays and the simulator keep the rate).
  void publishDebugImage(const std_msgs::Header& header, const cv_bridge::CvImageConstPtr& cv,
                         const vision::TrackResult& r,
                         const std::array<geometry::ImageLine, 2>* predicted, double dt) {
    if (!(debug_image_rate_hz_ > 0.0) || debug_pub_.getNumSubscribers() == 0) return;
    const double stamp = header.stamp.toSec();
    // Half a 100 Hz frame of slack: 10 Hz asked of a 100 Hz camera is every 10th frame.
    if (last_debug_stamp_s_ >= 0.0 && stamp >= last_debug_stamp_s_ &&
        stamp - last_debug_stamp_s_ < 1.0 / debug_image_rate_hz_ - 0.005)
      return;
    last_debug_stamp_s_ = stamp;
    char text[160];
    if (!have_camera_) {
      std::snprintf(text, sizeof(text), "LOST: no camera_info");
    } else {
      std::snprintf(text, sizeof(text), "%s %s %.2f ms k1 %.3f", vision::toString(r.status),
                    r.valid() ? (r.used_prediction ? "pred" : "") : vision::toString(r.reason),
                    1e3 * dt, camera_.distortion.k1);
    }
    cv_bridge::CvImage out;
    out.header = header;
    out.encoding = sensor_msgs::image_encodings::BGR8;
    out.image = vision::drawTrackerOverlay(cv ? cv->image : cv::Mat(), camera_,
                                           cycle_->tracker().params().tracker, r, predicted, text);
    debug_pub_.publish(out.toImageMsg());
    ++debug_images_;
  }

  static void fillLine(const vision::LineMeasurement& m, PoleLine* l) {
    l->alpha = m.line.alpha;
    l->beta = m.line.beta;
    for (int i = 0; i < 4; ++i) l->covariance[i] = m.covariance(i / 2, i % 2);
    l->inliers = static_cast<uint16_t>(std::max(0, std::min(65535, m.inliers)));
    l->inlier_ratio = static_cast<float>(m.inlier_ratio);
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& st) {
    std::lock_guard<std::mutex> lock(mutex_);
    span_.begin();
    const double rate = span_.perSecond(frames_since_diag_);
    const vision::TrackerCounters& c = cycle_->tracker().counters();
    st.add("backend", cycle_->tracker().backendName());
    st.add("frame_rate_hz", rate);
    st.add("mean_processing_ms",
           frames_since_diag_ > 0 ? 1e3 * processing_sum_s_ / frames_since_diag_ : 0.0);
    st.add("max_processing_ms", 1e3 * processing_max_s_);
    st.add("track_status", vision::toString(last_status_));
    st.add("last_reject_reason", vision::toString(last_reason_));
    // Counters since start (a reconfigure keeps the tracker and its counters).
    st.add("frames", c.frames);
    st.add("tracking", c.tracking);
    st.add("bootstrapped", c.bootstrapped);
    st.add("lost", c.lost);
    st.add("rejected_bad_image", c.rejected_bad_image);
    st.add("rejected_not_found", c.rejected_not_found);
    st.add("rejected_few_inliers", c.rejected_few_inliers);
    st.add("rejected_pair_geometry", c.rejected_pair_geometry);
    st.add("rejected_backend_error", c.rejected_backend_error);
    // Frames kept by a recovery within the frame (a wider search, then the bootstrap).
    st.add("recovered_wide_search", c.recovered_wide_search);
    st.add("recovered_band_bootstrap", c.recovered_band_bootstrap);
    st.add("recovered_full_bootstrap", c.recovered_full_bootstrap);
    st.add("recovered_expected_search", c.recovered_expected_search);
    st.add("widened_searches", c.widened_searches);
    st.add("predicted_frames", predicted_frames_);
    // Why frames that asked for the filter's lines had none (every frame with ~use_prediction,
    // else the frames after a loss).
    for (int i = 1; i < vision::kPredictionOutcomeCount; ++i) {
      st.add(std::string("prediction_") +
                 vision::predictionOutcomeName(static_cast<vision::PredictionOutcome>(i)),
             cycle_->predictor().counters()[i]);
    }
    st.add("reconfigures_applied", rebuilds_);
    st.add("frames_missing", gaps_.framesMissing());
    st.add("frame_gaps", gaps_.gaps());
    st.add("images_out_of_order", gaps_.outOfOrder());
    // The calibration in use (camera/camera_info) and what became of the messages.
    st.add("have_camera_info", have_camera_);
    st.add("camera_infos_applied", camera_infos_applied_);
    st.add("camera_info_refused", camera_info_refused_);
    st.add("frames_without_camera_info", frames_without_camera_info_);
    st.add("camera_fx", camera_.fx);
    st.add("camera_u0", camera_.u0);
    st.add("camera_k1", camera_.distortion.k1);
    st.add("debug_images", debug_images_);
    st.add("look_alike_frames", cycle_->lookAlike().counters().frames_found);
    st.add("look_alike_onsets", cycle_->lookAlike().counters().onsets);
    st.add("nominal_interval_ms", 1e3 * gaps_.nominalInterval());
    if (span_.first() || frames_since_diag_ == 0) {
      st.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no images");
    } else if (!have_camera_) {
      st.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no camera_info: no lines");
    } else if (last_status_ == vision::TrackStatus::kLost) {
      st.summaryf(diagnostic_msgs::DiagnosticStatus::WARN, "pole lost (%s)",
                  vision::toString(last_reason_));
    } else {
      st.summaryf(diagnostic_msgs::DiagnosticStatus::OK, "%s at %.0f Hz",
                  vision::toString(last_status_), rate);
    }
    if (!last_stream_fault_.isZero() &&
        (span_.now() - last_stream_fault_).toSec() < fault_warn_s_) {
      st.mergeSummaryf(diagnostic_msgs::DiagnosticStatus::WARN,
                       "frames_missing %lu, images_out_of_order %lu",
                       static_cast<unsigned long>(gaps_.framesMissing()),
                       static_cast<unsigned long>(gaps_.outOfOrder()));
    }
    if (!last_look_alike_wall_.isZero() &&
        (ros::WallTime::now() - last_look_alike_wall_).toSec() < fault_warn_s_) {
      st.mergeSummaryf(diagnostic_msgs::DiagnosticStatus::WARN,
                       "look-alike edge %.0f px beside the %s edge", last_look_alike_.offset_px,
                       last_look_alike_.edge == 0 ? "left" : "right");
    }
    frames_since_diag_ = 0;
    processing_sum_s_ = 0.0;
    processing_max_s_ = 0.0;
  }

  std::mutex mutex_;  // guards everything below against the manager's callback threads
  geometry::CameraIntrinsics camera_;  // the nominal camera until the first camera_info
  geometry::CameraIntrinsics pending_camera_;
  // The messages camera_ and pending_camera_ were converted from (null before the first).
  sensor_msgs::CameraInfo::ConstPtr camera_info_, pending_camera_info_;
  bool have_camera_ = false, camera_pending_ = false;
  uint64_t camera_infos_applied_ = 0, camera_info_refused_ = 0, frames_without_camera_info_ = 0;
  double debug_image_rate_hz_ = 10.0, last_debug_stamp_s_ = -1.0;
  uint64_t debug_images_ = 0;
  geometry::PoleParams pole_;
  vision::VisionParams params_;
  std::unique_ptr<vision::PoleTrackingCycle> cycle_;
  bool rebuild_ = false;
  bool use_prediction_ = false;
  vision::LookAlikeEdge last_look_alike_;
  ros::WallTime last_look_alike_wall_;
  vision::TrackStatus last_status_ = vision::TrackStatus::kLost;
  vision::RejectReason last_reason_ = vision::RejectReason::kNone;
  uint64_t frames_since_diag_ = 0, predicted_frames_ = 0, rebuilds_ = 0;
  double processing_sum_s_ = 0.0, processing_max_s_ = 0.0;
  nodelets_ros::DiagnosticsSpan span_;
  camera::StampGapCounter gaps_;
  ros::WallTime last_stream_fault_;
  double fault_warn_s_ = 2.0;
  std::atomic<bool> reset_gaps_{false};

  ros::Publisher lines_pub_, look_alike_pub_;
  ros::Subscriber state_sub_, camera_info_sub_;
  image_transport::Publisher debug_pub_;
  std::unique_ptr<image_transport::ImageTransport> it_;
  std::mutex subscription_mutex_;  // the connection callbacks may run on two threads
  image_transport::Subscriber image_sub_;
  nodelets_ros::ReconfigureServer<PoleTrackerConfig> reconfigure_;
  nodelets_ros::PeriodicDiagnostics diagnostics_;
};

}  // namespace pole_quad

PLUGINLIB_EXPORT_CLASS(pole_quad::PoleTrackerNodelet, nodelet::Nodelet)
