// param_validation (src/ros_adapters/param_validation.h): the start-up checks of the
// camera intrinsics, the pole, both filters and the MikroKopter link. ROS-free.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "ros_adapters/param_validation.h"

namespace pv = pole_quad::param_validation;
using Camera = pole_quad::geometry::CameraIntrinsics;
using Pole = pole_quad::geometry::PoleParams;
using Ekf = pole_quad::estimation::HorizontalEkfParams;
using Kf = pole_quad::estimation::AltitudeKfParams;
using Link = pole_quad::mikrokopter::LinkParams;
using Scaling = pole_quad::mikrokopter::CommandScaling;

namespace {

void expectOneError(const pv::Errors& errors, const std::string& name, const std::string& value) {
  ASSERT_EQ(errors.size(), 1u) << (errors.empty() ? "no error" : errors[0]);
  EXPECT_EQ(errors[0].rfind(name + " = " + value + " (", 0), 0u) << errors[0];
}

// The defaults of P with one change: validate() refuses them, naming the parameter and value.
template <typename P, typename Change>
void expectRefused(Change change, const std::string& name, const std::string& value) {
  P p;
  change(p);
  expectOneError(pv::validate(p), name, value);
}

}  // namespace

TEST(ParamValidation, DefaultsPass) {
  EXPECT_TRUE(pv::validate(Camera()).empty());
  EXPECT_TRUE(pv::validate(Ekf()).empty());
  EXPECT_TRUE(pv::validate(Kf()).empty());
  EXPECT_TRUE(pv::validate(Link()).empty());
  EXPECT_TRUE(pv::validate(Scaling()).empty());
}

TEST(ParamValidation, ZeroOrNegativePoleDiameterIsRefused) {
  expectRefused<Pole>([](Pole& p) { p.diameter_m = 0.0; }, "pole_diameter_m", "0");
  expectRefused<Pole>([](Pole& p) { p.diameter_m = -0.15; }, "pole_diameter_m", "-0.15");
  expectRefused<Ekf>([](Ekf& e) { e.pole.diameter_m = -0.15; }, "pole_diameter_m", "-0.15");
}

TEST(ParamValidation, ACameraWithoutFocalLengthOrWithThePrincipalPointOutsideIsRefused) {
  expectRefused<Camera>([](Camera& c) { c.fx = 0.0; }, "camera/fx", "0");
  // outside a 320-px image
  expectRefused<Camera>([](Camera& c) { c.u0 = 400.0; }, "camera/u0", "400");
  Camera c;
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
  // An infinitely trusted line: a singular innovation.
  expectRefused<Ekf>([](Ekf& h) { h.line_beta_sigma_px = 0.0; }, "line_beta_sigma_px", "0");
  // An infinite gate.
  expectRefused<Ekf>([](Ekf& h) { h.gate_probability = 1.0; }, "gate_probability", "1");
  expectRefused<Kf>(
      [](Kf& a) {
        a.sonar_min_range_m = 2.0;
        a.sonar_max_range_m = 1.0;
      },
      "sonar_max_range_m", "1");
  expectRefused<Kf>([](Kf& a) { a.sonar_scale = -1.0; }, "sonar_scale", "-1");
}

TEST(ParamValidation, ABaudRateNoSerialPortAcceptsIsRefused) {
  EXPECT_TRUE(pv::isStandardBaud(57600));
  EXPECT_TRUE(pv::isStandardBaud(115200));
  EXPECT_FALSE(pv::isStandardBaud(57601));
  EXPECT_FALSE(pv::isStandardBaud(0));
  EXPECT_FALSE(pv::isStandardBaud(-9600));
  // A Windows-only rate, not in termios.
  expectRefused<Link>([](Link& l) { l.baud = 56000; }, "baud", "56000");
  // The FlightCtrl drops the subscription after 4 s.
  expectRefused<Link>([](Link& l) { l.debug_renew_s = 5.0; }, "debug_renew_s", "5");
}

TEST(ParamValidation, CommandScalingSignsAndGasRange) {
  expectRefused<Scaling>([](Scaling& s) { s.roll_sign = 0.5; }, "roll_sign", "0.5");
  expectRefused<Scaling>(
      [](Scaling& s) {
        s.gas_min = 200;
        s.gas_max = 100;
      },
      "gas_max", "100");
}
