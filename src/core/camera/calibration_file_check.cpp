#include "pole_quad/camera/calibration_file_check.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>

namespace pole_quad {
namespace camera {
namespace {

struct MatrixShape {
  const char* key;
  int rows;
  int min_cols, max_cols;
};

// The shapes camera_calibration_parsers' YAML reader asserts (K, R, P) or allocates (D).
const MatrixShape kShapes[] = {{"camera_matrix", 3, 3, 3},
                               {"rectification_matrix", 3, 3, 3},
                               {"projection_matrix", 3, 4, 4},
                               {"distortion_coefficients", 1, 1, kMaxDistortionCoefficients}};

std::string expected(int lo, int hi) {
  return lo == hi ? "must be " + std::to_string(lo)
                  : "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
}

// One integer field of a matrix node; an error instead of a throw when it is absent or not an
// integer (the parser's as<int>() would throw, which it catches, but the text says which key).
bool readInt(const YAML::Node& m, const std::string& key, const std::string& field, int* out,
             std::vector<std::string>* errors) {
  const YAML::Node v = m[field];
  if (!v.IsDefined() || !v.IsScalar()) {
    errors->push_back(key + ": " + field + " is missing");
    return false;
  }
  try {
    *out = v.as<int>();
  } catch (const YAML::Exception&) {
    errors->push_back(key + ": " + field + " = " + v.Scalar() + " (not an integer)");
    return false;
  }
  return true;
}

void checkMatrix(const YAML::Node& doc, const MatrixShape& s, std::vector<std::string>* errors) {
  const YAML::Node m = doc[s.key];
  if (!m.IsDefined() || m.IsNull()) return;  // absent: the parser leaves the field at zero
  const std::string key = s.key;
  if (!m.IsMap()) {
    errors->push_back(key + " is not a map of rows, cols and data");
    return;
  }
  int rows = 0, cols = 0;
  const bool have_rows = readInt(m, key, "rows", &rows, errors);
  const bool have_cols = readInt(m, key, "cols", &cols, errors);
  if (have_rows && rows != s.rows) {
    errors->push_back(key + ": rows = " + std::to_string(rows) + " (" + expected(s.rows, s.rows) +
                      ")");
  }
  if (have_cols && (cols < s.min_cols || cols > s.max_cols)) {
    errors->push_back(key + ": cols = " + std::to_string(cols) + " (" +
                      expected(s.min_cols, s.max_cols) + ")");
  }
  if (!have_rows || !have_cols) return;
  const YAML::Node data = m["data"];
  const long n = static_cast<long>(rows) * cols;
  if (!data.IsSequence() || static_cast<long>(data.size()) != n) {
    errors->push_back(key + ": data has " +
                      (data.IsSequence() ? std::to_string(data.size()) : std::string("no")) +
                      " entries (must be rows x cols = " + std::to_string(n) + ")");
  }
}

}  // namespace

std::vector<std::string> calibrationYamlErrors(const std::string& text) {
  std::vector<std::string> errors;
  YAML::Node doc;
  try {
    doc = YAML::Load(text);
  } catch (const YAML::Exception&) {
    return errors;  // not YAML: the parser's own catch refuses it
  }
  if (!doc.IsMap()) return errors;
  try {
    for (const MatrixShape& s : kShapes) checkMatrix(doc, s, &errors);
  } catch (const YAML::Exception& e) {
    // Not expected (every access above is checked); refuse rather than pass the file on.
    errors.push_back(std::string("unreadable calibration: ") + e.what());
  }
  return errors;
}

bool isYamlCalibrationPath(const std::string& path) {
  const std::size_t dot = path.rfind('.');
  if (dot == std::string::npos || path.find('/', dot) != std::string::npos) return false;
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == "yaml" || ext == "yml";
}

std::vector<std::string> calibrationFileErrors(const std::string& path) {
  std::vector<std::string> errors;
  if (!isYamlCalibrationPath(path)) return errors;
  std::ifstream in(path);
  if (!in) return errors;
  std::ostringstream text;
  text << in.rdbuf();
  for (const std::string& e : calibrationYamlErrors(text.str())) errors.push_back(path + ": " + e);
  return errors;
}

}  // namespace camera
}  // namespace pole_quad
