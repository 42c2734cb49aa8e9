// The track_images tool on a small rendered sequence in test/data/vision/seq (8 frames,
// truth.csv beside them): CSV rows per frame close to the truth; a colour image and a
// missing pattern give a clear error (non-zero exit), never a crash.
#include <gtest/gtest.h>

#include <cmath>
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
