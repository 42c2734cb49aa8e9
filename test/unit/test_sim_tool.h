// For the tests of the pole_quad_sim tool: its command line, a run that must write its metrics,
// and an output directory of this test process.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <opencv2/core.hpp>
#include <string>

namespace sim_tool_test {

inline std::string command(const std::string& args) {
  return std::string(POLE_QUAD_TOOL_DIR) + "/pole_quad_sim " + args;
}

inline std::string outDir(const std::string& scenario) {
  return "/tmp/pole_quad_test_" + scenario + "_" + std::to_string(::getpid());
}

// Runs the tool with args and --out out (its output discarded); it must exit 0 and write
// out/metrics.json, opened into *metrics. Use under ASSERT_NO_FATAL_FAILURE.
inline void runWritingMetrics(const std::string& args, const std::string& out,
                              cv::FileStorage* metrics) {
  const std::string cmd = command(args + " --out " + out + " > /dev/null");
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  metrics->open(out + "/metrics.json", cv::FileStorage::READ);
  ASSERT_TRUE(metrics->isOpened());
}

}  // namespace sim_tool_test
