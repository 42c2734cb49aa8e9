// The bridge's sample conditioner (sample_conditioner.h): the plausibility gate by reason,
// nick/roll rates from successive angles when the firmware has no gyro for them, and the
// sonar decimation of the held altitude channel.
#include <gtest/gtest.h>

#include <cmath>

#include "pole_quad/mikrokopter/sample_conditioner.h"

using namespace pole_quad::mikrokopter;

namespace {

FlightCtrlSample level(double roll = 0.0, double pitch = 0.0) {
  FlightCtrlSample s;
  s.roll_rad = roll;
  s.pitch_rad = pitch;
  s.has_acc = true;
  s.acc_z_mps2 = -9.81;
  return s;
}

}  // namespace

TEST(SampleConditioner, RefusesImplausibleSamplesByReason) {
  SampleConditionerParams p;  // 1.4 rad, 39.24 m/s^2
  SampleConditioner c(p);
  EXPECT_TRUE(c.condition(level(1.39, -1.39), 0.00).accepted());
  // Bad input: roll past 80 deg (a saturated angle channel) -> refused as kAngle.
  EXPECT_EQ(c.condition(level(1.41), 0.01).rejection, SampleRejection::kAngle);
  EXPECT_EQ(c.condition(level(0.0, -1.5), 0.02).rejection, SampleRejection::kAngle);
  // Bad input: 4.1 g on x (a corrupted accelerometer count) -> kAcceleration.
  FlightCtrlSample s = level();
  s.acc_x_mps2 = 40.2;
  EXPECT_EQ(c.condition(s, 0.03).rejection, SampleRejection::kAcceleration);
  // ... but without an accelerometer map the acceleration fields are not looked at.
  s.has_acc = false;
  EXPECT_TRUE(c.condition(s, 0.04).accepted());
  // Bad input: NaN pitch, infinite z acceleration -> kNonFinite.
  EXPECT_EQ(c.condition(level(0.0, std::nan("")), 0.05).rejection, SampleRejection::kNonFinite);
  s = level();
  s.acc_z_mps2 = -INFINITY;
  EXPECT_EQ(c.condition(s, 0.06).rejection, SampleRejection::kNonFinite);

  const SampleConditionerCounters& n = c.counters();
  EXPECT_EQ(n.accepted, 2u);
  EXPECT_EQ(n.rejected[static_cast<int>(SampleRejection::kAngle)], 2u);
  EXPECT_EQ(n.rejected[static_cast<int>(SampleRejection::kAcceleration)], 1u);
  EXPECT_EQ(n.rejected[static_cast<int>(SampleRejection::kNonFinite)], 2u);
  EXPECT_EQ(n.rejectedTotal(), 5u);
  EXPECT_STREQ(sampleRejectionName(SampleRejection::kAcceleration), "acceleration");
}

TEST(SampleConditioner, DerivesRatesFromTheLastAcceptedSample) {
  SampleConditioner c;
  ConditionedSample out = c.condition(level(0.10, -0.05), 1.000);
  ASSERT_TRUE(out.accepted());
  EXPECT_TRUE(out.roll_rate_derived);
  EXPECT_DOUBLE_EQ(out.sample.roll_rate_radps, 0.0);  // nothing before it
  out = c.condition(level(0.12, -0.06), 1.016);
  EXPECT_NEAR(out.sample.roll_rate_radps, 0.02 / 0.016, 1e-9);
  EXPECT_NEAR(out.sample.pitch_rate_radps, -0.01 / 0.016, 1e-9);
  // A refused sample in between is skipped: the next rate is over both intervals.
  EXPECT_FALSE(c.condition(level(3.0), 1.032).accepted());
  out = c.condition(level(0.14, -0.06), 1.048);
  EXPECT_NEAR(out.sample.roll_rate_radps, 0.02 / 0.032, 1e-9);
  EXPECT_NEAR(out.sample.pitch_rate_radps, 0.0, 1e-12);
  // Bad input: the same stamp again (a duplicated frame) gives 0, not a division by 0.
  out = c.condition(level(0.20), 1.048);
  EXPECT_DOUBLE_EQ(out.sample.roll_rate_radps, 0.0);
  // Bad input: a stamp going backwards gives 0 too.
  out = c.condition(level(0.25), 1.040);
  EXPECT_DOUBLE_EQ(out.sample.roll_rate_radps, 0.0);

  // A measured gyro is passed through and not flagged.
  FlightCtrlSample g = level(0.5);
  g.has_roll_rate = true;
  g.roll_rate_radps = 0.3;
  out = c.condition(g, 1.1);
  EXPECT_FALSE(out.roll_rate_derived);
  EXPECT_TRUE(out.pitch_rate_derived);
  EXPECT_DOUBLE_EQ(out.sample.roll_rate_radps, 0.3);
}

TEST(SampleConditioner, DecimatesTheHeldSonarValue) {
  SampleConditionerParams p;
  p.sonar_rate_hz = 20.0;  // at most every 50 ms unless the value changes
  SampleConditioner c(p);
  FlightCtrlSample s = level();
  s.has_altitude = true;
  s.altitude_m = 0.60;
  int due = 0;
  // 61 Hz D frames with the held value: due at 0, then the first frame >= 49.9 ms later.
  double first_repeat = -1.0;
  for (int i = 0; i < 7; ++i) {
    const double t = i / 61.0;
    if (c.condition(s, t).range_due) {
      ++due;
      if (i > 0 && first_repeat < 0) first_repeat = t;
    }
  }
  EXPECT_EQ(due, 2);                           // frames 0 and 4 (65.6 ms); 8 is 131 ms
  EXPECT_NEAR(first_repeat, 4 / 61.0, 1e-12);  // 3/61 = 49.2 ms is short of 49.9 ms
  // A new echo passes at once.
  s.altitude_m = 0.61;
  EXPECT_TRUE(c.condition(s, 7 / 61.0).range_due);
  EXPECT_FALSE(c.condition(s, 8 / 61.0).range_due);
  EXPECT_EQ(c.counters().ranges_due, 3u);
  EXPECT_EQ(c.counters().ranges_skipped, 6u);
  // No altitude channel: never due, not counted.
  FlightCtrlSample none = level();
  EXPECT_FALSE(c.condition(none, 1.0).range_due);
  EXPECT_EQ(c.counters().ranges_skipped, 6u);

  // sonar_rate_hz 0: every frame.
  p.sonar_rate_hz = 0.0;
  SampleConditioner every(p);
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(every.condition(s, i / 61.0).range_due);
  // Bad input: a refused sample carries no range either.
  FlightCtrlSample bad = s;
  bad.roll_rad = 2.0;
  EXPECT_FALSE(every.condition(bad, 0.1).range_due);
}
