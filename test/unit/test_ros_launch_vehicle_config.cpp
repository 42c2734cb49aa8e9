// launch/onboard.launch's vehicle_config:=FILE: a vehicle's own values are loaded after the
// shipped config/*.yaml (which stay the code's defaults), as roslaunch would give them to the
// nodes. Checked with roslaunch --dump-params (no master, nothing started).
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>

namespace {

std::string dumpParams(const std::string& args) {
  const std::string cmd = "roslaunch --dump-params pole_quad onboard.launch " + args + " 2>&1";
  std::unique_ptr<FILE, int (*)(FILE*)> p(popen(cmd.c_str(), "r"), pclose);
  std::string out;
  if (!p) return out;
  std::array<char, 4096> buf;
  while (fgets(buf.data(), buf.size(), p.get()) != nullptr) out += buf.data();
  return out;
}

}  // namespace

TEST(LaunchVehicleConfig, AVehicleFileOverridesTheShippedDefaults) {
  const std::string file = ::testing::TempDir() + "/vehicle_config_test.yaml";
  {
    std::ofstream f(file);
    f << "horizontal_ekf: {pole_diameter_m: 0.12}\n"
         "mikrokopter: {mikrokopter_bridge: {sonar_rate_hz: 10.0}}\n";
  }
  const std::string with = dumpParams("vehicle_config:=" + file);
  EXPECT_NE(with.find("/horizontal_ekf/pole_diameter_m: 0.12"), std::string::npos) << with;
  EXPECT_NE(with.find("/mikrokopter/mikrokopter_bridge/sonar_rate_hz: 10.0"), std::string::npos)
      << with;
  // Only what the file names changes: the tracker keeps the shipped diameter.
  EXPECT_NE(with.find("/pole_tracker/pole_diameter_m: 0.15"), std::string::npos) << with;
  const std::string without = dumpParams("");
  EXPECT_NE(without.find("/horizontal_ekf/pole_diameter_m: 0.15"), std::string::npos) << without;
  EXPECT_NE(without.find("/mikrokopter/mikrokopter_bridge/sonar_rate_hz: 20.0"), std::string::npos)
      << without;
}

TEST(LaunchVehicleConfig, AMissingVehicleFileIsAnError) {
  // A typo in the path must not start the stack on the defaults without a word.
  const std::string out = dumpParams("vehicle_config:=/nonexistent/vehicle.yaml");
  EXPECT_EQ(out.find("/horizontal_ekf/pole_diameter_m"), std::string::npos) << out;
}
