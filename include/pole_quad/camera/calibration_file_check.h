// Checks a camera calibration file in camera_calibration_parsers' YAML format (what
// camera_info_manager loads from ~camera_info_url) for what that parser takes on trust: it
// ROS_ASSERTs each matrix's rows and cols (an abort that takes the whole nodelet manager down
// on "rows: 2") and sizes the distortion vector from rows x cols without a bound (11 GB for
// "rows: 100000, cols: 100000", a length_error for a negative one); reproducers in
// test/fuzz/findings/calibration_*.yaml. The camera driver and the simulator run this first and
// refuse to start on an error, so the parser only ever sees shapes it can read.
#pragma once

#include <string>
#include <vector>

namespace pole_quad {
namespace camera {

// Largest distortion vector accepted: OpenCV's widest model (k1..k6, p1, p2, s1..s4, tx, ty).
constexpr int kMaxDistortionCoefficients = 14;

// The errors of a calibration text, each naming the key and its value, e.g.
// "camera_matrix: rows = 2 (must be 3)"; empty when the parser can read its matrices safely.
// A text that is not YAML, or not a map, is left to the parser, which refuses it by itself
// (camera_info_manager then reports the camera as uncalibrated).
std::vector<std::string> calibrationYamlErrors(const std::string& text);

// Whether camera_calibration_parsers reads this path as YAML (by its extension, as the parser
// chooses: ".yaml" or ".yml"; ".ini" files go to another parser that checks its own input).
bool isYamlCalibrationPath(const std::string& path);

// calibrationYamlErrors of the file at path, each prefixed with the path. A file that cannot
// be opened, or is not YAML by its name, gives no errors: a missing calibration is a separate
// check (param_validation::validateCalibrationSize).
std::vector<std::string> calibrationFileErrors(const std::string& path);

}  // namespace camera
}  // namespace pole_quad
