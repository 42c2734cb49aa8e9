// The software-in-the-loop world without ROS: the RC pilot holds hover under the plant's
// disturbance, ExternControl reaches the plant through the FlightCtrl's scaling, the D-frame
// sample matches the plant (level specific force -g), the Vicon transform round-trips and is
// delayed by its latency, the camera faults do what they say, bad inputs change nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "pole_quad/mikrokopter/command_conversion.h"
#include "pole_quad/mikrokopter/flight_ctrl_sample.h"
#include "pole_quad/sim/sil_world.h"

using namespace pole_quad;
using pole_quad::sim::SilWorld;
using pole_quad::sim::SilWorldParams;

namespace {
double rmsHorizontalHover(std::uint32_t seed, double duration_s, double* max_err) {
  SilWorld w(SilWorldParams(), seed);
  const Eigen::Vector3d start = w.params().start_position_m;
  double sq = 0.0, worst = 0.0;
  int n = 0;
  for (int k = 1; k <= static_cast<int>(duration_s * 1000); ++k) {
    w.step(k * 0.001, false);
    if (k % 10 == 0 && k > 2000) {  // after the pilot's reaction time and first settling
      const Eigen::Vector3d e = w.truth().position_m - start;
      sq += e.squaredNorm();
      worst = std::max(worst, e.norm());
      ++n;
    }
  }
  *max_err = worst;
  return std::sqrt(sq / n);
}
}  // namespace

TEST(SilWorld, PilotHoldsHoverUnderTheDisturbance) {
  // 20 s of hover at the start pose (2 m from the pole, 1 m high) with the plant's white
  // acceleration disturbance (0.05 m/s^2/sqrt(Hz)): a pilot by eye keeps it within a few cm.
  // Seeds 1-6 gave 2.3-3.2 cm RMS (3-D) and at most 7.6 cm; bounds with margin.
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    double worst = 0.0;
    const double rms = rmsHorizontalHover(seed, 22.0, &worst);
    EXPECT_LT(rms, 0.045) << "seed " << seed;
    EXPECT_LT(worst, 0.10) << "seed " << seed;
    EXPECT_GT(rms, 0.002) << "seed " << seed << ": the disturbance must move the vehicle";
  }
}

TEST(SilWorld, ExternControlReachesThePlantThroughTheFlightCtrlScaling) {
  SilWorld w(SilWorldParams(), 4);
  // 0.07 rad of pitch, as the bridge encodes it: 57.14 units/rad -> 4 units (0.0700 rad).
  mikrokopter::AttitudeThrust c;
  c.pitch_rad = 0.07;
  c.roll_rad = -0.035;
  c.thrust = 0.5;
  c.valid = true;
  const mikrokopter::ExternControl e =
      mikrokopter::externControlFromCommand(c, w.params().command, 0);
  w.setExternControl(e);
  for (int k = 1; k <= 1500; ++k) w.step(k * 0.001, true);
  const mikrokopter::AttitudeThrust back =
      mikrokopter::commandFromExternControl(e, w.params().command);
  // Eq. 23 settles (2%) in about 0.53 s: after 1.5 s the attitude is the commanded one.
  EXPECT_NEAR(w.truth().pitch_rad, back.pitch_rad, 0.002);
  EXPECT_NEAR(w.truth().roll_rad, back.roll_rad, 0.002);
  EXPECT_NEAR(back.pitch_rad, 0.07, 0.01);  // quantised to one unit (1 deg)
  // Pitch up accelerates towards -x (a_x = -g sin(pitch)).
  EXPECT_LT(w.truth().velocity_mps.x(), -0.5);
  EXPECT_LT(w.truth().velocity_mps.y(), -0.25);  // roll -0.035 rad: a_y = g sin(roll) < 0
}

TEST(SilWorld, AnAttitudeTargetReplacesTheSticksWhileExternalAndExternControlTakesOverAgain) {
  SilWorld w(SilWorldParams(), 7);
  int k = 1;
  for (; k <= 500; ++k) w.step(k * 0.001, false);
  sim::AttitudeTargetInput a;
  a.roll_rad = 0.04;
  a.pitch_rad = -0.03;
  a.thrust = 0.9;  // above the pilot's resting throttle (hover + 0.1): no min() in OFFBOARD
  w.setAttitudeTarget(a);
  w.step(k++ * 0.001, false);  // not external: the pilot's sticks
  EXPECT_LT(w.appliedSticks().thrust, 0.7);
  for (; k <= 600; ++k) w.step(k * 0.001, true);
  EXPECT_DOUBLE_EQ(w.appliedSticks().thrust, 0.9);
  EXPECT_DOUBLE_EQ(w.appliedSticks().roll_stick, 0.04 * w.stickPerRadian());
  EXPECT_DOUBLE_EQ(w.appliedSticks().pitch_stick, -0.03 * w.stickPerRadian());
  // ExternControl again: the stock firmware's mixing, gas = min(external, stick throttle).
  mikrokopter::AttitudeThrust c;
  c.thrust = 0.9;
  c.valid = true;
  w.setExternControl(mikrokopter::externControlFromCommand(c, w.params().command, 0));
  w.step(k++ * 0.001, true);
  EXPECT_LT(w.appliedSticks().thrust, 0.7);
  EXPECT_EQ(w.stats().hand_backs, 0u);
  EXPECT_EQ(w.stats().non_finite_inputs, 0u);
}

TEST(SilWorld, HandBackGivesThePilotTheVehicleAfterHisReactionTime) {
  SilWorld w(SilWorldParams(), 5);
  mikrokopter::AttitudeThrust c;
  c.pitch_rad = -0.05;  // accelerate towards the pole (+x)
  c.thrust = 0.5;
  c.valid = true;
  w.setExternControl(mikrokopter::externControlFromCommand(c, w.params().command, 0));
  int k = 1;
  for (; k <= 1000; ++k) w.step(k * 0.001, true);
  EXPECT_GT(w.truth().velocity_mps.x(), 0.2);
  for (; k <= 16000; ++k) w.step(k * 0.001, false);  // 15 s with the pilot
  EXPECT_EQ(w.stats().hand_backs, 1u);
  // Back near the start pose and nearly still.
  EXPECT_LT((w.truth().position_m - w.params().start_position_m).norm(), 0.15);
  EXPECT_LT(w.truth().velocity_mps.norm(), 0.15);
}

TEST(SilWorld, FlightCtrlSampleMatchesThePlant) {
  SilWorld w(SilWorldParams(), 6);
  double acc_z = 0.0, acc_x = 0.0, roll_err = 0.0, roll_step = 0.0, alt = 0.0, prev_err = 0.0;
  int n = 0, echoes = 0;
  for (int k = 1; k <= 10000; ++k) {
    w.step(k * 0.001, false);
    if (k % 16 == 0) {  // the D rate at 57600 baud
      const mikrokopter::FlightCtrlSample s = w.flightCtrlSample();
      // Through the wire format and back, as the bridge sees it.
      const mikrokopter::FlightCtrlSample r = mikrokopter::sampleFromDebug(
          mikrokopter::debugFromSample(s, mikrokopter::AnalogMap()), mikrokopter::AnalogMap());
      acc_z += r.acc_z_mps2;
      acc_x += r.acc_x_mps2;
      const double err = r.roll_rad - w.truth().roll_rad;
      roll_err += err * err;
      if (n > 0) roll_step += std::pow(err - prev_err, 2);
      prev_err = err;
      if (r.altitude_m > 0.0) {
        alt += r.altitude_m;
        ++echoes;
      }
      ++n;
    }
  }
  // Hovering: specific force level -g (64 counts per g; IMU noise 0.3 m/s^2 per sample).
  EXPECT_NEAR(acc_z / n, -w.params().plant.gravity_mps2, 0.05);
  EXPECT_NEAR(acc_x / n, 0.0, 0.05);
  // Attitude error 0.5 deg (0.0087 rad) stationary, correlated over 2 s (a gyro-integrated
  // angle), plus 0.1 deg quantisation: over 10 s its RMS is between 0.1 and 2 sigma, and from
  // one frame to the next it moves by little more than the quantisation (white noise would
  // move it by sqrt(2) sigma = 0.012 rad).
  EXPECT_GT(std::sqrt(roll_err / n), 0.0009);
  EXPECT_LT(std::sqrt(roll_err / n), 0.0175);
  EXPECT_LT(std::sqrt(roll_step / (n - 1)), 0.003);
  // Sonar: 1 m high (1 cm noise, 2% dropouts read 0).
  EXPECT_GT(echoes, n * 9 / 10);
  EXPECT_NEAR(alt / echoes, 1.0, 0.01);
}

TEST(SilWorld, ViconTransformRoundTripsAndLagsByItsLatency) {
  SilWorld w(SilWorldParams(), 7);
  const sim::SilVicon& v = w.vicon();
  const Eigen::Isometry3d t = v.viconFromPole();
  EXPECT_GT(t.translation().norm(), 2.0);  // a non-trivial, documented offset
  EXPECT_NEAR(std::atan2(t.linear()(1, 0), t.linear()(0, 0)), 30.0 * M_PI / 180.0, 1e-9);
  sim::PlantState s;
  s.position_m = Eigen::Vector3d(-1.3, 0.4, -0.8);
  s.roll_rad = 0.1;
  s.pitch_rad = -0.05;
  s.yaw_rad = 0.2;
  const Eigen::Isometry3d m = v.exactViconFromMarker(s);
  EXPECT_LT((v.paperPositionFromVicon(m) - s.position_m).norm(), 1e-12);
  // z up in Vicon: 0.8 m high plus the marker's offset rotated by the small tilt.
  EXPECT_NEAR(m.translation().z(), 0.8 + 0.06, 0.01);

  int got = 0;
  double pos_sq = 0.0;
  for (int k = 1; k <= 2000; ++k) {
    w.step(k * 0.001, false);
    sim::ViconPose p;
    while (w.pollVicon(&p)) {
      EXPECT_NEAR(p.stamp_s - p.measured_s, 0.018, 1e-12);
      EXPECT_LE(p.stamp_s, w.time() + 1e-9);
      EXPECT_GT(p.stamp_s, w.time() - 0.0011);  // delivered within a step of its stamp
      ++got;
      pos_sq += (v.paperPositionFromVicon(p.vicon_from_marker) -
                 v.paperPositionFromVicon(v.exactViconFromMarker(w.truth())))
                    .squaredNorm();
    }
  }
  EXPECT_NEAR(got, 198, 2);  // 100 Hz over 2 s less the 18 ms latency
  // The error against the truth NOW includes 18 ms of motion (< 1 cm at hover speeds).
  EXPECT_LT(std::sqrt(pos_sq / got), 0.01);
}

TEST(SilWorld, CameraSeesThePoleAndTheFaultsDoWhatTheySay) {
  SilWorld w(SilWorldParams(), 8);
  w.step(0.01, false);
  const sim::SilImage normal = w.renderImage();
  ASSERT_EQ(normal.image.type(), CV_8UC1);
  EXPECT_EQ(normal.image.cols, 320);
  EXPECT_EQ(normal.image.rows, 240);
  EXPECT_TRUE(normal.pole_visible);
  // 2 m away a 0.15 m pole is 270 * 0.15 / 2 = 20 px wide, centred.
  EXPECT_NEAR(normal.truth[1].beta - normal.truth[0].beta, 20.3, 1.0);
  EXPECT_NEAR(0.5 * (normal.truth[0].beta + normal.truth[1].beta), 160.0, 2.0);
  // The pole is darker than the background: the centre columns' mean is lower.
  const cv::Scalar pole_mean = cv::mean(normal.image.colRange(155, 165));

  w.blankCamera(0.5);
  const sim::SilImage black = w.renderImage();
  EXPECT_TRUE(black.blanked);
  EXPECT_EQ(cv::countNonZero(black.image), 0);
  EXPECT_FALSE(black.pole_visible);

  w.step(0.6, false);  // the blank is over
  EXPECT_FALSE(w.renderImage().blanked);
  w.occludePole(1.0);
  const sim::SilImage hidden = w.renderImage();
  EXPECT_TRUE(hidden.occluded);
  EXPECT_FALSE(hidden.pole_visible);
  const cv::Scalar hidden_mean = cv::mean(hidden.image.colRange(155, 165));
  EXPECT_GT(hidden_mean[0], pole_mean[0] + 30.0) << "the pole must be gone";
  EXPECT_GT(cv::mean(hidden.image)[0], 100.0) << "the background must stay visible";

  w.setFrameDropFraction(0.1);
  int dropped = 0;
  for (int i = 0; i < 5000; ++i) dropped += w.drawFrameDropped();
  EXPECT_NEAR(dropped, 500, 70);  // binomial, 3 sigma = 64
  w.setFrameDropFraction(0.0);
  EXPECT_FALSE(w.drawFrameDropped());
  w.setFrameDelayMax(0.03);
  double max_delay = 0.0, sum = 0.0;
  for (int i = 0; i < 1000; ++i) {
    const double d = w.drawFrameDelayS();
    EXPECT_GE(d, 0.0);
    EXPECT_LE(d, 0.03);
    max_delay = std::max(max_delay, d);
    sum += d;
  }
  EXPECT_GT(max_delay, 0.029);
  EXPECT_NEAR(sum / 1000, 0.015, 0.002);
  w.setFrameDelayMax(-1.0);  // bad input: negative means off
  EXPECT_EQ(w.drawFrameDelayS(), 0.0);
  w.setFrameDropFraction(7.0);  // bad input: clamped to 1 (every frame dropped)
  EXPECT_DOUBLE_EQ(w.frameDropFraction(), 1.0);
}

TEST(SilWorld, AbsurdImuSamplesSaturateTheWireAndThenStop) {
  SilWorld w(SilWorldParams(), 9);
  w.step(0.1, false);
  w.injectAbsurdImu(2);
  w.injectAbsurdImu(-5);  // bad input: ignored
  EXPECT_EQ(w.absurdImuPending(), 2);
  for (int i = 0; i < 2; ++i) {
    const mikrokopter::FlightCtrlSample r = mikrokopter::sampleFromDebug(
        mikrokopter::debugFromSample(w.flightCtrlSample(), mikrokopter::AnalogMap()),
        mikrokopter::AnalogMap());
    EXPECT_GT(r.roll_rad, 50.0);  // saturated int16: 3276.7 deg
    EXPECT_LT(r.acc_z_mps2, -4000.0);
    EXPECT_TRUE(std::isfinite(r.roll_rad));
  }
  const mikrokopter::FlightCtrlSample ok = w.flightCtrlSample();
  EXPECT_LT(std::abs(ok.roll_rad), 0.1);
  EXPECT_EQ(w.stats().absurd_samples, 2u);
}

TEST(SilWorld, BadTimesChangeNothing) {
  SilWorld w(SilWorldParams(), 10);
  w.step(1.0, false);
  const Eigen::Vector3d p = w.truth().position_m;
  const auto steps = w.stats().steps;
  w.step(0.5, false);  // backwards
  w.step(std::nan(""), false);
  w.step(std::numeric_limits<double>::infinity(), false);
  EXPECT_EQ(w.stats().steps, steps);
  EXPECT_EQ(w.truth().position_m, p);
  EXPECT_DOUBLE_EQ(w.time(), 1.0);
  EXPECT_TRUE(w.truth().position_m.allFinite());
}

TEST(SilWorld, TheGroundStopsAFallingVehicle) {
  // Throttle cut under external control (what a controller fed absurd data might send): the
  // vehicle falls 1 m and stops on the ground at height 0, counted as ground contact.
  SilWorld w(SilWorldParams(), 11);
  mikrokopter::AttitudeThrust c;
  c.thrust = 0.0;
  c.valid = true;
  w.setExternControl(mikrokopter::externControlFromCommand(c, w.params().command, 0));
  for (int k = 1; k <= 2000; ++k) w.step(k * 0.001, true);
  EXPECT_TRUE(w.onGround());
  EXPECT_GT(w.stats().ground_contacts, 100u);
  EXPECT_NEAR(w.truth().position_m.z(), 0.0, 1e-3);
  EXPECT_LT(w.truth().velocity_mps.norm(), 0.05);
  // The pilot (hand-back) lifts it off again.
  for (int k = 2001; k <= 12000; ++k) w.step(k * 0.001, false);
  EXPECT_FALSE(w.onGround());
  EXPECT_NEAR(w.truth().position_m.z(), w.params().start_position_m.z(), 0.1);
}

TEST(SilWorld, StockMixingCapsTheThrustAtThePilotsThrottleStick) {
  SilWorld w(SilWorldParams(), 12);
  mikrokopter::AttitudeThrust c;
  c.thrust = 0.9;  // far above hover
  c.valid = true;
  w.setExternControl(mikrokopter::externControlFromCommand(c, w.params().command, 0));
  for (int k = 1; k <= 200; ++k) w.step(k * 0.001, true);
  // The pilot's stick rests extern_throttle_margin (0.1) above his hover throttle (0.39 at
  // the full battery: 1.85 kg g / (0.2946 V^2)): min(0.9, 0.49).
  const double stick = w.pilot().sticks().thrust;
  EXPECT_NEAR(stick, 0.488, 0.01);
  EXPECT_DOUBLE_EQ(w.appliedSticks().thrust, stick);
  c.thrust = 0.3;  // below the stick: the computer's
  w.setExternControl(mikrokopter::externControlFromCommand(c, w.params().command, 0));
  w.step(0.3, true);
  EXPECT_NEAR(w.appliedSticks().thrust, 0.3, 0.005);  // 1/255 quantum
  // The option: the external command replaces the sticks.
  SilWorldParams p;
  p.external_adds_to_sticks = false;
  SilWorld r(p, 12);
  c.thrust = 0.9;
  r.setExternControl(mikrokopter::externControlFromCommand(c, r.params().command, 0));
  r.step(0.1, true);
  EXPECT_NEAR(r.appliedSticks().thrust, 0.9, 0.005);
}

TEST(SilWorld, RcTakeoverGivesThePilotTheVehicleAndTheSwitchGivesItBack) {
  SilWorld w(SilWorldParams(), 13);
  mikrokopter::AttitudeThrust c;
  c.pitch_rad = -0.05;  // towards the pole
  c.thrust = 0.45;
  c.valid = true;
  w.setExternControl(mikrokopter::externControlFromCommand(c, w.params().command, 0));
  int k = 1;
  for (; k <= 1000; ++k) w.step(k * 0.001, true);
  ASSERT_TRUE(w.externalActive());
  const Eigen::Vector3d taken = w.truth().position_m;
  w.rcTakeover(14.0);
  EXPECT_FALSE(w.rcSwitchOn());
  for (; k <= 15000; ++k) w.step(k * 0.001, true);  // the FlightCtrl still has ExternControl
  EXPECT_FALSE(w.externalActive());
  EXPECT_EQ(w.stats().hand_backs, 1u);
  EXPECT_EQ(w.stats().rc_takeovers, 1u);
  // He stopped it and brought it back to where he took it (it kept moving ~0.5 s meanwhile).
  EXPECT_LT((w.truth().position_m - taken).norm(), 0.15);
  EXPECT_LT(w.truth().velocity_mps.norm(), 0.1);
  w.step(15.01, true);  // the switch is on again: the computer's command at once
  EXPECT_TRUE(w.rcSwitchOn());
  EXPECT_TRUE(w.externalActive());
  EXPECT_NEAR(w.appliedSticks().pitch_stick, -0.05 * w.stickPerRadian(), 0.02 * w.stickPerRadian());
}

TEST(SilWorld, FrozenCameraAndImuRepeatTheirLastOutputAndTheDistractorDarkensBesideThePole) {
  SilWorld w(SilWorldParams(), 14);
  w.step(0.01, false);
  const sim::SilImage a = w.renderImage();
  const mikrokopter::FlightCtrlSample sa = w.flightCtrlSample();
  w.freezeCamera(0.5);
  w.freezeImu(0.5);
  w.step(0.2, false);
  const sim::SilImage b = w.renderImage();
  EXPECT_TRUE(b.frozen);
  EXPECT_NEAR(b.stamp_s, 0.2, 1e-9);                         // a fresh stamp
  EXPECT_EQ(cv::norm(a.image, b.image, cv::NORM_INF), 0.0);  // the same picture
  const mikrokopter::FlightCtrlSample sb = w.flightCtrlSample();
  EXPECT_EQ(sb.roll_rad, sa.roll_rad);
  EXPECT_EQ(sb.acc_z_mps2, sa.acc_z_mps2);
  EXPECT_EQ(sb.altitude_m, sa.altitude_m);
  EXPECT_EQ(w.stats().images_frozen, 1u);
  EXPECT_EQ(w.stats().imu_frozen_samples, 1u);
  w.step(0.6, false);  // both over
  const sim::SilImage c = w.renderImage();
  EXPECT_FALSE(c.frozen);
  EXPECT_GT(cv::norm(a.image, c.image, cv::NORM_INF), 0.0);  // new noise at least
  EXPECT_NE(w.flightCtrlSample().roll_rad, sa.roll_rad);

  w.showDistractor(1.0);
  const sim::SilImage d = w.renderImage();
  ASSERT_TRUE(d.distractor);
  EXPECT_EQ(w.stats().images_distracted, 1u);
  // The band [edge - 16, edge - 6] px at the centre row is ~70 grey darker than without it.
  const int v = 120;
  const int u_edge = static_cast<int>(d.truth[0].columnAt(v, w.params().camera.v0));
  double with = 0.0, without = 0.0;
  for (int u = u_edge - 14; u <= u_edge - 8; ++u) {
    with += d.image.at<std::uint8_t>(v, u);
    without += c.image.at<std::uint8_t>(v, u);
  }
  EXPECT_NEAR((without - with) / 7.0, 70.0, 15.0);
  // The pole itself is untouched.
  EXPECT_NEAR(d.image.at<std::uint8_t>(v, u_edge + 5), c.image.at<std::uint8_t>(v, u_edge + 5),
              20.0);
}
