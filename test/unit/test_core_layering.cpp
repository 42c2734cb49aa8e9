// The layer rule, checked on the sources: the core (include/pole_quad/, src/core/) includes no
// ROS header and no generated message or reconfigure header. The compiler cannot enforce it
// alone here: Debian installs the ROS headers in /usr/include, which every target sees; the
// core target only lacks catkin's include directories (the generated headers).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

// ROS packages a core file must not include, and pole_quad's generated headers (messages and
// reconfigure configs are the only pole_quad headers whose names start with a capital).
const std::regex kRosInclude(
    R"(^\s*#\s*include\s*[<"](ros|rosbag|roslib|nodelet|pluginlib|dynamic_reconfigure|)"
    R"(diagnostic_updater|diagnostic_msgs|sensor_msgs|geometry_msgs|nav_msgs|std_msgs|std_srvs|)"
    R"(visualization_msgs|tf2|tf2_ros|tf2_geometry_msgs|cv_bridge|image_transport|)"
    R"(camera_info_manager|image_geometry|message_filters|ros_adapters)/|)"
    R"(^\s*#\s*include\s*[<"]pole_quad/[A-Z])");

std::vector<std::string> violations(const fs::path& dir) {
  std::vector<std::string> out;
  for (fs::recursive_directory_iterator it(dir), end; it != end; ++it) {
    const std::string ext = it->path().extension().string();
    if (ext != ".h" && ext != ".hpp" && ext != ".cpp") continue;
    std::ifstream in(it->path().string());
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
      if (std::regex_search(line, kRosInclude)) {
        out.push_back(it->path().string() + ":" + std::to_string(n) + ": " + line);
      }
    }
  }
  return out;
}

}  // namespace

TEST(CoreLayering, TheCoreIncludesNoRosHeader) {
  const fs::path root(POLE_QUAD_SOURCE_DIR);
  for (const char* dir : {"include/pole_quad", "src/core"}) {
    ASSERT_TRUE(fs::is_directory(root / dir)) << root / dir;
    const std::vector<std::string> bad = violations(root / dir);
    std::string all;
    for (const std::string& b : bad) all += b + "\n";
    EXPECT_TRUE(bad.empty()) << "ROS in the core:\n" << all;
  }
}

TEST(CoreLayering, ThePatternCatchesWhatItMustCatch) {
  // The check itself: each of these would be a violation, each of the last three is fine.
  for (const char* s : {"#include <ros/ros.h>", "#include <sensor_msgs/Imu.h>",
                        "#include \"pole_quad/FilterState.h\"", "  #  include <tf2/LinearMath.h>",
                        "#include \"ros_adapters/ros_conventions.h\""}) {
    EXPECT_TRUE(std::regex_search(std::string(s), kRosInclude)) << s;
  }
  for (const char* s : {"#include \"pole_quad/estimation/horizontal_ekf.h\"",
                        "#include <opencv2/core.hpp>", "// the bridge publishes sensor_msgs/Imu"}) {
    EXPECT_FALSE(std::regex_search(std::string(s), kRosInclude)) << s;
  }
}
