// sonar_calibrate --bag: a bag with sonar ranges and Vicon transforms, as a flight
// records them, gives the calibration back; a bag without Vicon is a clear error.
#include <geometry_msgs/TransformStamped.h>
#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <sensor_msgs/Range.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>

namespace {

std::string run(const std::string& cmd, int* status) {
  const std::string out = "/tmp/pole_quad_sonar_bag_out_" + std::to_string(::getpid());
  *status = std::system((cmd + " > " + out + " 2>&1").c_str());
  std::ifstream in(out);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace

TEST(SonarCalibrateBag, FitsSonarAgainstViconAndNamesWhatIsMissing) {
  const std::string good = "/tmp/pole_quad_sonar_good_" + std::to_string(::getpid()) + ".bag";
  const std::string bad = "/tmp/pole_quad_sonar_bad_" + std::to_string(::getpid()) + ".bag";
  {
    rosbag::Bag bag(good, rosbag::bagmode::Write);
    rosbag::Bag only_sonar(bad, rosbag::bagmode::Write);
    for (int i = 0; i < 200; ++i) {
      const ros::Time t(100.0 + 0.05 * i);
      const double height = 0.6 + 0.4 * std::sin(0.05 * i);  // climbs and descends
      geometry_msgs::TransformStamped tf;
      tf.header.stamp = t + ros::Duration(0.002);  // Vicon a little off the sonar's stamps
      tf.transform.translation.z = height + 0.1;   // the floor is at Vicon z = 0.1
      tf.transform.rotation.w = 1.0;
      bag.write("/vicon/pole_quad/pole_quad", tf.header.stamp, tf);
      sensor_msgs::Range r;
      r.header.stamp = t;
      r.range = static_cast<float>((height - 0.03) / 1.04);  // scale 1.04, offset 0.03
      bag.write("/mikrokopter/sonar", t, r);
      only_sonar.write("/mikrokopter/sonar", t, r);
    }
  }
  const std::string tool = std::string(POLE_QUAD_TOOL_DIR) + "/sonar_calibrate";
  int status = 0;
  const std::string out = run(tool + " --bag " + good + " --ground-z 0.1", &status);
  EXPECT_EQ(status, 0) << out;
  EXPECT_NE(out.find("sonar_scale: 1.04"), std::string::npos) << out;
  EXPECT_NE(out.find("sonar_offset_m: 0.03"), std::string::npos) << out;
  const std::string missing = run(tool + " --bag " + bad, &status);
  EXPECT_NE(status, 0);
  EXPECT_NE(missing.find("/vicon/pole_quad/pole_quad"), std::string::npos) << missing;
  EXPECT_NE(run(tool + " --bag /nonexistent.bag", &status).find("cannot read bag"),
            std::string::npos);
  std::remove(good.c_str());
  std::remove(bad.c_str());
}

// Corrupted bags (the fuzzer's reproducers: a header field longer than its record, a chunk
// position past the end, a message vector claiming 132 GB, an index time beyond 32 bits) are
// refused with a message naming the problem, never a crash: the structural check runs before rosbag
// reads the file.
TEST(SonarCalibrateBag, CorruptedBagsAreRefusedNotCrashedOn) {
  const std::string tool = std::string(POLE_QUAD_TOOL_DIR) + "/sonar_calibrate";
  const std::string dir = std::string(POLE_QUAD_SOURCE_DIR) + "/test/fuzz/findings/";
  for (const char* f : {"bag_header_field_overflow.bag", "bag_chunk_pos_overflow.bag",
                        "bag_message_vector_length_132GB.bag", "bag_index_time_out_of_range.bag"}) {
    int status = 0;
    const std::string out = run(tool + " --bag " + dir + f, &status);
    ASSERT_TRUE(WIFEXITED(status)) << f << ": killed by a signal\n" << out;
    EXPECT_NE(WEXITSTATUS(status), 0) << f;
    EXPECT_NE(out.find("bag"), std::string::npos) << f << ": " << out;
  }
}
