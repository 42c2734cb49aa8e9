// The replay reads the onboard nodelets' YAML files (config/) without a parameter server:
// the values must be the files' (not the core defaults), and a bad value is named.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include "pole_quad/evaluation/replay_config.h"

namespace ev = pole_quad::evaluation;

TEST(EvaluationReplayConfig, ReadsThePackageConfig) {
  ev::ReplayParams p;
  std::string error;
  ASSERT_TRUE(ev::loadReplayConfig(std::string(POLE_QUAD_SOURCE_DIR) + "/config", &p, &error))
      << error;
  // config/horizontal_ekf.yaml differs from the core defaults (0.15, 4 px, 0): read them.
  EXPECT_DOUBLE_EQ(p.ekf.accel_noise_density, 0.06);
  EXPECT_DOUBLE_EQ(p.ekf.line_beta_sigma_px, 0.1);
  EXPECT_DOUBLE_EQ(p.ekf.line_alpha_sigma_rad, 0.002);
  EXPECT_DOUBLE_EQ(p.ekf.yaw_sigma_rad, 0.003);
  EXPECT_FALSE(p.ekf.use_tracker_covariance);
  EXPECT_FALSE(p.cycle.use_imu_yaw);  // "false  # ... (the paper: ...)": the comment is dropped
  EXPECT_TRUE(p.cycle.fuse_imu_attitude);
  EXPECT_DOUBLE_EQ(p.cycle.reinit_after_lost_s, 1.0);
  EXPECT_DOUBLE_EQ(p.cycle.imu_delay_s, 0.0);
  EXPECT_DOUBLE_EQ(p.camera.fx, 270.0);
  EXPECT_EQ(p.camera.width, 320);
  EXPECT_DOUBLE_EQ(p.ekf.camera.v0, 120.0);
  EXPECT_DOUBLE_EQ(p.altitude.sonar_sigma_m, 0.01);
  EXPECT_DOUBLE_EQ(p.altitude.sonar_max_range_m, 2.0);
  EXPECT_EQ(p.vision.tracker.samples_per_line, 60);
  EXPECT_EQ(p.vision.backend, pole_quad::vision::TrackerBackend::kRansac);
}

namespace {

std::string writeConfig(const std::string& name, const std::string& tracker,
                        const std::string& ekf) {
  const std::string dir = ::testing::TempDir() + "/replay_config_" + name;
  std::system(("mkdir -p " + dir).c_str());
  std::ofstream(dir + "/pole_tracker.yaml") << tracker;
  std::ofstream(dir + "/horizontal_ekf.yaml") << ekf;
  std::ofstream(dir + "/altitude_kf.yaml") << "sonar_sigma_m: 0.02\n";
  return dir;
}

}  // namespace

// Every cycle setting of horizontal_ekf.yaml reaches the replay, as the nodelet reads it.
TEST(EvaluationReplayConfig, TheHorizontalCycleSettingsComeFromTheSameTable) {
  ev::ReplayParams p;
  std::string error;
  const std::string dir =
      writeConfig("cycle", "", "imu_delay_s: 0.02\nreinit_after_lost_s: 2.5\nuse_imu_yaw: true\n");
  ASSERT_TRUE(ev::loadReplayConfig(dir, &p, &error)) << error;
  EXPECT_DOUBLE_EQ(p.cycle.imu_delay_s, 0.02);
  EXPECT_DOUBLE_EQ(p.cycle.reinit_after_lost_s, 2.5);
  EXPECT_TRUE(p.cycle.use_imu_yaw);
  // Out of its declared range [0, 0.2]: refused with the name and the range.
  const std::string bad = writeConfig("cycle_bad", "", "imu_delay_s: 1.5\n");
  EXPECT_FALSE(ev::loadReplayConfig(bad, &p, &error));
  EXPECT_NE(error.find("imu_delay_s"), std::string::npos) << error;
}

TEST(EvaluationReplayConfig, BadValuesAndMissingFilesAreNamed) {
  ev::ReplayParams p;
  std::string error;
  EXPECT_FALSE(ev::loadReplayConfig("/nonexistent", &p, &error));
  EXPECT_EQ(error, "cannot open /nonexistent/pole_tracker.yaml");

  const std::string bad_backend = writeConfig("backend", "backend: hough\n", "");
  EXPECT_FALSE(ev::loadReplayConfig(bad_backend, &p, &error));
  EXPECT_EQ(error, "backend = 'hough' (must be ransac or visp)");

  const std::string bad_bool = writeConfig("bool", "", "use_imu_yaw: maybe\n");
  EXPECT_FALSE(ev::loadReplayConfig(bad_bool, &p, &error));
  EXPECT_EQ(error, "use_imu_yaw = 'maybe' (must be true or false)");

  // A mapping where a value belongs, or a value where the camera mapping belongs (found by
  // test/fuzz/fuzz_config_yaml.cpp: OpenCV threw): ignored or refused with a message, never
  // an exception.
  const std::string not_a_map = writeConfig("not_a_map", "camera: 5\n", "");
  EXPECT_TRUE(ev::loadReplayConfig(not_a_map, &p, &error));  // camera ignored: not a map
  const std::string list = writeConfig("list", "- 1\n- 2\n", "");
  EXPECT_FALSE(ev::loadReplayConfig(list, &p, &error));
  EXPECT_NE(error.find("pole_tracker.yaml is not a map of names to values"), std::string::npos)
      << error;
  const std::string nested = writeConfig("nested", "camera:\n  fx: {a: 1}\n", "fx: [1, 2]\n");
  EXPECT_TRUE(ev::loadReplayConfig(nested, &p, &error)) << error;  // wrong shapes keep defaults

  // Keys absent from a file keep their defaults; present ones are read.
  ev::ReplayParams q;
  const std::string partial = writeConfig("partial", "camera:\n  fx: 300.0\n", "");
  ASSERT_TRUE(ev::loadReplayConfig(partial, &q, &error)) << error;
  EXPECT_DOUBLE_EQ(q.camera.fx, 300.0);
  EXPECT_DOUBLE_EQ(q.camera.fy, 270.0);
  EXPECT_DOUBLE_EQ(q.altitude.sonar_sigma_m, 0.02);
  EXPECT_DOUBLE_EQ(q.ekf.accel_noise_density, ev::ReplayParams().ekf.accel_noise_density);
}
