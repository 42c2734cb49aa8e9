// param_validation (src/ros_adapters/param_validation.h): the start-up checks of the
// camera intrinsics, the pole, both filters and the MikroKopter link. ROS-free.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "ros_adapters/param_validation.h"

namespace pv = pole_quad::param_validation;

namespace {

void expectOneError(const pv::Errors& errors, const std::string& name, const std::string& value) {
  ASSERT_EQ(errors.size(), 1u) << (errors.empty() ? "no error" : errors[0]);
  EXPECT_EQ(errors[0].rfind(name + " = " + value + " (", 0), 0u) << errors[0];
}

}  // namespace

TEST(ParamValidation, DefaultsPass) {
  EXPECT_TRUE(pv::validate(pole_quad::geometry::CameraIntrinsics()).empty());
  EXPECT_TRUE(pv::validate(pole_quad::estimation::HorizontalEkfParams()).empty());
  EXPECT_TRUE(pv::validate(pole_quad::estimation::AltitudeKfParams()).empty());
  EXPECT_TRUE(pv::validate(pole_quad::mikrokopter::LinkParams()).empty());
  EXPECT_TRUE(pv::validate(pole_quad::mikrokopter::CommandScaling()).empty());
}

TEST(ParamValidation, ZeroOrNegativePoleDiameterIsRefused) {
  pole_quad::geometry::PoleParams p;
  p.diameter_m = 0.0;
  expectOneError(pv::validate(p), "pole_diameter_m", "0");
  p.diameter_m = -0.15;
  expectOneError(pv::validate(p), "pole_diameter_m", "-0.15");
  pole_quad::estimation::HorizontalEkfParams ekf;
  ekf.pole.diameter_m = -0.15;
  expectOneError(pv::validate(ekf), "pole_diameter_m", "-0.15");
}

TEST(ParamValidation, ACameraWithoutFocalLengthOrWithThePrincipalPointOutsideIsRefused) {
  pole_quad::geometry::CameraIntrinsics c;
  c.fx = 0.0;
  expectOneError(pv::validate(c), "camera/fx", "0");
  c = pole_quad::geometry::CameraIntrinsics();
  c.u0 = 400.0;  // outside a 320-px image
  expectOneError(pv::validate(c), "camera/u0", "400");
  c = pole_quad::geometry::CameraIntrinsics();
  c.width = 0;
  const pv::Errors e = pv::validate(c);
  ASSERT_FALSE(e.empty());
  EXPECT_EQ(e[0].rfind("camera/width = 0", 0), 0u) << e[0];
}

TEST(ParamValidation, CalibrationForAnotherModeOrNoneIsRefused) {
  EXPECT_TRUE(pv::validateCalibrationSize(320, 240, 320, 240, "file://c.yaml").empty());
  const pv::Errors other = pv::validateCalibrationSize(640, 480, 320, 240, "file://c.yaml");
  ASSERT_EQ(other.size(), 1u);
  EXPECT_NE(other[0].find("calibrated for 640x480, but width x height = 320x240"),
            std::string::npos)
      << other[0];
  const pv::Errors none = pv::validateCalibrationSize(0, 0, 320, 240, "file:///nowhere.yaml");
  ASSERT_EQ(none.size(), 1u);
  EXPECT_NE(none[0].find("camera_info_url = file:///nowhere.yaml (no calibration"),
            std::string::npos)
      << none[0];
}

TEST(ParamValidation, FilterNoisesMustBePositive) {
  pole_quad::estimation::HorizontalEkfParams h;
  h.line_beta_sigma_px = 0.0;  // an infinitely trusted line: a singular innovation
  expectOneError(pv::validate(h), "line_beta_sigma_px", "0");
  h = pole_quad::estimation::HorizontalEkfParams();
  h.gate_probability = 1.0;  // an infinite gate
  expectOneError(pv::validate(h), "gate_probability", "1");
  pole_quad::estimation::AltitudeKfParams a;
  a.sonar_min_range_m = 2.0;
  a.sonar_max_range_m = 1.0;
  expectOneError(pv::validate(a), "sonar_max_range_m", "1");
  a = pole_quad::estimation::AltitudeKfParams();
  a.sonar_scale = -1.0;
  expectOneError(pv::validate(a), "sonar_scale", "-1");
}

TEST(ParamValidation, ABaudRateNoSerialPortAcceptsIsRefused) {
  EXPECT_TRUE(pv::isStandardBaud(57600));
  EXPECT_TRUE(pv::isStandardBaud(115200));
  EXPECT_FALSE(pv::isStandardBaud(57601));
  EXPECT_FALSE(pv::isStandardBaud(0));
  EXPECT_FALSE(pv::isStandardBaud(-9600));
  pole_quad::mikrokopter::LinkParams l;
  l.baud = 56000;  // a Windows-only rate, not in termios
  expectOneError(pv::validate(l), "baud", "56000");
  l = pole_quad::mikrokopter::LinkParams();
  l.debug_renew_s = 5.0;  // the FlightCtrl drops the subscription after 4 s
  expectOneError(pv::validate(l), "debug_renew_s", "5");
}

TEST(ParamValidation, CommandScalingSignsAndGasRange) {
  pole_quad::mikrokopter::CommandScaling s;
  s.roll_sign = 0.5;
  expectOneError(pv::validate(s), "roll_sign", "0.5");
  s = pole_quad::mikrokopter::CommandScaling();
  s.gas_min = 200;
  s.gas_max = 100;
  expectOneError(pv::validate(s), "gas_max", "100");
}
