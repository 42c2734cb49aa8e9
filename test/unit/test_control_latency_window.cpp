// control::LatencyWindow: the rolling median / p99 the bridge reports for the image-stamp ->
// ExternControl-write latency (Timing).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "pole_quad/control/latency_window.h"

using pole_quad::control::LatencyWindow;

TEST(LatencyWindow, EmptyWindowReportsZeroNotNaN) {
  LatencyWindow w(10);
  EXPECT_EQ(w.size(), 0u);
  EXPECT_EQ(w.median(), 0.0);
  EXPECT_EQ(w.p99(), 0.0);
  EXPECT_EQ(w.max(), 0.0);
}

TEST(LatencyWindow, NearestRankQuantilesOfOneToAHundredMilliseconds) {
  LatencyWindow w(100);
  // Added out of order: 1..100 ms.
  for (int i = 0; i < 100; ++i) w.add(1e-3 * (1 + (i * 37) % 100));
  EXPECT_EQ(w.size(), 100u);
  EXPECT_NEAR(w.median(), 50e-3, 1e-12);  // rank ceil(0.5 * 100) = 50
  EXPECT_NEAR(w.p99(), 99e-3, 1e-12);     // rank 99
  EXPECT_NEAR(w.max(), 100e-3, 1e-12);
  EXPECT_NEAR(w.quantile(0.0), 1e-3, 1e-12);
  EXPECT_NEAR(w.quantile(-3.0), 1e-3, 1e-12);  // clamped
  EXPECT_NEAR(w.quantile(7.0), 100e-3, 1e-12);
  EXPECT_NEAR(w.quantile(std::nan("")), 1e-3, 1e-12);
}

TEST(LatencyWindow, KeepsOnlyTheLastCapacitySamples) {
  LatencyWindow w(10);
  for (int i = 0; i < 10; ++i) w.add(1.0);  // an old burst of 1 s
  for (int i = 0; i < 10; ++i) w.add(0.002);
  EXPECT_EQ(w.size(), 10u);
  EXPECT_EQ(w.accepted(), 20u);
  EXPECT_DOUBLE_EQ(w.max(), 0.002);  // the burst has left the window
  w.add(0.5);
  EXPECT_DOUBLE_EQ(w.max(), 0.5);
  EXPECT_DOUBLE_EQ(w.median(), 0.002);
}

TEST(LatencyWindow, BadSamplesAreCountedAndLeaveTheWindowAlone) {
  LatencyWindow w(10);
  w.add(0.001);
  EXPECT_FALSE(w.add(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_FALSE(w.add(std::numeric_limits<double>::infinity()));
  EXPECT_FALSE(w.add(-0.004));  // a stamp 4 ms in the future: unsynchronised clocks
  EXPECT_EQ(w.rejected(), 3u);
  EXPECT_EQ(w.size(), 1u);
  EXPECT_DOUBLE_EQ(w.p99(), 0.001);
  EXPECT_TRUE(w.add(0.0));  // zero latency is possible (stamp = write within a tick)
}

TEST(LatencyWindow, ZeroCapacityHoldsOneSample) {
  LatencyWindow w(0);
  EXPECT_EQ(w.capacity(), 1u);
  w.add(0.003);
  w.add(0.004);
  EXPECT_EQ(w.size(), 1u);
  EXPECT_DOUBLE_EQ(w.median(), 0.004);
}
