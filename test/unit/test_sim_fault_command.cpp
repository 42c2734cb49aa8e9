// The simulator's fault grammar (fault_command.h): every command name, the ranges of
// fractions and counts, and the refusal messages of malformed commands.
#include <gtest/gtest.h>

#include <string>

#include "pole_quad/sim/fault_command.h"
#include "pole_quad/sim/sil_world.h"

using namespace pole_quad::sim;

TEST(FaultCommand, ParsesEveryKindWithItsValue) {
  const struct {
    const char* text;
    FaultKind kind;
    double value;
    long count;
  } cases[] = {
      {"blank_camera 2.5", FaultKind::kBlankCamera, 2.5, 0},
      {"occlude 1", FaultKind::kOcclude, 1.0, 0},
      {"drop_frames 0.3", FaultKind::kDropFrames, 0.3, 0},
      {"delay_frames 0.04", FaultKind::kDelayFrames, 0.04, 0},
      {"corrupt_serial 1", FaultKind::kCorruptSerial, 1.0, 0},
      {"disconnect 3", FaultKind::kDisconnect, 3.0, 0},
      {"imu_absurd 8", FaultKind::kImuAbsurd, 8.0, 8},
      {"imu_spike 2", FaultKind::kImuSpike, 2.0, 2},
      {"garbage 500", FaultKind::kGarbage, 500.0, 500},
      {"bad_crc 5", FaultKind::kBadCrc, 5.0, 5},
      {"truncated 4.9", FaultKind::kTruncated, 4.9, 4},  // counts are truncated
      {"hang 0.75", FaultKind::kHang, 0.75, 0},
      {"  drop_frames   0 ", FaultKind::kDropFrames, 0.0, 0},  // 0 switches it off
  };
  for (const auto& c : cases) {
    const FaultParse p = parseFaultCommand(c.text);
    ASSERT_TRUE(p.ok) << c.text << ": " << p.error;
    EXPECT_EQ(p.command.kind, c.kind) << c.text;
    EXPECT_DOUBLE_EQ(p.command.value, c.value) << c.text;
    EXPECT_EQ(p.command.count, c.count) << c.text;
    EXPECT_TRUE(p.error.empty());
  }
  EXPECT_STREQ(faultKindName(FaultKind::kCorruptSerial), "corrupt_serial");
  EXPECT_STREQ(faultKindName(FaultKind::kHang), "hang");
}

TEST(FaultCommand, ParsesTheStaleSensorDistractorAndTakeoverFaults) {
  const struct {
    const char* text;
    FaultKind kind;
    const char* name;
  } cases[] = {
      {"freeze_camera 0.5", FaultKind::kFreezeCamera, "freeze_camera"},
      {"freeze_imu 0.5", FaultKind::kFreezeImu, "freeze_imu"},
      {"distractor_edge 0.5", FaultKind::kDistractor, "distractor_edge"},
      {"rc_takeover 0.5", FaultKind::kRcTakeover, "rc_takeover"},
      {"rc_mode_switch 0.5", FaultKind::kRcModeSwitch, "rc_mode_switch"},
      {"drift_blackout 0.5", FaultKind::kDriftBlackout, "drift_blackout"},
  };
  for (const auto& c : cases) {
    const FaultParse p = parseFaultCommand(c.text);
    ASSERT_TRUE(p.ok) << c.text << ": " << p.error;
    EXPECT_EQ(p.command.kind, c.kind) << c.text;
    EXPECT_DOUBLE_EQ(p.command.value, 0.5) << c.text;
    EXPECT_EQ(p.command.count, 0) << c.text;
    EXPECT_STREQ(faultKindName(c.kind), c.name);
  }
  // Durations take any non-negative number (not capped at 1 like the fractions).
  EXPECT_TRUE(parseFaultCommand("rc_takeover 30").ok);
  EXPECT_FALSE(parseFaultCommand("freeze_imu -0.1").ok);
}

TEST(FaultCommand, FcAttitudeBiasTakesTwoSignedDegrees) {
  FaultParse p = parseFaultCommand("fc_attitude_bias 1 -1.5");
  ASSERT_TRUE(p.ok) << p.error;
  EXPECT_EQ(p.command.kind, FaultKind::kFcAttitudeBias);
  EXPECT_DOUBLE_EQ(p.command.value, 1.0);
  EXPECT_DOUBLE_EQ(p.command.value2, -1.5);
  EXPECT_STREQ(faultKindName(FaultKind::kFcAttitudeBias), "fc_attitude_bias");
  // Bad inputs: one number, a word, beyond 10 deg, NaN.
  for (const char* text : {"fc_attitude_bias 1", "fc_attitude_bias 1 x", "fc_attitude_bias 0 12",
                           "fc_attitude_bias nan 0"}) {
    p = parseFaultCommand(text);
    EXPECT_FALSE(p.ok) << text;
    EXPECT_EQ(p.error, "fault '" + std::string(text) +
                           "' refused: want 'fc_attitude_bias <roll_deg> <pitch_deg>', each "
                           "within +-10")
        << text;
  }
}

TEST(FaultCommand, MalformedCommandsAreRefusedWithTheGrammar) {
  const std::string grammar = "' refused: want '<name> <non-negative number>'";
  // Bad inputs: no number, a word for the number, nothing, a negative value, NaN and infinity.
  for (const char* text :
       {"blank_camera", "occlude soon", "", "hang -1", "disconnect nan", "disconnect inf"}) {
    const FaultParse p = parseFaultCommand(text);
    EXPECT_FALSE(p.ok) << text;
    EXPECT_EQ(p.error, "fault '" + std::string(text) + grammar) << text;
  }
}

TEST(FaultCommand, UnknownNamesAndOutOfRangeValuesAreRefused) {
  // Bad inputs: an unknown name, fractions above 1, a delay above 1 s, a count beyond 1e9
  // (it would overflow the int the simulator applies it as), a name in capitals.
  for (const char* text : {"explode 1", "drop_frames 1.01", "corrupt_serial 2", "delay_frames 1.5",
                           "garbage 1e12", "imu_absurd 3e9", "HANG 1"}) {
    const FaultParse p = parseFaultCommand(text);
    EXPECT_FALSE(p.ok) << text;
    EXPECT_EQ(p.error, "unknown or out-of-range fault '" + std::string(text) + "' refused");
  }
  // The edges are accepted: a fraction of exactly 1, a count of exactly 1e9.
  EXPECT_TRUE(parseFaultCommand("drop_frames 1").ok);
  const FaultParse big = parseFaultCommand("garbage 1e9");
  ASSERT_TRUE(big.ok);
  EXPECT_EQ(big.command.count, 1000000000);
  // Seconds have no upper limit: a blank camera for a day is a valid (if long) test.
  EXPECT_TRUE(parseFaultCommand("blank_camera 86400").ok);
}

TEST(FaultCommand, DriftBlackoutShovesTowardsThePoleThenBlanksTheCamera) {
  SilWorldParams params;
  params.start_position_m = Eigen::Vector3d(-1.2, 0.0, -1.0);
  SilWorld w(params, 3);
  double t = 0.0;
  for (; t < 3.0; t += 0.001) w.step(t, false);  // the pilot's hover settles
  const double r0 = w.truth().position_m.head<2>().norm();
  w.driftBlackout(kDriftBlackoutSpeedMps, 3.0);
  EXPECT_TRUE(w.driftShoving());
  EXPECT_FALSE(w.cameraBlanked());
  const double t_fault = t;
  while (w.driftShoving() && t < t_fault + 2.0) {
    t += 0.001;
    w.step(t, false);
  }
  ASSERT_FALSE(w.driftShoving());
  const double onset = w.driftOnsetTime();
  // 0.1 m/s at 0.5 m/s^2 is ~0.2 s of shove (the pilot's hover noise moves it a little).
  EXPECT_GT(onset - t_fault, 0.1);
  EXPECT_LT(onset - t_fault, 0.4);
  EXPECT_GE(w.driftOnsetSpeed(), kDriftBlackoutSpeedMps);
  EXPECT_LT(w.driftOnsetSpeed(), kDriftBlackoutSpeedMps + 0.01);
  EXPECT_LT(w.driftOnsetDistance(), r0 - 0.005);
  EXPECT_GT(w.driftOnsetDistance(), r0 - 0.05);
  EXPECT_EQ(w.stats().drift_blackouts, 1u);
  // Black frames for the 3 s after the onset, then the camera back.
  for (; t < onset + 2.99; t += 0.001) w.step(t, false);
  EXPECT_TRUE(w.cameraBlanked());
  EXPECT_TRUE(w.renderImage().blanked);
  for (; t < onset + 3.01; t += 0.001) w.step(t, false);
  EXPECT_FALSE(w.cameraBlanked());
  // A speed of 0 cancels a shove before it reaches its speed.
  w.driftBlackout(0.0, 3.0);
  EXPECT_FALSE(w.driftShoving());
}
