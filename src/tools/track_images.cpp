// track_images: runs the pole line tracker (vision/line_tracker.h) over an image sequence
// (printf-style pattern, e.g. dir/image.%04d.pgm) or a video file, bootstrapping on the
// first frame and after every loss, and writes one CSV row per frame:
//   frame,status,alpha1,beta1,alpha2,beta2,inliers1,inliers2,micros
// (line 1 the left edge, alpha in rad, beta in px of that image), and a summary: lost
// frames (by index) and the in-frame recoveries by kind. --overlay DIR writes an overlay PNG
// per frame, --overlay-video FILE an MJPG video of them. --synthetic N instead renders N
// frames of the paper's sinusoidal motion and also prints the error vs truth; --render
// SCENARIO N DIR writes N frames of a fast-motion scenario (sim/fast_motion.h) as
// DIR/image.%04d.pgm with DIR/truth.csv, to be tracked like any sequence.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "pole_quad/geometry/lens_model.h"
#include "pole_quad/sim/fast_motion.h"
#include "pole_quad/sim/pole_renderer.h"
#include "pole_quad/sim/render_motion.h"
#include "pole_quad/vision/line_tracker.h"

using namespace pole_quad;

namespace {

void printUsage(std::ostream& os) {
  os << "usage: track_images --images PATTERN|VIDEO [--camera-info FILE.yaml] "
        "[--backend ransac|visp] --out lines.csv [--overlay DIR] [--overlay-video FILE.avi]\n"
     << "       track_images --synthetic N [--backend ransac|visp] [--out lines.csv]\n"
     << "       track_images --render pan|roll|blur|low_contrast|occluded_edge|start_stop N "
        "DIR\n";
}

// A usage error: the reason and the usage on stderr, exit status 2.
int usage(const char* msg) {
  std::cerr << "error: " << msg << "\n";
  printUsage(std::cerr);
  return 2;
}

// The numbers of a "data: [a, b, ...]" line (the brackets on the same line).
std::vector<double> dataNumbers(const std::string& line, std::size_t data_pos) {
  std::string s = line.substr(data_pos + 5);
  for (char& c : s)
    if (c == '[' || c == ']' || c == ',') c = ' ';
  std::istringstream ss(s);
  std::vector<double> v;
  double x;
  while (ss >> x) v.push_back(x);
  return v;
}

// Reads a ROS camera_info YAML (camera_calibration_parsers' format): image_width,
// image_height, camera_matrix.data (K), distortion_model and distortion_coefficients.data (D),
// each data list on one line. The camera is built by geometry::cameraFromCalibration, the model
// the tracker nodelet applies to a camera_info message, so a file the nodelet would refuse (an
// unknown model, a D of the wrong length) is refused here too.
bool readCameraInfo(const std::string& path, geometry::CameraIntrinsics* cam, std::string* err) {
  std::ifstream in(path);
  if (!in) {
    *err = "cannot open camera info " + path;
    return false;
  }
  std::string line, model, block;
  int width = 0, height = 0;
  std::vector<double> k, d;
  bool have_d = false;
  while (std::getline(in, line)) {
    if (line.rfind("image_width:", 0) == 0) width = std::atoi(line.substr(12).c_str());
    if (line.rfind("image_height:", 0) == 0) height = std::atoi(line.substr(13).c_str());
    if (line.rfind("distortion_model:", 0) == 0) {
      std::istringstream ss(line.substr(17));
      ss >> model;
    }
    // A top-level key opens the block its indented "data:" belongs to.
    if (!line.empty() && line[0] != ' ' && line[0] != '#') block = line.substr(0, line.find(':'));
    const auto pos = line.find("data:");
    if (pos == std::string::npos) continue;
    if (block == "camera_matrix") {
      k = dataNumbers(line, pos);
      if (k.size() != 9) {
        *err = "camera info " + path + ": camera_matrix.data must have 9 numbers on one line";
        return false;
      }
    } else if (block == "distortion_coefficients") {
      d = dataNumbers(line, pos);
      have_d = true;
    }
  }
  if (width <= 0 || height <= 0 || k.size() != 9) {
    *err = "camera info " + path + " lacks image_width/image_height/camera_matrix";
    return false;
  }
  if (!have_d && !model.empty()) {
    *err = "camera info " + path + ": distortion_model " + model +
           " without distortion_coefficients.data";
    return false;
  }
  const std::string why = geometry::cameraFromCalibration(k.data(), d, model, width, height, cam);
  if (!why.empty()) {
    *err = "camera info " + path + " refused: " + why;
    return false;
  }
  return true;
}

std::string formatPattern(const std::string& pattern, int index) {
  std::vector<char> buf(pattern.size() + 64);
  std::snprintf(buf.data(), buf.size(), pattern.c_str(), index);
  return std::string(buf.data());
}

bool fileExists(const std::string& p) { return std::ifstream(p).good(); }

void writeRow(std::ostream& out, int frame, const vision::TrackResult& r, double micros) {
  out << frame << ',' << vision::toString(r.status);
  char buf[160];
  std::snprintf(buf, sizeof(buf), ",%.6f,%.4f,%.6f,%.4f,%d,%d,%.1f\n", r.lines[0].line.alpha,
                r.lines[0].line.beta, r.lines[1].line.alpha, r.lines[1].line.beta,
                r.lines[0].inliers, r.lines[1].inliers, micros);
  out << buf;
}

cv::Mat overlayImage(const cv::Mat& grey, const vision::TrackResult& r, double v0) {
  cv::Mat colour;
  cv::cvtColor(grey, colour, cv::COLOR_GRAY2BGR);
  if (r.valid())
    for (const auto& m : r.lines) {
      const double top = 0, bottom = grey.rows - 1;
      cv::line(colour, cv::Point2d(m.line.columnAt(top, v0), top),
               cv::Point2d(m.line.columnAt(bottom, v0), bottom), cv::Scalar(0, 255, 0), 1,
               cv::LINE_AA);
    }
  std::string label = vision::toString(r.status);
  if (r.recovery != vision::Recovery::kNone)
    label += std::string(" ") + vision::toString(r.recovery);
  cv::putText(colour, label, cv::Point(4, 14), cv::FONT_HERSHEY_PLAIN, 1.0,
              r.valid() ? (r.recovery == vision::Recovery::kNone ? cv::Scalar(0, 255, 0)
                                                                 : cv::Scalar(0, 200, 255))
                        : cv::Scalar(0, 0, 255));
  return colour;
}

// --render: a fast-motion scenario as an image sequence with its truth.
int renderScenario(const std::string& name, int frames, const std::string& dir) {
  sim::FastScenario s;
  if (!sim::fastScenarioFromName(name, &s)) return usage(("unknown scenario " + name).c_str());
  if (frames <= 0) return usage("--render needs a frame count > 0");
  std::ofstream truth(dir + "/truth.csv");
  if (!truth) {
    std::cerr << "error: cannot write " << dir << "/truth.csv (does the directory exist?)\n";
    return 1;
  }
  truth << "frame,alpha1,beta1,alpha2,beta2\n";
  const sim::FastMotionSequence seq(s, 1);
  std::mt19937 rng(7);
  for (int k = 0; k < frames; ++k) {
    sim::RenderedFrame f;
    if (!seq.frame(k, rng, &f)) {
      std::cerr << "error: frame " << k << " could not be rendered\n";
      return 1;
    }
    const std::string path = formatPattern(dir + "/image.%04d.pgm", k);
    if (!cv::imwrite(path, f.image)) {
      std::cerr << "error: cannot write " << path << "\n";
      return 1;
    }
    char buf[160];
    std::snprintf(buf, sizeof(buf), "%d,%.6f,%.4f,%.6f,%.4f\n", k, f.truth[0].alpha,
                  f.truth[0].beta, f.truth[1].alpha, f.truth[1].beta);
    truth << buf;
  }
  std::printf("rendered %d frames of %s to %s\n", frames, name.c_str(), dir.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string images, camera_info, backend = "ransac", out_path, overlay, overlay_video;
  std::string render_name, render_dir;
  int synthetic = 0, render_frames = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&](const char* what) -> std::string {
      if (i + 1 >= argc) {
        usage((std::string("missing value for ") + what).c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--images")
      images = next("--images");
    else if (a == "--camera-info")
      camera_info = next("--camera-info");
    else if (a == "--backend")
      backend = next("--backend");
    else if (a == "--out")
      out_path = next("--out");
    else if (a == "--overlay")
      overlay = next("--overlay");
    else if (a == "--overlay-video")
      overlay_video = next("--overlay-video");
    else if (a == "--render") {
      render_name = next("--render");
      render_frames = std::atoi(next("--render").c_str());
      render_dir = next("--render");
    } else if (a == "--synthetic")
      synthetic = std::atoi(next("--synthetic").c_str());
    else if (a == "-h" || a == "--help")
      return printUsage(std::cout), 0;
    else
      return usage(("unknown argument " + a).c_str());
  }
  if (!render_name.empty()) return renderScenario(render_name, render_frames, render_dir);
  vision::VisionParams vp;
  if (backend == "ransac")
    vp.backend = vision::TrackerBackend::kRansac;
  else if (backend == "visp")
    vp.backend = vision::TrackerBackend::kVisp;
  else
    return usage("--backend must be ransac or visp");
  if (synthetic <= 0 && images.empty()) return usage("--images PATTERN (or --synthetic N) needed");
  if (synthetic <= 0 && out_path.empty()) return usage("--out lines.csv needed");

  std::ofstream csv_file;
  if (!out_path.empty()) {
    csv_file.open(out_path);
    if (!csv_file) return usage(("cannot write " + out_path).c_str());
    csv_file << "frame,status,alpha1,beta1,alpha2,beta2,inliers1,inliers2,micros\n";
  }

  try {
    if (synthetic > 0) {
      // The accuracy run of the issue: truth known, errors reported.
      const geometry::CameraIntrinsics cam;
      sim::PoleRenderer renderer(cam, geometry::PoleParams(), sim::RenderParams(), 1);
      vision::LineTracker tracker(vp, cam, 0.15);
      const sim::SinusoidalMotion motion;
      std::mt19937 rng(7);
      double sa = 0, sb = 0, micros = 0, worst_b = 0;
      int n = 0, lost = 0;
      for (int k = 0; k < synthetic; ++k) {
        const auto q = motion.at(0.01 * k);
        sim::RenderedFrame f;
        renderer.render(sim::PoleRenderer::cameraPoseFromVehicle(q.x_m, q.y_m, q.z_m, q.roll_rad,
                                                                 q.pitch_rad, q.yaw_rad),
                        rng, &f);
        const auto t0 = std::chrono::steady_clock::now();
        const auto r = tracker.update(f.image);
        const double us =
            std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0)
                .count();
        micros += us;
        if (csv_file) writeRow(csv_file, k, r, us);
        if (!r.valid()) {
          ++lost;
          continue;
        }
        for (int i = 0; i < 2; ++i) {
          const double db = r.lines[i].line.beta - f.truth[i].beta;
          sa += std::pow(r.lines[i].line.alpha - f.truth[i].alpha, 2);
          sb += db * db;
          worst_b = std::max(worst_b, std::abs(db));
          ++n;
        }
      }
      std::printf(
          "backend=%s frames=%d lost=%d beta_rms_px=%.4f alpha_rms_deg=%.4f beta_max_px=%.3f "
          "mean_us_per_frame=%.1f\n",
          tracker.backendName().c_str(), synthetic, lost, n ? std::sqrt(sb / n) : NAN,
          n ? std::sqrt(sa / n) * 57.29577951308232 : NAN, worst_b, micros / synthetic);
      return 0;
    }

    geometry::CameraIntrinsics cam;
    bool calibrated = false;
    if (!camera_info.empty()) {
      std::string err;
      if (!readCameraInfo(camera_info, &cam, &err)) {
        std::cerr << "error: " << err << "\n";
        return 1;
      }
      calibrated = true;
    }
    const bool sequence = images.find('%') != std::string::npos;
    cv::VideoCapture video;
    int index = 0;
    if (sequence) {
      // Sequences may start at 0 or 1.
      if (!fileExists(formatPattern(images, 0))) index = 1;
      if (!fileExists(formatPattern(images, index))) {
        std::cerr << "error: no image matches " << images << " (tried index 0 and 1)\n";
        return 1;
      }
    } else if (!video.open(images)) {
      std::cerr << "error: cannot open video or image sequence " << images << "\n";
      return 1;
    }
    std::unique_ptr<vision::LineTracker> tracker;
    cv::VideoWriter video_out;
    std::vector<int> lost_frames;
    int frame = 0;
    for (;; ++frame) {
      cv::Mat img;
      if (sequence) {
        const std::string path = formatPattern(images, index + frame);
        if (!fileExists(path)) break;
        img = cv::imread(path, cv::IMREAD_UNCHANGED);
        if (img.empty()) {
          std::cerr << "error: cannot read image " << path << "\n";
          return 1;
        }
        if (img.type() != CV_8UC1) {
          std::cerr << "error: " << path << " is not an 8-bit mono image (channels "
                    << img.channels() << ", depth " << img.depth()
                    << "); convert it to grey first\n";
          return 1;
        }
      } else {
        cv::Mat bgr;
        if (!video.read(bgr)) break;
        // Video decoders hand out BGR; the tracker works on the luminance.
        if (bgr.channels() == 3)
          cv::cvtColor(bgr, img, cv::COLOR_BGR2GRAY);
        else
          img = bgr;
      }
      if (!tracker) {
        // Geometry per image: without a calibration the principal point is the centre and
        // the bootstrap uses image-only width priors.
        if (!calibrated) cam = geometry::CameraIntrinsics().scaled(img.cols, img.rows);
        tracker.reset(new vision::LineTracker(vp, cam, calibrated ? 0.15 : 0.0));
      }
      const auto t0 = std::chrono::steady_clock::now();
      const auto r = tracker->update(img);
      const double us =
          std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
      writeRow(csv_file, frame, r, us);
      if (!r.valid()) lost_frames.push_back(frame);
      if (!overlay.empty() || !overlay_video.empty()) {
        const cv::Mat colour = overlayImage(img, r, cam.v0);
        if (!overlay.empty()) {
          char name[64];
          std::snprintf(name, sizeof(name), "/overlay.%05d.png", frame);
          cv::imwrite(overlay + name, colour);
        }
        if (!overlay_video.empty()) {
          if (!video_out.isOpened()) {
            const double fps = video.isOpened() && video.get(cv::CAP_PROP_FPS) > 0
                                   ? video.get(cv::CAP_PROP_FPS)
                                   : 100.0;
            if (!video_out.open(overlay_video, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps,
                                colour.size())) {
              std::cerr << "error: cannot write the overlay video " << overlay_video << "\n";
              return 1;
            }
          }
          video_out.write(colour);
        }
      }
    }
    if (frame == 0) {
      std::cerr << "error: no frames read from " << images << "\n";
      return 1;
    }
    const auto& c = tracker->counters();
    std::printf(
        "frames=%d tracking=%llu bootstrapped=%llu lost=%llu (bad_image=%llu "
        "not_found=%llu few_inliers=%llu pair_geometry=%llu)\n",
        frame, (unsigned long long)c.tracking, (unsigned long long)c.bootstrapped,
        (unsigned long long)c.lost, (unsigned long long)c.rejected_bad_image,
        (unsigned long long)c.rejected_not_found, (unsigned long long)c.rejected_few_inliers,
        (unsigned long long)c.rejected_pair_geometry);
    std::printf(
        "recovered wide_search=%llu band_bootstrap=%llu full_bootstrap=%llu "
        "widened_searches=%llu\n",
        (unsigned long long)c.recovered_wide_search, (unsigned long long)c.recovered_band_bootstrap,
        (unsigned long long)c.recovered_full_bootstrap, (unsigned long long)c.widened_searches);
    std::printf("lost_frames=");
    for (size_t i = 0; i < lost_frames.size(); ++i) std::printf(i ? ",%d" : "%d", lost_frames[i]);
    std::printf("%s\n", lost_frames.empty() ? "none" : "");
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
