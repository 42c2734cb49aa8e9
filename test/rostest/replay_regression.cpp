// replay_regression.test: every bag listed in bags/expected_metrics.yaml is replayed with
// replay_flight and evaluated with evaluate_flight; the metrics must lie within the listed
// tolerances, and the replay's Table I must match the one of the recorded (live) estimates.
#include <gtest/gtest.h>
#include <ros/package.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <opencv2/core.hpp>
#include <sstream>
#include <string>

#include "ros_test_helpers.h"

namespace {

int run(const std::string& cmd, std::string* output) {
  const std::string log = ::testing::TempDir() + "/replay_regression.log";
  const int rc = std::system((cmd + " > " + log + " 2>&1").c_str());
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  *output = ss.str();
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

cv::FileNode flight(const cv::FileStorage& fs) { return fs["flights"][0]; }

double value(const cv::FileNode& f, const std::string& path) {
  const std::size_t dot = path.find('.');
  const cv::FileNode n = f[path.substr(0, dot)][path.substr(dot + 1)];
  return n.empty() ? std::nan("") : static_cast<double>(n);
}

}  // namespace

TEST(ReplayRegression, BagsStayWithinTheirTolerances) {
  const std::string pkg = ros::package::getPath("pole_quad");
  ASSERT_FALSE(pkg.empty());
  const std::string tools = ros_test::toolDir();
  cv::FileStorage expected(pkg + "/bags/expected_metrics.yaml", cv::FileStorage::READ);
  ASSERT_TRUE(expected.isOpened()) << pkg << "/bags/expected_metrics.yaml";
  const cv::FileNode bags = expected["bags"];
  ASSERT_GE(bags.size(), 1u);
  const std::string work = ::testing::TempDir() + "/replay_regression";
  ASSERT_EQ(std::system(("rm -rf " + work + " && mkdir -p " + work).c_str()), 0);
  for (const cv::FileNode& b : bags) {
    const std::string name = b["name"];
    SCOPED_TRACE(name);
    const std::string bag = pkg + "/bags/" + name + ".bag";
    const bool retrack = static_cast<int>(b["retrack"]) != 0;
    std::string out;
    ASSERT_EQ(run(tools + "/replay_flight " + bag + (retrack ? " --retrack" : "") + " --config " +
                      pkg + "/config --out " + work + "/",
                  &out),
              0)
        << out;
    const std::string interval = " --interval " + std::to_string(static_cast<double>(b["t0"])) +
                                 " " + std::to_string(static_cast<double>(b["t1"]));
    const std::string replayed = work + "/" + name + "_replay.bag";
    // Judged against the simulated Vicon, as a user judges a real flight (level Vicon world:
    // yaw and translation fitted), so the alignment and its time offset are regressed too.
    const std::string judge = " --truth vicon";
    int rc = run(
        tools + "/evaluate_flight " + replayed + interval + judge + " --out " + work + "/" + name,
        &out);
    ASSERT_TRUE(rc == 0 || rc == 2) << out;
    cv::FileStorage fs(work + "/" + name + "/metrics.json",
                       cv::FileStorage::READ | cv::FileStorage::FORMAT_JSON);
    ASSERT_TRUE(fs.isOpened());
    const cv::FileNode f = flight(fs);
    EXPECT_EQ(static_cast<std::string>(f["truth_source"]), "vicon");
    // Listed metrics: value +- tolerance.
    for (const cv::FileNode& m : b["metrics"]) {
      const std::string key = m["key"];
      const double v = value(f, key), want = m["value"], tol = m["tolerance"];
      EXPECT_NEAR(v, want, tol) << name << " " << key;
    }
    // The replay (recorded lines) reproduces the live estimates' Table I.
    if (!retrack) {
      rc = run(tools + "/evaluate_flight " + bag + interval + judge + " --out " + work + "/" +
                   name + "_recorded",
               &out);
      ASSERT_TRUE(rc == 0 || rc == 2) << out;
      cv::FileStorage rec(work + "/" + name + "_recorded/metrics.json",
                          cv::FileStorage::READ | cv::FileStorage::FORMAT_JSON);
      ASSERT_TRUE(rec.isOpened());
      for (const char* s : {"x", "y", "z", "vx", "vy", "vz"}) {
        const double a = value(f, std::string("table1.") + s);
        const double r = value(flight(rec), std::string("table1.") + s);
        EXPECT_NEAR(a, r, 0.1 * r + 0.002) << name << " replayed vs recorded table1." << s;
      }
    }
  }
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
