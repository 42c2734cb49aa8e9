// The paper's Fig. 6 reproduced (section IV-A-3): the EKF on sinusoidal camera motion with
// sigma_alpha = 1 deg, sigma_beta = 4 px must stay consistent: >= 95% of samples inside
// 3 sigma for every state (the paper: "most of the states are within 3 sigma") and the
// mean NEES over 50 runs inside its 95% chi-square band.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cstdlib>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "pole_quad/sim/fig6_scenario.h"
#include "test_sim_tool.h"

using namespace pole_quad;

TEST(Fig6, FiftyRunsAreConsistentAndInsideThreeSigma) {
  const sim::Fig6Summary s = sim::runFig6(sim::Fig6Config(), 50, 1, nullptr);
  ASSERT_EQ(s.steps_per_run, 1000);
  for (int i = 0; i < 6; ++i) {
    EXPECT_GE(s.within_3sigma[i], 0.95) << sim::horizontalStateNames()[i];
  }
  EXPECT_GT(s.mean_nees, s.nees_band_low);
  EXPECT_LT(s.mean_nees, s.nees_band_high);
  // Per step, the 50-run average NEES should fall in its 95% band about 95% of the time.
  EXPECT_GT(s.steps_nees_in_band, 0.85);
  // The paper's qualitative finding: x (along the optical axis) is noisier than y.
  EXPECT_GT(s.rms[0], 3.0 * s.rms[1]);
}

TEST(Fig6, SameSeedSameNumbers) {
  const sim::Fig6Summary a = sim::runFig6(sim::Fig6Config(), 3, 42, nullptr);
  const sim::Fig6Summary b = sim::runFig6(sim::Fig6Config(), 3, 42, nullptr);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(a.rms[i], b.rms[i]);
  const sim::Fig6Summary c = sim::runFig6(sim::Fig6Config(), 3, 43, nullptr);
  EXPECT_NE(a.rms[0], c.rms[0]);
}

TEST(Fig6, WithImuAttitudeTheAnglesImprove) {
  sim::Fig6Config with_imu;
  with_imu.fuse_imu_attitude = true;
  const sim::Fig6Summary vision = sim::runFig6(sim::Fig6Config(), 10, 1, nullptr);
  const sim::Fig6Summary fused = sim::runFig6(with_imu, 10, 1, nullptr);
  EXPECT_LT(fused.rms[5], vision.rms[5]);
  EXPECT_GE(fused.within_3sigma[5], 0.95);
}

TEST(Fig6, ToolWritesMetricsAndFigure) {
  const std::string out = sim_tool_test::outDir("fig6");
  cv::FileStorage fs;
  ASSERT_NO_FATAL_FAILURE(
      sim_tool_test::runWritingMetrics("--scenario fig6 --seed 1 --runs 5", out, &fs));
  EXPECT_EQ(static_cast<int>(fs["runs"]), 5);
  const double rms_y = fs["states"]["y_m"]["rms"];
  EXPECT_GT(rms_y, 0.0);
  EXPECT_LT(rms_y, 0.02);
  const double within = fs["states"]["pitch_rad"]["within_3sigma"];
  EXPECT_GE(within, 0.9);
  const cv::Mat fig = cv::imread(out + "/fig6.png");
  EXPECT_GT(fig.cols, 800);
  // Unknown scenario and bad arguments are errors with a non-zero exit status.
  EXPECT_NE(
      std::system(sim_tool_test::command("--scenario nope --out " + out + " 2>/dev/null").c_str()),
      0);
  EXPECT_NE(std::system(sim_tool_test::command("--runs 0 --out " + out + " 2>/dev/null").c_str()),
            0);
  std::system(("rm -rf " + out).c_str());
}
