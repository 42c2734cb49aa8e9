// Camera driver nodelet: the paper's 100 Hz 320x240 USB camera through V4L2, or
// recorded footage through the same path, published with image_transport as
// camera/image_raw + camera/camera_info. A thin adapter over pole_quad::camera: it reads
// parameters, runs the capture thread, stamps frames with their capture time converted from
// CLOCK_MONOTONIC to ROS time, restarts on reconfigure or unplug, and reports diagnostics.
#include <time.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include <camera_info_manager/camera_info_manager.h>
#include <diagnostic_updater/diagnostic_updater.h>
#include <diagnostic_updater/update_functions.h>
#include <image_transport/image_transport.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/image_encodings.h>
#include <pluginlib/class_list_macros.hpp>

#include "pole_quad/CameraDriverConfig.h"
#include "pole_quad/camera/camera_error.h"
#include "pole_quad/camera/camera_params.h"
#include "pole_quad/camera/file_frame_source.h"
#include "pole_quad/camera/frame_source.h"
#include "pole_quad/camera/frame_stamper.h"
#include "pole_quad/camera/v4l2_capture.h"
#include "ros_adapters/camera_driver_config_ros.h"
#include "ros_adapters/nodelet_setup.h"

namespace pole_quad {

// A missing or mismatched calibration of the live camera refuses the start: no capture thread.
class CameraDriverNodelet
    : public nodelets_ros::CheckedNodelet<nodelets_ros::cameraDriverConfigErrors> {
 public:
  ~CameraDriverNodelet() override;

 private:
  // Reconfigure levels, as in cfg/CameraDriver.cfg.
  static constexpr uint32_t kLevelRestart = 1;
  static constexpr uint32_t kLevelControls = 2;

  void start(ros::NodeHandle& nh, ros::NodeHandle& pnh) override;
  void reconfigure(CameraDriverConfig& config, uint32_t level);
  void captureLoop();
  void openSource(const CameraDriverConfig& config);
  void closeSource();
  void grabAndPublish(const CameraDriverConfig& config);
  ros::Time stampFor(const camera::FrameInfo& info, ros::Time* now);
  sensor_msgs::CameraInfoPtr cameraInfoFor(const sensor_msgs::Image& image);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat);
  void sleepFor(double seconds);

  // Parameters that need a restart of the nodelet (not reconfigurable).
  std::string frame_id_;
  double reconnect_period_s_ = 1.0;  // between attempts to (re)open the source [s]
  double grab_timeout_s_ = 0.2;      // wait for one frame before counting a timeout [s]

  std::unique_ptr<image_transport::ImageTransport> it_;
  image_transport::CameraPublisher pub_;
  std::unique_ptr<camera_info_manager::CameraInfoManager> info_manager_;
  nodelets_ros::ReconfigureServer<CameraDriverConfig> reconfigure_server_;
  std::unique_ptr<diagnostic_updater::Updater> updater_;
  std::unique_ptr<diagnostic_updater::FrequencyStatus> frequency_;
  double min_rate_hz_ = 90.0, max_rate_hz_ = 110.0;  // read by frequency_

  // Written by the reconfigure callback, read by the capture thread.
  std::mutex config_mutex_;
  CameraDriverConfig config_;
  bool have_config_ = false, restart_pending_ = false, controls_pending_ = false;

  // Owned by the capture thread.
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::unique_ptr<camera::FrameSource> source_;
  camera::V4l2Capture* v4l2_ = nullptr;  // source_ when it is the live camera
  bool file_source_ = false;
  camera::FrameStamper stamper_;
  sensor_msgs::ImagePtr next_image_;  // allocated, not yet published
  std::chrono::steady_clock::time_point next_open_attempt_, playback_start_;
  ros::Time playback_start_ros_;
  bool end_of_stream_ = false;
  uint64_t published_file_frames_ = 0;  // since the playback started: frame n is due n / rate

  // Statistics for diagnostics; the updater runs in the capture thread too.
  std::string state_ = "starting", last_error_, source_text_, controls_text_;
  uint64_t published_ = 0, dropped_ = 0, dropped_reported_ = 0, corrupt_ = 0, timeouts_ = 0;
  uint64_t open_failures_ = 0, losses_ = 0, late_frames_ = 0;
  double latency_sum_s_ = 0.0, latency_max_s_ = 0.0;
  uint64_t latency_count_ = 0;
  bool size_mismatch_warned_ = false;
  std::string calibration_note_;
  ros::WallTime lost_since_, last_failure_log_;
  bool lost_ = false;
};

namespace {

double monotonicNowS() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * ts.tv_nsec;
}

camera::PixelFormatPreference pixelFormatFrom(const std::string& s) {
  if (s == "yuyv") return camera::PixelFormatPreference::kYuyv;
  if (s == "grey") return camera::PixelFormatPreference::kGrey;
  return camera::PixelFormatPreference::kAuto;
}

camera::CameraControls controlsFrom(const CameraDriverConfig& c) {
  camera::CameraControls k;
  k.auto_exposure = c.auto_exposure;
  k.exposure = c.exposure;
  k.auto_gain = c.auto_gain;
  k.gain = c.gain;
  k.auto_white_balance = c.auto_white_balance;
  k.white_balance_temperature = c.white_balance_temperature;
  return k;
}

}  // namespace

CameraDriverNodelet::~CameraDriverNodelet() {
  running_ = false;
  if (thread_.joinable()) thread_.join();
  closeSource();
}

void CameraDriverNodelet::start(ros::NodeHandle& nh, ros::NodeHandle& pnh) {
  // The start-up parameters through the table (in range: checked before start).
  const camera::CameraDriverParams params =
      nodelets_ros::load(pnh, camera::cameraDriverParamTable());
  frame_id_ = params.frame_id;
  reconnect_period_s_ = params.reconnect_period_s;
  grab_timeout_s_ = params.grab_timeout_s;
  const std::string camera_name = params.camera_name;
  const std::string url = params.camera_info_url;

  // Relative names: a launch file pushes camera/image_raw into the vehicle's namespace.
  ros::NodeHandle camera_nh(nh, "camera");
  info_manager_ =
      std::make_unique<camera_info_manager::CameraInfoManager>(camera_nh, camera_name, url);
  it_ = std::make_unique<image_transport::ImageTransport>(nh);
  pub_ = it_->advertiseCamera("camera/image_raw", 2);

  updater_ = std::make_unique<diagnostic_updater::Updater>(nh, pnh, getName());
  updater_->setHardwareID("none");
  frequency_ = std::make_unique<diagnostic_updater::FrequencyStatus>(
      diagnostic_updater::FrequencyStatusParam(&min_rate_hz_, &max_rate_hz_, 0.1, 5));
  updater_->add("camera stream", this, &CameraDriverNodelet::diagnose);
  updater_->add(*frequency_);

  reconfigure_server_.start(
      pnh, [this](CameraDriverConfig& config, uint32_t level) { reconfigure(config, level); });

  running_ = true;
  thread_ = std::thread(&CameraDriverNodelet::captureLoop, this);
}

void CameraDriverNodelet::reconfigure(CameraDriverConfig& config, uint32_t level) {
  std::lock_guard<std::mutex> lock(config_mutex_);
  // The first call carries every level: the capture thread opens the source with it.
  if (!have_config_ || (level & kLevelRestart)) restart_pending_ = true;
  if (!have_config_ || (level & kLevelControls)) controls_pending_ = true;
  config_ = config;
  have_config_ = true;
}

void CameraDriverNodelet::sleepFor(double seconds) {
  // Short steps, so that shutdown and reconfiguration are never kept waiting.
  using Clock = std::chrono::steady_clock;
  const Clock::time_point until =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(
                         std::chrono::duration<double>(std::max(0.0, seconds)));
  while (running_) {
    const Clock::duration left = until - Clock::now();
    if (left <= Clock::duration::zero()) break;
    std::this_thread::sleep_for(std::min<Clock::duration>(left, std::chrono::milliseconds(20)));
  }
}

void CameraDriverNodelet::captureLoop() {
  next_open_attempt_ = std::chrono::steady_clock::now();
  while (running_ && ros::ok()) {
    updater_->update();  // rate-limited internally to the diagnostic period
    CameraDriverConfig config;
    bool restart = false, controls = false;
    {
      std::lock_guard<std::mutex> lock(config_mutex_);
      if (!have_config_) {
        config = CameraDriverConfig::__getDefault__();
      } else {
        config = config_;
      }
      restart = restart_pending_;
      controls = controls_pending_;
      restart_pending_ = false;
      controls_pending_ = false;
    }
    if (restart) {
      if (source_) NODELET_INFO("camera: restarting the source for the new mode");
      closeSource();
      next_open_attempt_ = std::chrono::steady_clock::now();
      end_of_stream_ = false;
      controls = true;
    }
    if (!source_) {
      if (!have_config_ || std::chrono::steady_clock::now() < next_open_attempt_) {
        sleepFor(0.02);
        continue;
      }
      openSource(config);
      if (!source_) {
        next_open_attempt_ = std::chrono::steady_clock::now() +
                             std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                 std::chrono::duration<double>(reconnect_period_s_));
        continue;
      }
      controls = true;  // a reopened camera comes back with its own defaults
    }
    if (controls && v4l2_ != nullptr) {
      const camera::ControlReport report = v4l2_->applyControls(controlsFrom(config));
      controls_text_ = report.text;
      if (report.failed > 0) {
        NODELET_WARN("camera controls: %s", report.text.c_str());
      } else {
        NODELET_INFO("camera controls: %s", report.text.c_str());
      }
    }
    if (end_of_stream_) {
      sleepFor(0.05);
      continue;
    }
    grabAndPublish(config);
  }
}

void CameraDriverNodelet::openSource(const CameraDriverConfig& config) {
  file_source_ = config.source == "file";
  min_rate_hz_ = 0.9 * config.frame_rate;
  max_rate_hz_ = 1.1 * config.frame_rate;
  updater_->setHardwareID(file_source_ ? config.file_path : config.device);
  try {
    if (file_source_) {
      camera::FileSourceParams p;
      p.path = config.file_path;
      p.rate_hz = config.frame_rate;
      p.loop = config.loop;
      p.start_index = config.start_index;
      auto src = std::make_unique<camera::FileFrameSource>(p);
      src->start();
      source_ = std::move(src);
      v4l2_ = nullptr;
      playback_start_ = std::chrono::steady_clock::now();
      playback_start_ros_ = ros::Time::now();
      published_file_frames_ = 0;
    } else {
      camera::CaptureParams p;
      p.device = config.device;
      p.width = config.width;
      p.height = config.height;
      p.rate_hz = config.frame_rate;
      p.pixel_format = pixelFormatFrom(config.pixel_format);
      p.buffer_count = config.buffer_count;
      auto cap = std::make_unique<camera::V4l2Capture>(p);
      cap->start();
      v4l2_ = cap.get();
      source_ = std::move(cap);
      min_rate_hz_ = 0.9 * source_->rateHz();
      max_rate_hz_ = 1.1 * source_->rateHz();
    }
  } catch (const camera::CameraError& e) {
    source_.reset();
    v4l2_ = nullptr;
    ++open_failures_;
    state_ = std::string(camera::toString(e.kind()));
    // The first failure is an error; repeats (waiting for a replug) are throttled.
    const ros::WallTime now = ros::WallTime::now();
    if (last_error_ != e.what()) {
      NODELET_ERROR("camera: %s (retrying every %.1f s)", e.what(), reconnect_period_s_);
      last_failure_log_ = now;
    } else if ((now - last_failure_log_).toSec() > 30.0) {
      NODELET_ERROR("camera: still failing after %llu attempts: %s",
                    static_cast<unsigned long long>(open_failures_), e.what());
      last_failure_log_ = now;
    }
    last_error_ = e.what();
    return;
  }
  source_text_ = source_->description();
  state_ = "streaming";
  if (v4l2_ != nullptr) {
    NODELET_INFO("camera: %s offers %s", config.device.c_str(),
                 camera::describeModes(v4l2_->offeredModes()).c_str());
  }
  if (lost_) {
    NODELET_WARN("camera: %s back after %.1f s", source_text_.c_str(),
                 (ros::WallTime::now() - lost_since_).toSec());
    lost_ = false;
  } else {
    NODELET_INFO("camera: streaming %s", source_text_.c_str());
  }
  last_error_.clear();
  stamper_.reset();
  size_mismatch_warned_ = false;
}

void CameraDriverNodelet::closeSource() {
  if (source_) source_->stop();
  source_.reset();
  v4l2_ = nullptr;
}

ros::Time CameraDriverNodelet::stampFor(const camera::FrameInfo& info, ros::Time* now) {
  // One reading of ROS time bracketed by two monotonic readings feeds the offset estimate;
  // the frame's own monotonic capture stamp is converted with it.
  const double before = monotonicNowS();
  *now = ros::Time::now();
  const double after = monotonicNowS();
  return ros::Time(stamper_.stamp(info, before, now->toSec(), after).stamp_s);
}

sensor_msgs::CameraInfoPtr CameraDriverNodelet::cameraInfoFor(const sensor_msgs::Image& image) {
  auto info = boost::make_shared<sensor_msgs::CameraInfo>(info_manager_->getCameraInfo());
  info->header = image.header;
  if (info->width == image.width && info->height == image.height) return info;
  // The calibration is for another size: scale it (binning/cropping are not modelled), so that
  // K never describes the wrong image, and say so.
  if (info->width > 0 && info->height > 0) {
    const double sx = static_cast<double>(image.width) / info->width;
    const double sy = static_cast<double>(image.height) / info->height;
    for (int k : {0, 2}) info->K[k] *= sx;
    for (int k : {4, 5}) info->K[k] *= sy;
    for (int k : {0, 2, 3}) info->P[k] *= sx;
    for (int k : {5, 6, 7}) info->P[k] *= sy;
    calibration_note_ = "calibration is for " + std::to_string(info->width) + "x" +
                        std::to_string(info->height) + ", scaled to the image";
  } else {
    calibration_note_ = "camera is not calibrated (camera_info_url)";
  }
  if (!size_mismatch_warned_) {
    NODELET_WARN("camera: %s (%ux%u)", calibration_note_.c_str(), image.width, image.height);
    size_mismatch_warned_ = true;
  }
  info->width = image.width;
  info->height = image.height;
  return info;
}

void CameraDriverNodelet::grabAndPublish(const CameraDriverConfig& config) {
  const int w = source_->width(), h = source_->height();
  if (file_source_) {
    // Pace playback on the steady clock: frame n is due n / rate after the start. A late
    // frame is published at once (every recorded frame is kept) and counted.
    const auto due =
        playback_start_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                              std::chrono::duration<double>(
                                  static_cast<double>(published_file_frames_) / config.frame_rate));
    const double wait =
        std::chrono::duration<double>(due - std::chrono::steady_clock::now()).count();
    if (wait > 0.0) {
      sleepFor(std::min(wait, 0.05));
      if (wait > 0.05) return;  // come back through the loop: reconfigure may be pending
    } else if (wait < -2.0 / config.frame_rate) {
      ++late_frames_;
    }
  }
  if (!next_image_ || next_image_->width != static_cast<uint32_t>(w) ||
      next_image_->height != static_cast<uint32_t>(h)) {
    next_image_ = boost::make_shared<sensor_msgs::Image>();
    next_image_->width = static_cast<uint32_t>(w);
    next_image_->height = static_cast<uint32_t>(h);
    next_image_->step = static_cast<uint32_t>(w);
    next_image_->encoding = sensor_msgs::image_encodings::MONO8;
    next_image_->data.resize(static_cast<size_t>(w) * h);
  }
  // The source writes straight into the message's storage: no copy between here and publish.
  cv::Mat view(h, w, CV_8UC1, next_image_->data.data(), static_cast<size_t>(w));
  camera::FrameInfo info;
  const camera::GrabResult r = source_->grab(grab_timeout_s_, &view, &info);
  switch (r.status) {
    case camera::GrabStatus::kFrame:
      break;
    case camera::GrabStatus::kTimeout:
      ++timeouts_;
      NODELET_WARN_THROTTLE(5.0, "camera: %s", r.message.c_str());
      return;
    case camera::GrabStatus::kTransientError:
      ++corrupt_;
      NODELET_WARN_THROTTLE(5.0, "camera: %s", r.message.c_str());
      return;
    case camera::GrabStatus::kEndOfStream:
      NODELET_INFO("camera: %s; publishing stops (set loop to replay)", r.message.c_str());
      state_ = "end of footage";
      end_of_stream_ = true;
      return;
    case camera::GrabStatus::kFailed:
      ++losses_;
      NODELET_ERROR("camera: %s; closing it, retrying every %.1f s", r.message.c_str(),
                    reconnect_period_s_);
      last_error_ = r.message;
      state_ = "device lost";
      lost_ = true;
      lost_since_ = ros::WallTime::now();
      closeSource();
      next_open_attempt_ = std::chrono::steady_clock::now() +
                           std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                               std::chrono::duration<double>(reconnect_period_s_));
      return;
  }
  if (view.data != next_image_->data.data()) {
    // The source produced another size than it announced: copy once rather than drop it.
    next_image_->width = static_cast<uint32_t>(view.cols);
    next_image_->height = static_cast<uint32_t>(view.rows);
    next_image_->step = static_cast<uint32_t>(view.cols);
    next_image_->data.assign(view.datastart, view.dataend);
  }
  ros::Time now;
  if (file_source_) {
    now = ros::Time::now();
    next_image_->header.stamp = playback_start_ros_ + ros::Duration(info.stamp_s);
    ++published_file_frames_;
  } else {
    next_image_->header.stamp = stampFor(info, &now);
    dropped_ += info.dropped;
    if (info.dropped > 0) {
      NODELET_WARN_THROTTLE(5.0, "camera: %u frame(s) dropped before sequence %u", info.dropped,
                            info.sequence);
    }
  }
  const double latency = (now - next_image_->header.stamp).toSec();
  latency_sum_s_ += latency;
  latency_max_s_ = std::max(latency_max_s_, latency);
  ++latency_count_;
  next_image_->header.frame_id = frame_id_;
  next_image_->header.seq = info.sequence;
  pub_.publish(next_image_, cameraInfoFor(*next_image_));
  next_image_.reset();  // published messages are shared with subscribers: never reuse
  ++published_;
  frequency_->tick();
}

void CameraDriverNodelet::diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  using diagnostic_msgs::DiagnosticStatus;
  if (source_) {
    if (dropped_ > dropped_reported_) {
      stat.summaryf(DiagnosticStatus::WARN, "%s: %llu frame(s) dropped since the last report",
                    source_text_.c_str(),
                    static_cast<unsigned long long>(dropped_ - dropped_reported_));
    } else if (state_ == "end of footage") {
      stat.summary(DiagnosticStatus::OK, "end of footage " + source_text_);
    } else {
      stat.summary(DiagnosticStatus::OK, "streaming " + source_text_);
    }
  } else if (state_ == "starting") {
    stat.summary(DiagnosticStatus::WARN, "starting");
  } else {
    stat.summary(DiagnosticStatus::ERROR, state_ + ": " + last_error_);
  }
  dropped_reported_ = dropped_;
  stat.add("state", state_);
  stat.add("source", source_text_);
  stat.add("frames published", published_);
  stat.add("frames dropped (sequence gaps)", dropped_);
  stat.add("corrupt frames or dequeue errors", corrupt_);
  stat.add("timeouts", timeouts_);
  stat.add("open failures", open_failures_);
  stat.add("streams lost", losses_);
  stat.add("frames stamped on receipt (no usable driver stamp)", stamper_.fallbacks());
  stat.add("file frames published late", late_frames_);
  if (stamper_.clock().valid()) {
    stat.addf("monotonic to ROS offset [s]", "%.6f", stamper_.clock().offsetS());
    stat.addf("offset uncertainty [us]", "%.1f", 1e6 * stamper_.clock().uncertaintyS());
    stat.add("ROS clock jumps", stamper_.clock().jumps());
  }
  if (latency_count_ > 0) {
    stat.addf("capture to publish latency mean [ms]", "%.2f",
              1e3 * latency_sum_s_ / latency_count_);
    stat.addf("capture to publish latency max [ms]", "%.2f", 1e3 * latency_max_s_);
  }
  latency_sum_s_ = 0.0;
  latency_max_s_ = 0.0;
  latency_count_ = 0;
  if (!controls_text_.empty()) stat.add("controls", controls_text_);
  if (!calibration_note_.empty()) stat.add("calibration", calibration_note_);
  if (!last_error_.empty()) stat.add("last error", last_error_);
}

}  // namespace pole_quad

PLUGINLIB_EXPORT_CLASS(pole_quad::CameraDriverNodelet, nodelet::Nodelet)
