// StampGapCounter: missing frames and out-of-order images from header stamps.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "pole_quad/camera/stamp_gap_counter.h"

using pole_quad::camera::StampGapCounter;
using pole_quad::camera::StampGapParams;

TEST(StampGapCounter, SteadyStreamWithJitterCountsNothing) {
  StampGapCounter c;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jitter(-0.002, 0.002);  // +-2 ms on 10 ms
  for (int i = 0; i < 1000; ++i) c.update(100.0 + 0.01 * i + jitter(rng));
  EXPECT_EQ(c.images(), 1000u);
  EXPECT_EQ(c.framesMissing(), 0u);
  EXPECT_EQ(c.outOfOrder(), 0u);
  EXPECT_NEAR(c.nominalInterval(), 0.01, 0.001);
}

TEST(StampGapCounter, DroppedFramesAreCountedByTheirNumber) {
  StampGapCounter c;
  for (int i = 0; i < 20; ++i) c.update(0.01 * i);
  // Frames 20, 21, 22 never arrive: one gap of 40 ms = 3 missing frames.
  EXPECT_EQ(c.update(0.23).missing, 3u);
  for (int i = 24; i < 40; ++i) EXPECT_EQ(c.update(0.01 * i).missing, 0u) << i;
  EXPECT_EQ(c.framesMissing(), 3u);
  EXPECT_EQ(c.gaps(), 1u);
}

TEST(StampGapCounter, TenPercentDroppedAtRandomIsCountedExactly) {
  // The fault of fault_frames_dropped.test: each frame lost with probability 0.1.
  StampGapCounter c;
  std::mt19937 rng(12);
  std::bernoulli_distribution drop(0.1);
  std::uint64_t dropped = 0;
  for (int i = 0; i < 2000; ++i) {
    if (i > 0 && i < 1999 && drop(rng)) {
      ++dropped;
      continue;
    }
    c.update(0.01 * i);
  }
  EXPECT_GT(dropped, 150u);
  EXPECT_EQ(c.framesMissing(), dropped);
  EXPECT_NEAR(c.nominalInterval(), 0.01, 1e-9);
}

TEST(StampGapCounter, MedianFollowsAThirtyHertzCamera) {
  // expected_rate_hz says 100 but the camera runs at 30 Hz: the first min_intervals (5)
  // intervals are false gaps of 2 frames each; then the median takes over and a steady 30 Hz
  // stream is not a stream of gaps.
  StampGapCounter c;
  for (int i = 0; i < 300; ++i) c.update(i / 30.0);
  EXPECT_EQ(c.gaps(), 5u);
  EXPECT_EQ(c.framesMissing(), 10u);
  const std::uint64_t early = c.framesMissing();
  for (int i = 300; i < 600; ++i) c.update(i / 30.0);
  EXPECT_EQ(c.framesMissing(), early);
  EXPECT_NEAR(c.nominalInterval(), 1.0 / 30.0, 1e-9);
}

TEST(StampGapCounter, WithoutExpectedRateNothingIsCountedBeforeTheMedian) {
  StampGapParams p;
  p.expected_rate_hz = 0.0;
  StampGapCounter c(p);
  c.update(0.0);
  EXPECT_EQ(c.update(1.0).missing, 0u);  // no nominal interval yet
  EXPECT_DOUBLE_EQ(c.nominalInterval(), 0.0);
}

TEST(StampGapCounter, LateAndRepeatedImagesAreOutOfOrder) {
  StampGapCounter c;
  for (int i = 0; i < 10; ++i) c.update(0.01 * i);
  // Frame 10 is delayed behind frame 11: 11 shows a gap, 10 then arrives late.
  EXPECT_EQ(c.update(0.11).missing, 1u);
  const StampGapCounter::Step late = c.update(0.10);
  EXPECT_TRUE(late.out_of_order);
  EXPECT_EQ(late.missing, 0u);
  EXPECT_TRUE(c.update(0.11).out_of_order) << "a repeated stamp is not newer";
  EXPECT_EQ(c.update(0.12).missing, 0u) << "the late image must not move the reference back";
  EXPECT_EQ(c.outOfOrder(), 2u);
  EXPECT_NEAR(c.nominalInterval(), 0.01, 1e-9);
}

TEST(StampGapCounter, BadStampsAreCountedNotUsed) {
  // NaN and infinite stamps: counted as invalid, no gap, no change to the reference.
  StampGapCounter c;
  for (int i = 0; i < 10; ++i) c.update(0.01 * i);
  EXPECT_TRUE(c.update(std::numeric_limits<double>::quiet_NaN()).invalid);
  EXPECT_TRUE(c.update(std::numeric_limits<double>::infinity()).invalid);
  EXPECT_EQ(c.invalidStamps(), 2u);
  EXPECT_EQ(c.update(0.10).missing, 0u);
  EXPECT_EQ(c.framesMissing(), 0u);
  EXPECT_EQ(c.outOfOrder(), 0u);
  // A stamp 1e12 s ahead (a clock jump): a bounded count, no overflow.
  const StampGapCounter::Step jump = c.update(1e12);
  EXPECT_GE(jump.missing, 1u);
  EXPECT_LE(jump.missing, 1000000000u);
}

TEST(StampGapCounter, ResetForgetsTheStream) {
  StampGapCounter c;
  for (int i = 0; i < 10; ++i) c.update(0.01 * i);
  c.reset();
  EXPECT_EQ(c.update(5.0).missing, 0u) << "the first image after reset counts no gap";
  EXPECT_EQ(c.update(5.01).missing, 0u);
  EXPECT_EQ(c.framesMissing(), 0u);
  // The nominal rate is kept: a drop right after the reset is counted.
  EXPECT_EQ(c.update(5.03).missing, 1u);
}
