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
#include <sstream>
#include <string>
#include <vector>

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
