// The track_images tool on a small rendered sequence in test/data/vision/seq (8 frames,
// truth.csv beside them): CSV rows per frame close to the truth; a colour image and a
// missing pattern give a clear error (non-zero exit), never a crash. And on a fast-motion
// sequence it renders itself (--render): no lost frame, the recoveries in the summary, an
// overlay video.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "pole_quad/sim/lens_distortion.h"
#include "pole_quad/sim/pole_renderer.h"

namespace {
const std::string kTool = std::string(POLE_QUAD_TOOL_DIR) + "/track_images";
const std::string kData = std::string(POLE_QUAD_SOURCE_DIR) + "/test/data/vision";

std::vector<std::vector<std::string>> readCsv(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}
}  // namespace

TEST(TrackImagesTool, TracksTheSequenceCloseToTruth) {
  const std::string out = "/tmp/pole_quad_test_track_images.csv";
  const std::string cmd =
      kTool + " --images " + kData + "/seq/image.%04d.pgm --out " + out + " > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const auto rows = readCsv(out);
  const auto truth = readCsv(kData + "/seq/truth.csv");
  ASSERT_EQ(rows.size(), 8u);
  ASSERT_EQ(truth.size(), 8u);
  EXPECT_EQ(rows[0][1], "BOOTSTRAPPED");
  for (size_t k = 0; k < rows.size(); ++k) {
    ASSERT_EQ(rows[k].size(), 9u);
    if (k > 0) {
      EXPECT_EQ(rows[k][1], "TRACKING");
    }
    // No calibration given: image-only priors; truth within half a pixel, 0.5 deg.
    EXPECT_NEAR(std::stod(rows[k][3]), std::stod(truth[k][2]), 0.5);
    EXPECT_NEAR(std::stod(rows[k][5]), std::stod(truth[k][4]), 0.5);
    EXPECT_NEAR(std::stod(rows[k][2]), std::stod(truth[k][1]), 0.009);
  }
}

TEST(TrackImagesTool, ColourImageAndMissingPatternAreClearErrors) {
  EXPECT_NE(std::system((kTool + " --images " + kData +
                         "/colour/image.%04d.png --out /tmp/pole_quad_ti2.csv 2>/dev/null")
                            .c_str()),
            0);
  EXPECT_NE(std::system((kTool + " --images /nonexistent/image.%04d.pgm --out "
                                 "/tmp/pole_quad_ti3.csv 2>/dev/null")
                            .c_str()),
            0);
  EXPECT_NE(std::system((kTool + " --backend nosuch --images x --out y 2>/dev/null").c_str()), 0);
}

#ifdef POLE_QUAD_HAVE_VISP
TEST(TrackImagesTool, VispBackendWithCameraInfo) {
  const std::string out = "/tmp/pole_quad_test_track_images_visp.csv";
  const std::string cmd = kTool + " --backend visp --camera-info " +
                          std::string(POLE_QUAD_SOURCE_DIR) +
                          "/config/camera_ps3eye_320x240.yaml --images " + kData +
                          "/seq/image.%04d.pgm --out " + out + " > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const auto rows = readCsv(out);
  ASSERT_EQ(rows.size(), 8u);
  for (const auto& r : rows) EXPECT_NE(r[1], "LOST");
}
#endif

namespace {
// Runs cmd, returns its stdout (empty on failure to start) and its exit status.
std::string run(const std::string& cmd, int* status) {
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) {
    *status = -1;
    return out;
  }
  char buf[512];
  while (std::fgets(buf, sizeof(buf), p)) out += buf;
  *status = pclose(p);
  return out;
}
}  // namespace

TEST(TrackImagesTool, FastMotionSequenceWithoutLossRecoveriesAndOverlayVideo) {
  const std::string dir = "/tmp/pole_quad_test_track_images_fast";
  ASSERT_EQ(std::system(("rm -rf " + dir + " && mkdir -p " + dir).c_str()), 0);
  int status = 0;
  run(kTool + " --render start_stop 80 " + dir, &status);
  ASSERT_EQ(status, 0);
  const std::string csv = dir + "/lines.csv", video = dir + "/overlay.avi";
  const std::string out =
      run(kTool + " --images " + dir + "/image.%04d.pgm --out " + csv + " --overlay-video " + video,
          &status);
  ASSERT_EQ(status, 0) << out;
  EXPECT_NE(out.find("lost=0 "), std::string::npos) << out;
  EXPECT_NE(out.find("lost_frames=none"), std::string::npos) << out;
  // The starts and stops of the sweeps (15 px a frame from rest) are wide-search recoveries.
  const auto at = out.find("wide_search=");
  ASSERT_NE(at, std::string::npos) << out;
  EXPECT_GE(std::atoi(out.c_str() + at + 12), 3) << out;
  const auto rows = readCsv(csv);
  const auto truth = readCsv(dir + "/truth.csv");
  ASSERT_EQ(rows.size(), 80u);
  ASSERT_EQ(truth.size(), 80u);
  for (size_t k = 0; k < rows.size(); ++k) {
    ASSERT_EQ(rows[k].size(), 9u);
    EXPECT_NE(rows[k][1], "LOST") << k;
    EXPECT_NEAR(std::stod(rows[k][3]), std::stod(truth[k][2]), 0.5) << k;
    EXPECT_NEAR(std::stod(rows[k][5]), std::stod(truth[k][4]), 0.5) << k;
  }
  std::ifstream v(video, std::ios::binary | std::ios::ate);
  EXPECT_GT(static_cast<long>(v.tellg()), 10000L) << "overlay video missing or empty";
  // An unknown scenario is a usage error.
  run(kTool + " --render nosuch 3 " + dir + " 2>/dev/null", &status);
  EXPECT_NE(status, 0);
}

namespace {
// A camera_info YAML of the default 320x240 camera (fx = fy = 270) with D = (k1, 0, 0, 0, 0).
void writeCameraInfo(const std::string& path, double k1, const std::string& model = "plumb_bob") {
  std::ofstream f(path);
  f << "image_width: 320\nimage_height: 240\ncamera_name: wide\ncamera_matrix:\n  rows: 3\n"
       "  cols: 3\n  data: [270.0, 0.0, 160.0, 0.0, 270.0, 120.0, 0.0, 0.0, 1.0]\n"
       "distortion_model: "
    << model << "\ndistortion_coefficients:\n  rows: 1\n  cols: 5\n  data: [" << k1
    << ", 0.0, 0.0, 0.0, 0.0]\n";
}
}  // namespace

// --camera-info reads D as well as K: frames of a k1 = -0.3 lens with the pole 14 deg off the
// image centre (edges bent by up to 4 px over the image height) are tracked within 0.3 px of
// the ideal image's truth with the file's D; with the same file but D = 0 the lines are the
// bent edges' chords, pixels off. A model the tracker cannot use is refused by name.
TEST(TrackImagesTool, CameraInfoDistortionIsApplied) {
  using namespace pole_quad;
  const std::string dir = "/tmp/pole_quad_test_track_images_lens";
  ASSERT_EQ(std::system(("rm -rf " + dir + " && mkdir -p " + dir).c_str()), 0);
  geometry::CameraIntrinsics camera;
  camera.distortion.k1 = -0.3;
  const sim::LensPostProcess lens(camera);
  sim::PoleRenderer renderer(lens.renderCamera(), geometry::PoleParams(), sim::RenderParams(), 3);
  std::mt19937 rng(2);
  std::vector<sim::RenderedFrame> frames(10);
  for (int k = 0; k < 10; ++k) {
    const auto pose =
        sim::PoleRenderer::cameraPoseFromVehicle(-1.2, 0.0, -1.0, 0.0, 0.0, 0.25 + 0.002 * k);
    ASSERT_TRUE(sim::renderThroughLens(renderer, lens, pose, rng, &frames[k]));
    char name[64];
    std::snprintf(name, sizeof(name), "/image.%04d.pgm", k);
    ASSERT_TRUE(cv::imwrite(dir + name, frames[k].image));
  }
  writeCameraInfo(dir + "/with_d.yaml", -0.3);
  writeCameraInfo(dir + "/no_d.yaml", 0.0);
  auto worstError = [&](const std::string& info, int* lost) {
    int status = 0;
    const std::string out = run(kTool + " --camera-info " + dir + "/" + info + " --images " + dir +
                                    "/image.%04d.pgm --out " + dir + "/lines.csv",
                                &status);
    EXPECT_EQ(status, 0) << out;
    const auto rows = readCsv(dir + "/lines.csv");
    EXPECT_EQ(rows.size(), frames.size());
    double worst = 0.0;
    *lost = 0;
    for (std::size_t k = 0; k < rows.size() && k < frames.size(); ++k) {
      if (rows[k][1] == "LOST") {
        ++*lost;
        continue;
      }
      for (int i = 0; i < 2; ++i) {
        const double beta = std::stod(rows[k][3 + 2 * i]);
        worst = std::max(worst, std::abs(beta - frames[k].truth[i].beta));
      }
    }
    return worst;
  };
  int lost_d = 0, lost_no_d = 0;
  const double with_d = worstError("with_d.yaml", &lost_d);
  const double without_d = worstError("no_d.yaml", &lost_no_d);
  EXPECT_EQ(lost_d, 0);
  EXPECT_LT(with_d, 0.3);
  EXPECT_TRUE(lost_no_d > 0 || without_d > 1.0) << "D = 0: worst " << without_d << " px";
  writeCameraInfo(dir + "/fisheye.yaml", -0.3, "equidistant");
  int status = 0;
  const std::string out = run(kTool + " --camera-info " + dir + "/fisheye.yaml --images " + dir +
                                  "/image.%04d.pgm --out " + dir + "/x.csv 2>&1",
                              &status);
  EXPECT_NE(status, 0);
  EXPECT_NE(out.find("equidistant"), std::string::npos) << out;
}
