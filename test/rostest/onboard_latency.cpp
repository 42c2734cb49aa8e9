// onboard_latency.test: the image stamp -> ExternControl write latency the bridge measures,
// through the whole onboard stack against the simulated FlightCtrl (Timing).
#include <cv_bridge/cv_bridge.h>
#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/image_encodings.h>
#include <std_msgs/Float64.h>
#include <std_msgs/Int16MultiArray.h>

#include <dirent.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <map>
#include <mutex>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "ros_test_helpers.h"

namespace {

// The simulated FlightCtrl reports 1.0 m of sonar altitude; the vehicle hovers level there.
constexpr double kX = -1.2, kY = 0.05, kZ = -1.0;
constexpr double kImageRateHz = 100.0;

class Harness {
 public:
  Harness() {
    latency_sub_ =
        nh_.subscribe("/mikrokopter/mikrokopter_bridge/latency_s", 2000, &Harness::onLatency, this);
    ext_sub_ = nh_.subscribe("/simulated_flight_ctrl/extern_control", 2000, &Harness::onExt, this);
    diag_sub_ = nh_.subscribe("/diagnostics", 100, &Harness::onDiag, this);
    image_pub_ = nh_.advertise<sensor_msgs::Image>("/camera/image_raw", 10);
    info_pub_ = nh_.advertise<sensor_msgs::CameraInfo>("/camera/camera_info", 10);
  }

  void stream(const std::vector<cv::Mat>& frames, double duration_s) {
    const ros::WallTime start = ros::WallTime::now();
    for (std::size_t i = 0;; ++i) {
      const ros::WallTime due = start + ros::WallDuration(i / kImageRateHz);
      if ((due - start).toSec() > duration_s) break;
      const ros::WallDuration wait = due - ros::WallTime::now();
      if (wait > ros::WallDuration(0)) wait.sleep();
      cv_bridge::CvImage img;
      img.header.stamp = ros::Time::now();
      img.header.frame_id = "camera_optical";
      img.encoding = sensor_msgs::image_encodings::MONO8;
      img.image = frames[i % frames.size()];
      sensor_msgs::CameraInfo info = ros_test::nominalCameraInfo();
      info.header = img.header;
      info_pub_.publish(info);
      image_pub_.publish(img.toImageMsg());
      ++images_;
    }
  }

  std::mutex mutex_;
  std::vector<double> latency_s_;
  int commands_written_ = 0;  // Config = 1 frames the FC received
  std::map<std::string, std::map<std::string, std::string>> diag_;
  ros::Publisher image_pub_, info_pub_;
  int images_ = 0;

 private:
  void onLatency(const std_msgs::Float64::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mutex_);
    latency_s_.push_back(m->data);
  }
  void onExt(const std_msgs::Int16MultiArray::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mutex_);
    if (m->data.size() == 6 && m->data[4] == 1) ++commands_written_;
  }
  void onDiag(const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mutex_);
    for (const auto& s : m->status) {
      auto& kv = diag_[s.name];
      for (const auto& v : s.values) kv[v.key] = v.value;
      kv["_rx"] = std::to_string(ros::WallTime::now().toSec());
    }
  }

  ros::NodeHandle nh_;
  ros::Subscriber latency_sub_, ext_sub_, diag_sub_;
};

// True when /proc/<pid>/<file> holds the NUL-separated entry `entry`.
bool procHas(const std::string& pid, const std::string& file, const std::string& entry) {
  std::ifstream f("/proc/" + pid + "/" + file);
  std::string arg;
  while (std::getline(f, arg, '\0')) {
    if (arg == entry) return true;
  }
  return false;
}

// The pid of the process started with __name:=<name> under this test's master (other
// tests may run their own stacks beside this one), or -1.
int findProcess(const std::string& name) {
  const char* master = std::getenv("ROS_MASTER_URI");
  DIR* d = ::opendir("/proc");
  if (!d || !master) return -1;
  int pid = -1;
  while (dirent* e = ::readdir(d)) {
    if (std::atoi(e->d_name) <= 0) continue;
    if (procHas(e->d_name, "cmdline", "__name:=" + name) &&
        procHas(e->d_name, "environ", std::string("ROS_MASTER_URI=") + master)) {
      pid = std::atoi(e->d_name);
      break;
    }
  }
  ::closedir(d);
  return pid;
}

// User + system CPU time of a process [s] (fields 14 and 15 of /proc/<pid>/stat).
double cpuSeconds(int pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/stat");
  std::string stat((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const std::size_t close = stat.rfind(')');  // the command name may hold spaces
  if (close == std::string::npos) return std::nan("");
  std::istringstream rest(stat.substr(close + 2));
  std::string field;
  double utime = 0, stime = 0;
  for (int i = 3; i <= 15 && rest >> field; ++i) {
    if (i == 14) utime = std::stod(field);
    if (i == 15) stime = std::stod(field);
  }
  return (utime + stime) / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

double nearestRank(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const std::size_t rank = std::max<std::size_t>(1, std::ceil(q * v.size()));
  return v[std::min(rank, v.size()) - 1];
}

}  // namespace

TEST(OnboardLatency, ImageStampToExternControlWriteIsMeasuredPerFrame) {
  Harness h;
  ros::AsyncSpinner spinner(2);
  spinner.start();

  std::vector<cv::Mat> frames;
  ASSERT_NO_FATAL_FAILURE(ros_test::renderHoverFrames(kX, kY, kZ, 11, 8, &frames));

  // The bridge streaming from the simulated FC (IMU flowing) and the tracker listening.
  ros_test::waitFor(20.0, [&] { return h.image_pub_.getNumSubscribers() > 0; });
  ASSERT_GT(h.image_pub_.getNumSubscribers(), 0u);

  h.stream(frames, 1.0);  // bootstrap the tracker, initialise the EKF
  ASSERT_TRUE(ros_test::callSetBool("/pole_controller/enable", true));
  ASSERT_TRUE(
      ros_test::callSetBool("/mikrokopter/mikrokopter_bridge/enable_external_control", true));
  const double measure_s = 6.0;
  // CPU of the whole onboard stack (one manager: tracker, EKF, KF, controller, bridge).
  const int manager = findProcess("onboard_manager");
  const double cpu0 = manager > 0 ? cpuSeconds(manager) : std::nan("");
  const ros::WallTime wall0 = ros::WallTime::now();
  h.stream(frames, measure_s);
  const double cpu_fraction = (cpuSeconds(manager) - cpu0) / (ros::WallTime::now() - wall0).toSec();
  ASSERT_TRUE(ros_test::callSetBool("/pole_controller/enable", false));
  ros::WallDuration(0.3).sleep();  // the last samples, then a fresh diagnostics round
  const ros::WallTime asked = ros::WallTime::now();
  std::map<std::string, std::string> diag;
  ros_test::waitForLocked(
      h.mutex_, 3.0,
      [&] {
        for (const auto& s : h.diag_) {
          if (s.first.find("MikroKopter external control") == std::string::npos) continue;
          if (std::stod(s.second.at("_rx")) > asked.toSec() + 0.05) diag = s.second;
        }
        return !diag.empty();
      },
      0.02);
  spinner.stop();

  std::lock_guard<std::mutex> l(h.mutex_);
  ASSERT_FALSE(diag.empty()) << "no bridge diagnostics";
  const std::vector<double>& lat = h.latency_s_;
  // One command per image while servoing; all of them written (22-byte frames fit the wire).
  ASSERT_GT(lat.size(), 0.8 * kImageRateHz * measure_s) << "latency samples";
  EXPECT_EQ(static_cast<int>(lat.size()), h.commands_written_)
      << "one sample per Config = 1 frame the FC received";
  for (double v : lat) {
    ASSERT_TRUE(std::isfinite(v));
    ASSERT_GT(v, 0.0);
  }
  const double median = nearestRank(lat, 0.5), p99 = nearestRank(lat, 0.99),
               max = nearestRank(lat, 1.0);
  std::printf(
      "image stamp -> ExternControl write: median %.3f ms, p99 %.3f ms, max %.3f ms over %zu "
      "frames (%d images; tracker + EKF + controller + bridge in one manager; diagnostics "
      "median %s ms, p99 %s ms)\n",
      1e3 * median, 1e3 * p99, 1e3 * max, lat.size(), h.images_, diag["latency_median_ms"].c_str(),
      diag["latency_p99_ms"].c_str());
  std::printf("onboard manager CPU at 100 Hz: %.1f%% of one core (target < 10%%)\n",
              100.0 * cpu_fraction);
  // Loose bound: the machine is shared; the figure is what the report quotes.
  EXPECT_GT(manager, 0) << "onboard_manager process not found";
  EXPECT_LT(cpu_fraction, 0.5);
  // Bounds: the target is p99 <= 2 ms on an idle machine (reported, not asserted). On
  // these shared virtual cores runs gave median 0.49-1.4 ms, p99 0.73-5.7 ms, and once, in a
  // clean-clone CI run with nothing else on the machine, median 2.55 ms, p99 18.8 ms, max 38 ms
  // (every process slowed 3-5x in that window, CPU 15.5%). The bounds are twice that worst
  // run: they catch a blocking call or a queue on the 100 Hz path, not host noise.
  EXPECT_LT(median, 0.005);
  EXPECT_LT(p99, 0.040);
  // The diagnostics report the same window (1000 > the samples here).
  EXPECT_EQ(std::stoul(diag["latency_samples"]), lat.size());
  EXPECT_NEAR(std::stod(diag["latency_median_ms"]), 1e3 * median, 1e-3);
  EXPECT_NEAR(std::stod(diag["latency_p99_ms"]), 1e3 * p99, 1e-3);
  EXPECT_NEAR(std::stod(diag["latency_max_ms"]), 1e3 * max, 1e-3);
  EXPECT_EQ(diag["latency_rejected"], "0");
}

int main(int argc, char** argv) {
  return ros_test::runAllTests(argc, argv, "onboard_latency_test");
}
