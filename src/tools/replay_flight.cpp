// replay_flight: deterministic replay of a recorded flight. Reads BAG with the
// rosbag C++ API in recorded order, feeds mikrokopter/imu, mikrokopter/sonar and either
// camera/image_raw (--retrack: the core tracker runs again) or the recorded pole/lines to
// evaluation::FlightReplayer (the onboard nodelets' cycle, no threads, no clock) and writes a
// new bag: every recorded message except images (unless --keep-images), the recorded
// estimation/{horizontal,altitude} (and pole/lines when re-tracking) renamed under
// recorded/, and the replayed ones under their own names, so that evaluate_flight judges the
// replay; the same for the delayed cores' estimation/{horizontal,altitude}_delayed, which a
// replay of the recorded lines reproduces bit for bit (the cores depend on the stamps alone).
// Results are bit-identical run to run.
//   replay_flight BAG --out NEW_BAG|DIR [--retrack] [--config DIR] [--imu-frame F]
//                 [--keep-images] [--no-check] [--start-from-recorded]
// --start-from-recorded: each filter continues from its first recorded estimate (of the delayed
// core when the bag has it) instead of starting from the bag's first lines, for a bag whose
// recording began mid-flight.
// --config: the directory of pole_tracker.yaml, horizontal_ekf.yaml, altitude_kf.yaml
// (default: the package's config/). The calibration is the bag's first valid
// camera/camera_info (K and D, as the tracker and EKF nodelets read it), else the config's
// camera/* (K only). Exit: 0 done; 1 bad usage, unreadable bag or config,
// unwritable output; 2 replayed, but the bag lacked what the replay needs (named).
#include <cv_bridge/cv_bridge.h>
#include <ros/package.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/Range.h>
#include <sensor_msgs/image_encodings.h>

#include <boost/filesystem.hpp>
#include <boost/program_options.hpp>
#include <chrono>
#include <ctime>
#include <iostream>
#include <map>
#include <set>

#include "pole_quad/FilterState.h"
#include "pole_quad/PoleLines.h"
#include "pole_quad/bag/bag_file_check.h"
#include "pole_quad/evaluation/flight_replayer.h"
#include "pole_quad/evaluation/innovation_whiteness.h"
#include "pole_quad/geometry/lens_model.h"
#include "ros_adapters/flight_bag.h"
#include "ros_adapters/ros_conventions.h"
#include "tools/tool_options.h"

namespace po = boost::program_options;
namespace ev = pole_quad::evaluation;
namespace fs = boost::filesystem;
namespace tools = pole_quad::tools;
using Ekf = pole_quad::estimation::HorizontalEkf;
using pole_quad::tools::bareTopic;

namespace {

// After the last input topic's first message, the join waits this long: past the horizon
// within which the filters still order inputs (estimation_params.h), with a margin [s].
constexpr double kJoinMarginS = 0.2;

template <int N>
pole_quad::FilterState filterState(double t, const std::vector<std::string>& names,
                                   const Eigen::Matrix<double, N, 1>& x,
                                   const Eigen::Matrix<double, N, N>& P, std::uint64_t updates,
                                   std::uint64_t rejections) {
  pole_quad::FilterState s;
  s.header.stamp = ros::Time(t);
  s.header.frame_id = "pole_ned";
  s.names = names;
  s.state.assign(x.data(), x.data() + N);
  s.covariance.resize(N * N);
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) s.covariance[N * i + j] = P(i, j);
  s.updates = static_cast<uint32_t>(updates);
  s.rejections = static_cast<uint32_t>(rejections);
  return s;
}

void fillLine(const pole_quad::vision::LineMeasurement& m, pole_quad::PoleLine* l) {
  l->alpha = m.line.alpha;
  l->beta = m.line.beta;
  for (int i = 0; i < 4; ++i) l->covariance[i] = m.covariance(i / 2, i % 2);
  l->inliers = static_cast<uint16_t>(std::max(0, std::min(65535, m.inliers)));
  l->inlier_ratio = static_cast<float>(m.inlier_ratio);
}

}  // namespace

int main(int argc, char** argv) {
  std::string in_path, out, config, imu_frame_name = "paper_frd";
  bool retrack = false, keep_images = false, no_check = false, start_from_recorded = false;
  po::options_description opts("replay_flight BAG --out NEW_BAG|DIR [options]");
  opts.add_options()("help,h", "this help")("out", po::value(&out),
                                            "output bag, or a directory for BAG_replay.bag")(
      "retrack", po::bool_switch(&retrack), "re-run the tracker on camera/image_raw")(
      "start-from-recorded", po::bool_switch(&start_from_recorded),
      "continue from the first recorded estimates instead of starting afresh (to reproduce "
      "the onboard estimates: scripts/replay_agreement)")(
      "config", po::value(&config), "directory of the YAML files (default: the package's config)")(
      "imu-frame", po::value(&imu_frame_name), "paper_frd (the bridge) | rep103_flu")(
      "keep-images", po::bool_switch(&keep_images), "copy camera/image_raw to the output")(
      "no-check", po::bool_switch(&no_check),
      "skip the structural check of BAG (a trusted bag: saves reading it twice)")(
      "bag", po::value(&in_path), "input bag");
  po::positional_options_description pos;
  pos.add("bag", 1);
  po::variables_map vm;
  if (const auto stop = tools::parseCommandLine(argc, argv, "replay_flight", opts, 1, &vm, &pos))
    return *stop;
  if (in_path.empty() || out.empty())
    return tools::usageError("replay_flight", "give BAG and --out NEW_BAG|DIR", opts, 1);
  pole_quad::ros_conventions::ImuFrame imu_frame;
  if (!pole_quad::ros_conventions::parseImuFrame(imu_frame_name, &imu_frame)) {
    std::cerr << "replay_flight: --imu-frame must be paper_frd or rep103_flu\n";
    return 1;
  }
  if (fs::is_directory(out) || out.back() == '/') {
    fs::create_directories(out);
    std::string stem = fs::path(in_path).stem().string();
    out = (fs::path(out) / (stem + "_replay.bag")).string();
  }
  if (fs::exists(out) && fs::exists(in_path) && fs::equivalent(out, in_path)) {
    std::cerr << "replay_flight: --out must not be the input bag\n";
    return 1;
  }

  // rosbag trusts the file's lengths and offsets (a corrupted bag overflows its buffers:
  // test/fuzz/fuzz_bag.cpp): refuse a malformed bag with a message first.
  if (!no_check) {
    pole_quad::bag::BagCheckParams check;
    check.allow_compressed_chunks = true;
    std::string why;
    if (!pole_quad::bag::checkBagFile(in_path, &why, check)) {
      std::cerr << "replay_flight: cannot open bag " << in_path << ": " << why << "\n";
      return 1;
    }
  }
  rosbag::Bag in, bag_out;
  try {
    in.open(in_path, rosbag::bagmode::Read);
  } catch (const std::exception& e) {
    std::cerr << "replay_flight: cannot open bag " << in_path << ": " << e.what() << "\n";
    return 1;
  }
  if (config.empty()) {
    const std::string pkg = ros::package::getPath("pole_quad");
    if (pkg.empty()) {
      std::cerr << "replay_flight: package pole_quad not found (source devel/setup.bash) and "
                   "no --config DIR given\n";
      return 1;
    }
    config = pkg + "/config";
  }
  ev::ReplayParams params;
  std::string error;
  if (!ev::loadReplayConfig(config, &params, &error)) {
    std::cerr << "replay_flight: " << error << "\n";
    return 1;
  }
  // The calibration the onboard tracker and EKF used: the bag's camera/camera_info (K and D,
  // read as the nodelets read it), else the config's camera/* (K only, an ideal lens).
  std::string calibration = "config camera/* (K only; the bag has no camera/camera_info)";
  std::uint64_t camera_infos_refused = 0, camera_infos_differing = 0;
  try {
    bool have_camera = false;
    rosbag::View infos(in, [](const rosbag::ConnectionInfo* c) {
      return bareTopic(c->topic) == "camera/camera_info";
    });
    for (const rosbag::MessageInstance& mi : infos) {
      const sensor_msgs::CameraInfo::ConstPtr m = mi.instantiate<sensor_msgs::CameraInfo>();
      if (!m) continue;
      pole_quad::geometry::CameraIntrinsics c;
      const std::string why = pole_quad::geometry::cameraFromCalibration(
          m->K.data(), m->D, m->distortion_model, static_cast<int>(m->width),
          static_cast<int>(m->height), &c);
      if (!why.empty()) {
        if (camera_infos_refused++ == 0)
          std::cerr << "replay_flight: camera/camera_info refused (" << why << ")\n";
        continue;
      }
      if (!have_camera) {
        params.camera = c;
        params.ekf.camera = c;
        have_camera = true;
        char text[200];
        std::snprintf(text, sizeof(text),
                      "camera/camera_info %dx%d fx %.1f fy %.1f u0 %.1f v0 %.1f, D %g %g %g %g %g",
                      c.width, c.height, c.fx, c.fy, c.u0, c.v0, c.distortion.k1, c.distortion.k2,
                      c.distortion.p1, c.distortion.p2, c.distortion.k3);
        calibration = text;
      } else {
        const auto& p = params.camera;
        const auto &a = p.distortion, &b = c.distortion;
        if (p.fx != c.fx || p.fy != c.fy || p.u0 != c.u0 || p.v0 != c.v0 || p.width != c.width ||
            p.height != c.height || a.k1 != b.k1 || a.k2 != b.k2 || a.p1 != b.p1 || a.p2 != b.p2 ||
            a.k3 != b.k3)
          ++camera_infos_differing;
      }
    }
  } catch (const std::exception& e) {
    std::cerr << "replay_flight: reading camera/camera_info of " << in_path << ": " << e.what()
              << "\n";
    return 1;
  }
  try {
    bag_out.open(out, rosbag::bagmode::Write);
  } catch (const std::exception& e) {
    std::cerr << "replay_flight: cannot write " << out << ": " << e.what() << "\n";
    return 1;
  }
  std::unique_ptr<ev::FlightReplayer> replayer;
  try {
    replayer.reset(new ev::FlightReplayer(params));
  } catch (const std::invalid_argument& e) {
    std::cerr << "replay_flight: " << e.what() << "\n";
    return 1;
  }

  // Outputs are written at the record time of the message that produced them.
  ros::Time now;
  std::vector<double> nis[2];
  constexpr int kH = pole_quad::estimation::HorizontalEkf::kStateSize;

  replayer->on_horizontal = [&](const ev::ReplayHorizontal& h) {
    for (int i = 0; i < 2; ++i) nis[i].push_back(h.line_nis[i]);
    bag_out.write(
        "/estimation/horizontal", now,
        filterState<Ekf::kStateSize>(h.t, Ekf::stateNames(), h.x, h.P, h.updates, h.rejections));
  };
  replayer->on_altitude = [&](const ev::ReplayAltitude& a) {
    bag_out.write("/estimation/altitude", now,
                  filterState<2>(a.t, {"z_m", "vz_mps"}, a.x, a.P, a.updates, a.rejections));
  };
  replayer->on_horizontal_delayed = [&](const ev::ReplayHorizontal& h) {
    bag_out.write("/estimation/horizontal_delayed", now,
                  filterState<kH>(h.t, Ekf::stateNames(), h.x, h.P, h.updates, h.rejections));
  };
  replayer->on_altitude_delayed = [&](const ev::ReplayAltitude& a) {
    bag_out.write("/estimation/altitude_delayed", now,
                  filterState<2>(a.t, {"z_m", "vz_mps"}, a.x, a.P, a.updates, a.rejections));
  };
  std_msgs::Header image_header;
  replayer->on_lines = [&](const ev::ReplayLines& l) {
    pole_quad::PoleLines m;
    m.header = image_header;
    m.status = static_cast<uint8_t>(l.result.status);
    fillLine(l.result.lines[0], &m.left);
    fillLine(l.result.lines[1], &m.right);
    bag_out.write("/pole/lines", now, m);
  };

  const std::set<std::string> replaced = {
      "estimation/horizontal",          "estimation/altitude",
      "estimation/horizontal/odometry", "estimation/altitude/odometry",
      "estimation/horizontal_delayed",  "estimation/altitude_delayed"};
  std::uint64_t imu_refused = 0, images_refused = 0, copied = 0;
  bool joined_horizontal = false, joined_altitude = false;
  std::set<std::string> seen;
  const auto wall0 = std::chrono::steady_clock::now();
  const std::clock_t cpu0 = std::clock();  // the machine may be shared: CPU time too
  double bag_span_s = 0.0;
  try {
    rosbag::View view(in);
    bag_span_s = (view.getEndTime() - view.getBeginTime()).toSec();
    if (start_from_recorded) {
      // Join from the delayed cores' first states when the bag has them (what the replay then
      // reproduces), else from the first published estimates (older bags). Given before any
      // input, so the cores take them exactly when they pass their stamps.
      std::set<std::string> topics;
      for (const rosbag::ConnectionInfo* c : view.getConnections()) {
        topics.insert(bareTopic(c->topic));
      }
      // A recorder subscribes topic by topic: its first inputs may lack another topic's. Join
      // where the bag holds every input topic (from its first stamp on, plus a margin).
      std::map<std::string, double> first_input_s;
      for (const rosbag::MessageInstance& mi : rosbag::View(in)) {
        const std::string t = bareTopic(mi.getTopic());
        if (first_input_s.count(t) ||
            (t != "mikrokopter/imu" && t != "mikrokopter/sonar" && t != "pole/lines")) {
          continue;
        }
        const auto imu = mi.instantiate<sensor_msgs::Imu>();
        const auto sonar = mi.instantiate<sensor_msgs::Range>();
        const auto lines = mi.instantiate<pole_quad::PoleLines>();
        first_input_s[t] = imu     ? imu->header.stamp.toSec()
                           : sonar ? sonar->header.stamp.toSec()
                           : lines ? lines->header.stamp.toSec()
                                   : 0.0;
        if (first_input_s.size() == 3) break;
      }
      double join_after_s = -1e300;
      for (const auto& [t, s0] : first_input_s) join_after_s = std::max(join_after_s, s0);
      join_after_s += kJoinMarginS;
      for (const bool horizontal : {true, false}) {
        const std::string name = horizontal ? "estimation/horizontal" : "estimation/altitude";
        const std::string join = topics.count(name + "_delayed") ? name + "_delayed" : name;
        const std::size_t n = horizontal ? kH : 2;
        // The last state of the first stamp past join_after_s: an IMU sample and the echo of
        // its stamp give two states at one stamp, and the cores join after both.
        pole_quad::FilterState::ConstPtr chosen;
        for (const rosbag::MessageInstance& mi : rosbag::View(in)) {
          if (bareTopic(mi.getTopic()) != join) continue;
          const pole_quad::FilterState::ConstPtr m = mi.instantiate<pole_quad::FilterState>();
          if (!m || m->state.size() != n || m->covariance.size() != n * n) continue;
          if (m->header.stamp.toSec() < join_after_s) continue;
          if (chosen && m->header.stamp != chosen->header.stamp) break;
          chosen = m;
        }
        if (!chosen) continue;
        const double t = chosen->header.stamp.toSec();
        if (horizontal) {
          replayer->startHorizontalFrom(
              t, Eigen::Map<const Eigen::Matrix<double, kH, 1>>(chosen->state.data()),
              Eigen::Map<const Eigen::Matrix<double, kH, kH, Eigen::RowMajor>>(
                  chosen->covariance.data()));
          joined_horizontal = true;
        } else {
          replayer->startAltitudeFrom(
              t, Eigen::Map<const Eigen::Vector2d>(chosen->state.data()),
              Eigen::Map<const Eigen::Matrix<double, 2, 2, Eigen::RowMajor>>(
                  chosen->covariance.data()));
          joined_altitude = true;
        }
      }
    }
    for (const rosbag::MessageInstance& mi : view) {
      const std::string topic = bareTopic(mi.getTopic());
      seen.insert(topic);
      now = mi.getTime();
      if (topic == "mikrokopter/imu") {
        const sensor_msgs::Imu::ConstPtr m = mi.instantiate<sensor_msgs::Imu>();
        pole_quad::estimation::ImuSample s;
        if (m && pole_quad::ros_conventions::imuSampleFromMsg(*m, imu_frame, &s)) {
          replayer->imu(s);
        } else {
          ++imu_refused;
        }
      } else if (topic == "mikrokopter/sonar") {
        const sensor_msgs::Range::ConstPtr m = mi.instantiate<sensor_msgs::Range>();
        if (m) replayer->sonar(m->header.stamp.toSec(), m->range);
      } else if (topic == "camera/image_raw" && retrack) {
        const sensor_msgs::Image::ConstPtr m = mi.instantiate<sensor_msgs::Image>();
        if (!m) continue;
        image_header = m->header;
        cv_bridge::CvImageConstPtr cv;
        try {
          cv = cv_bridge::toCvShare(m, sensor_msgs::image_encodings::MONO8);
        } catch (const cv_bridge::Exception&) {
          ++images_refused;  // the tracker counts the empty image as a bad image
        }
        replayer->image(m->header.stamp.toSec(), cv ? cv->image : cv::Mat());
      } else if (topic == "pole/lines" && !retrack) {
        const pole_quad::PoleLines::ConstPtr m = mi.instantiate<pole_quad::PoleLines>();
        if (!m) continue;
        pole_quad::estimation::LineMeasurement z;
        z.stamp_s = m->header.stamp.toSec();
        const pole_quad::PoleLine* edges[2] = {&m->left, &m->right};
        for (int i = 0; i < 2; ++i) {
          z.lines[i].alpha = edges[i]->alpha;
          z.lines[i].beta = edges[i]->beta;
          for (int k = 0; k < 4; ++k) z.covariance[i](k / 2, k % 2) = edges[i]->covariance[k];
        }
        bag_out.write(mi.getTopic(), now, mi);  // the replay consumed them unchanged
        ++copied;
        replayer->lines(z, m->status != pole_quad::PoleLines::STATUS_LOST);
        continue;
      }
      // Pass-through, with the recorded outputs kept apart from the replayed ones.
      if (replaced.count(topic) || (retrack && topic == "pole/lines")) {
        bag_out.write("/recorded/" + topic, now, mi);
      } else if (topic == "camera/image_raw" && !keep_images) {
        continue;
      } else {
        bag_out.write(mi.getTopic(), now, mi, mi.getConnectionHeader());
      }
      ++copied;
    }
    replayer->finish();
  } catch (const std::exception& e) {
    std::cerr << "replay_flight: reading " << in_path << ": " << e.what() << "\n";
    return 1;
  }
  bag_out.close();
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const double cpu_s = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
  const ev::ReplayCounters& c = replayer->counters();
  int rc = 0;
  for (const char* need : {"mikrokopter/imu", "mikrokopter/sonar"}) {
    if (!seen.count(need)) {
      std::cerr << "replay_flight: " << in_path << " has no " << need << "\n";
      rc = 2;
    }
  }
  const char* vision_topic = retrack ? "camera/image_raw" : "pole/lines";
  if (!seen.count(vision_topic)) {
    std::cerr << "replay_flight: " << in_path << " has no " << vision_topic
              << (retrack ? " (record images, or replay without --retrack)" : "") << "\n";
    rc = 2;
  }
  std::printf(
      "replayed %s -> %s: %.1f s of flight in %.3f s wall (%.0fx real time), %.3f s CPU "
      "(%.0fx)%s\n"
      "  imu %llu (refused %llu), sonar %llu, %s %llu, images refused %llu, copied %llu\n"
      "  horizontal: %llu published, %llu inits, %llu restarts, %llu init failures, "
      "%llu cycles before the first IMU sample; altitude: %llu published, %llu restarts\n",
      in_path.c_str(), out.c_str(), bag_span_s, wall_s, wall_s > 0 ? bag_span_s / wall_s : 0.0,
      cpu_s, cpu_s > 0 ? bag_span_s / cpu_s : 0.0, retrack ? " with re-tracking" : "",
      (unsigned long long)c.imu, (unsigned long long)imu_refused, (unsigned long long)c.sonar,
      retrack ? "frames" : "line sets", (unsigned long long)c.lines,
      (unsigned long long)images_refused, (unsigned long long)copied,
      (unsigned long long)c.horizontal_published, (unsigned long long)c.horizontal_inits,
      (unsigned long long)c.horizontal_resets, (unsigned long long)c.init_failures,
      (unsigned long long)c.cycles_without_imu, (unsigned long long)c.altitude_published,
      (unsigned long long)c.altitude_resets);
  // Innovation whiteness (no truth needed): each edge's NIS, 2 dof.
  for (int i = 0; i < 2; ++i) {
    const ev::Whiteness w = ev::innovationWhiteness(nis[i], 2, 10);
    std::printf(
        "  %s edge NIS: %d updates, mean %.2f (expect 2), %.1f %% under chi2(2) 99 %%; "
        "autocorrelation lags 1, 2, 5, 10: %.2f %.2f %.2f %.2f (white: +-%.3f), %d of 10 "
        "lags outside\n",
        i == 0 ? "left" : "right", w.samples, w.nis_mean, 100.0 * w.within_band,
        w.autocorrelation[0], w.autocorrelation[1], w.autocorrelation[4], w.autocorrelation[9],
        w.band, w.lags_outside);
  }
  const auto& hn = replayer->horizontalEstimator().counters();
  const auto& an = replayer->altitudeEstimator().counters();
  std::printf(
      "  later than the horizon (refused): horizontal %llu frames, %llu IMU samples; "
      "altitude %llu inputs\n",
      (unsigned long long)hn.frames_too_late, (unsigned long long)hn.imu_too_late,
      (unsigned long long)an.too_late);
  std::printf("  calibration: %s\n", calibration.c_str());
  if (camera_infos_refused > 0 || camera_infos_differing > 0) {
    // Onboard a new calibration applies from the next frame; the replay keeps the first.
    std::printf(
        "  camera_info: %llu refused, %llu later ones differ (not applied: the replay "
        "keeps the first)\n",
        (unsigned long long)camera_infos_refused, (unsigned long long)camera_infos_differing);
  }
  if (start_from_recorded) {
    std::printf("  joined the recorded estimates: horizontal %s, altitude %s\n",
                joined_horizontal ? "yes" : "no (none recorded)",
                joined_altitude ? "yes" : "no (none recorded)");
  }
  return rc;
}
