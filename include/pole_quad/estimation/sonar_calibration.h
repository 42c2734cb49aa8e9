// Least-squares sonar calibration against ground truth (section IV-B): true range =
// scale * raw + offset. One pass of 3-sigma outlier rejection drops the dropouts and
// multipath echoes that real logs contain before the final fit.
#pragma once

#include <string>
#include <vector>

namespace pole_quad {
namespace estimation {

struct SonarCalibration {
  bool ok = false;
  std::string error;      // why the fit failed, when !ok
  double scale = 1.0;     // [-]
  double offset_m = 0.0;  // [m]
  double rms_m = 0.0;     // residual RMS of the inliers [m]
  int used = 0;           // samples in the final fit
  int rejected = 0;       // samples dropped as outliers or non-finite
};

// raw_m[i]: sonar range; true_m[i]: true range along the beam (height / (cos roll cos pitch)).
SonarCalibration fitSonarCalibration(const std::vector<double>& raw_m,
                                     const std::vector<double>& true_m);

}  // namespace estimation
}  // namespace pole_quad
