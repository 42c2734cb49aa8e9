// Chi-square quantiles (gates, NEES band), outcome counters and the sonar calibration fit.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <random>
#include <string>

#include "pole_quad/estimation/chi_square.h"
#include "pole_quad/estimation/measurement_outcome.h"
#include "pole_quad/estimation/sonar_calibration.h"

using namespace pole_quad::estimation;

TEST(ChiSquare, QuantilesMatchTables) {
  // Reference values from standard chi-square tables.
  EXPECT_NEAR(normalQuantile(0.975), 1.959964, 1e-6);
  EXPECT_NEAR(normalQuantile(0.001), -3.090232, 1e-6);
  EXPECT_NEAR(chiSquareQuantile(0.95, 1), 3.8415, 1e-3);
  EXPECT_NEAR(chiSquareQuantile(0.999, 1), 10.828, 1e-3);
  EXPECT_NEAR(chiSquareQuantile(0.99, 2), 9.210, 1e-3);
  EXPECT_NEAR(chiSquareQuantile(0.9999, 2), 18.421, 1e-3);
  EXPECT_NEAR(chiSquareQuantile(0.95, 6), 12.592, 0.06);  // WH: 0.2% low
  EXPECT_NEAR(chiSquareQuantile(0.025, 300), 253.912, 0.1);
  EXPECT_NEAR(chiSquareQuantile(0.975, 300), 349.874, 0.1);
  // Bad arguments give NaN, not a number that would silently open or close a gate.
  EXPECT_TRUE(std::isnan(chiSquareQuantile(1.0, 2)));
  EXPECT_TRUE(std::isnan(chiSquareQuantile(0.5, 0)));
}

TEST(OutcomeCounters, CountsByReasonAndSummarises) {
  OutcomeCounters c;
  c.add(Outcome::kAccepted);
  c.add(Outcome::kGated);
  c.add(Outcome::kGated);
  c.add(Outcome::kStale);
  EXPECT_EQ(c.rejected(), 3u);
  EXPECT_EQ(c.summary(), "accepted=1 stale=1 gated=2");
  OutcomeCounters d;
  d.merge(c);
  d.merge(c);
  EXPECT_EQ(d.count(Outcome::kGated), 4u);
}

TEST(SonarCalibration, RecoversScaleAndOffsetDespiteOutliers) {
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 0.005);
  std::uniform_real_distribution<double> height(0.3, 1.8);
  std::vector<double> raw, truth;
  for (int i = 0; i < 400; ++i) {
    const double t = height(rng);
    double r = (t + 0.03) / 1.05 + noise(rng);
    if (i % 20 == 0) r += 0.4;  // 5% multipath echoes
    raw.push_back(r);
    truth.push_back(t);
  }
  raw.push_back(NAN);  // a dropout in the log
  truth.push_back(1.0);
  const SonarCalibration c = fitSonarCalibration(raw, truth);
  ASSERT_TRUE(c.ok) << c.error;
  EXPECT_NEAR(c.scale, 1.05, 0.005);
  EXPECT_NEAR(c.offset_m, -0.03, 0.004);
  EXPECT_LT(c.rms_m, 0.0065);
  EXPECT_EQ(c.rejected, 21);  // 20 echoes + 1 NaN
}

TEST(SonarCalibration, DegenerateInputIsAClearError) {
  // All samples at one height: scale and offset cannot be separated.
  const SonarCalibration flat = fitSonarCalibration({1.0, 1.0, 1.0}, {1.1, 1.1, 1.1});
  EXPECT_FALSE(flat.ok);
  EXPECT_FALSE(flat.error.empty());
  EXPECT_FALSE(fitSonarCalibration({1.0, 2.0}, {1.0}).ok);  // length mismatch
  EXPECT_FALSE(fitSonarCalibration({}, {}).ok);
}

TEST(SonarCalibrationTool, FitsACsvAndRefusesABadOne) {
  const std::string dir = "/tmp/pole_quad_sonar_" + std::to_string(::getpid());
  std::system(("mkdir -p " + dir).c_str());
  {
    std::ofstream csv(dir + "/good.csv");
    csv << "raw_range_m,true_height_m,roll_rad,pitch_rad\n";
    for (int i = 0; i < 50; ++i) {
      const double h = 0.3 + 0.03 * i;
      csv << (h - 0.02) / 0.98 << ',' << h << ",0,0\n";
    }
    std::ofstream bad(dir + "/bad.csv");
    bad << "1.0,2.0,3.0\n";  // three columns: neither format
  }
  const std::string tool = std::string(POLE_QUAD_TOOL_DIR) + "/sonar_calibrate";
  const std::string out = dir + "/out.yaml";
  ASSERT_EQ(std::system((tool + " --csv " + dir + "/good.csv > " + out).c_str()), 0);
  std::ifstream in(out);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("sonar_scale: 0.98"), std::string::npos) << text;
  EXPECT_NE(text.find("sonar_offset_m: 0.02"), std::string::npos) << text;
  EXPECT_NE(std::system((tool + " --csv " + dir + "/bad.csv 2>/dev/null").c_str()), 0);
  EXPECT_NE(std::system((tool + " --csv " + dir + "/missing.csv 2>/dev/null").c_str()), 0);
  EXPECT_NE(std::system((tool + " 2>/dev/null").c_str()), 0);  // neither --csv nor --bag
  std::system(("rm -rf " + dir).c_str());
}
