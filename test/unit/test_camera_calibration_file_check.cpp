// camera::calibrationYamlErrors / calibrationFileErrors, the check the camera driver and the
// simulator run before camera_info_manager parses a calibration: the shipped calibrations pass;
// the fuzzer's reproducers (which make camera_calibration_parsers abort or allocate 11 GB) and
// hand-made bad shapes are refused with the key and value named; text the parser refuses by
// itself (not YAML, not a map) is left to it.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "pole_quad/camera/calibration_file_check.h"

namespace {

using pole_quad::camera::calibrationFileErrors;
using pole_quad::camera::calibrationYamlErrors;
using pole_quad::camera::isYamlCalibrationPath;

const std::string kSource = POLE_QUAD_SOURCE_DIR;

const char* kGood =
    "image_width: 320\n"
    "image_height: 240\n"
    "camera_name: ps3eye\n"
    "camera_matrix: {rows: 3, cols: 3, data: [270, 0, 160, 0, 270, 120, 0, 0, 1]}\n"
    "distortion_model: plumb_bob\n"
    "distortion_coefficients: {rows: 1, cols: 5, data: [0, 0, 0, 0, 0]}\n"
    "rectification_matrix: {rows: 3, cols: 3, data: [1, 0, 0, 0, 1, 0, 0, 0, 1]}\n"
    "projection_matrix: {rows: 3, cols: 4, data: [270, 0, 160, 0, 0, 270, 120, 0, 0, 0, 1, 0]}\n";

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& e : v) s += e + "\n";
  return s;
}

// kGood with one line replaced.
std::string with(const std::string& key, const std::string& line) {
  std::string s = kGood;
  const std::size_t at = s.find(key + ":");
  const std::size_t end = s.find('\n', at);
  return s.replace(at, end - at, line);
}

TEST(CalibrationFileCheck, ShippedCalibrationsPass) {
  for (const char* f : {"config/camera_ps3eye_320x240.yaml", "config/camera_ps3eye_640x480.yaml"}) {
    const std::vector<std::string> e = calibrationFileErrors(kSource + "/" + f);
    EXPECT_TRUE(e.empty()) << f << ":\n" << joined(e);
  }
  EXPECT_TRUE(calibrationYamlErrors(kGood).empty()) << joined(calibrationYamlErrors(kGood));
}

TEST(CalibrationFileCheck, FuzzReproducersAreRefusedNamingTheKey) {
  struct Case {
    const char* file;
    const char* named;
  };
  // rows: 2 -> ROS_ASSERT abort in the parser; D 100000 x 100000 -> an 11 GB resize;
  // D rows -1 -> std::length_error from the resize.
  const Case cases[] = {
      {"calibration_rows_assert.yaml", "camera_matrix: rows = 2 (must be 3)"},
      {"calibration_distortion_11GB.yaml", "distortion_coefficients: rows = 100000 (must be 1)"},
      {"calibration_negative_rows_length_error.yaml",
       "distortion_coefficients: rows = -1 (must be 1)"}};
  for (const Case& c : cases) {
    const std::string path = kSource + "/test/fuzz/findings/" + c.file;
    const std::string e = joined(calibrationFileErrors(path));
    EXPECT_NE(e.find(c.named), std::string::npos) << c.file << ":\n" << e;
    EXPECT_EQ(e.find(path + ": "), 0u) << "each error starts with the file: " << e;
  }
}

TEST(CalibrationFileCheck, EachBadShapeIsNamedWithItsValue) {
  struct Case {
    std::string text;
    const char* named;
  };
  const Case cases[] = {
      // cols of K wrong: the parser's assert.
      {with("camera_matrix", "camera_matrix: {rows: 3, cols: 4, data: [1,0,0,0,0,1,0,0,0,0,1,0]}"),
       "camera_matrix: cols = 4 (must be 3)"},
      // P is 3x4, not 3x3.
      {with("projection_matrix",
            "projection_matrix: {rows: 3, cols: 3, data: [1,0,0,0,1,0,0,0,1]}"),
       "projection_matrix: cols = 3 (must be 4)"},
      // R with a row missing.
      {with("rectification_matrix",
            "rectification_matrix: {rows: 2, cols: 3, data: [1,0,0,0,1,0]}"),
       "rectification_matrix: rows = 2 (must be 3)"},
      // D wider than any OpenCV model, and empty (the parser would index an empty vector).
      {with("distortion_coefficients",
            "distortion_coefficients: {rows: 1, cols: 15, data: [0,0,0,0,0,0,0,0,0,0,0,0,0,0,0]}"),
       "distortion_coefficients: cols = 15 (must be in [1, 14])"},
      {with("distortion_coefficients", "distortion_coefficients: {rows: 1, cols: 0, data: []}"),
       "distortion_coefficients: cols = 0 (must be in [1, 14])"},
      // rows missing, cols not an integer, the matrix not a map.
      {with("camera_matrix", "camera_matrix: {cols: 3, data: [1,0,0,0,1,0,0,0,1]}"),
       "camera_matrix: rows is missing"},
      {with("camera_matrix", "camera_matrix: {rows: 3, cols: three, data: [1,0,0,0,1,0,0,0,1]}"),
       "camera_matrix: cols = three (not an integer)"},
      {with("camera_matrix", "camera_matrix: [1, 0, 0]"), "camera_matrix is not a map"},
      // data shorter than rows x cols (the parser would throw half-way through K).
      {with("camera_matrix", "camera_matrix: {rows: 3, cols: 3, data: [1, 0, 0]}"),
       "camera_matrix: data has 3 entries (must be rows x cols = 9)"}};
  for (const Case& c : cases) {
    const std::string e = joined(calibrationYamlErrors(c.text));
    EXPECT_NE(e.find(c.named), std::string::npos) << c.text << "\n-> " << e;
  }
}

TEST(CalibrationFileCheck, TextTheParserRefusesByItselfIsLeftToIt) {
  // Not YAML, a scalar, a list, an empty file: camera_calibration_parsers returns false for
  // these (the camera is then uncalibrated, which the driver's size check reports).
  for (const char* t : {"{rows: [", "just text", "- 1\n- 2\n", ""}) {
    EXPECT_TRUE(calibrationYamlErrors(t).empty()) << t;
  }
  // Absent matrices are not errors of shape (the parser leaves them at zero).
  EXPECT_TRUE(calibrationYamlErrors("image_width: 320\nimage_height: 240\n").empty());
}

TEST(CalibrationFileCheck, OnlyYamlFilesAreRead) {
  EXPECT_TRUE(isYamlCalibrationPath("/a/b/camera.yaml"));
  EXPECT_TRUE(isYamlCalibrationPath("/a/b/camera.YML"));
  EXPECT_FALSE(isYamlCalibrationPath("/a/b/camera.ini"));
  EXPECT_FALSE(isYamlCalibrationPath("/a/b.yaml/camera"));
  // A missing file and an .ini file give no shape errors: other checks and parsers own them.
  EXPECT_TRUE(calibrationFileErrors("/nonexistent/pole_quad_camera.yaml").empty());
  EXPECT_TRUE(
      calibrationFileErrors(kSource + "/test/fuzz/findings/calibration_rows_assert.ini").empty());
}

}  // namespace
