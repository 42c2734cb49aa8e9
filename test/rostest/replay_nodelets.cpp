// replay_nodelets.test: the recorded flight played through the live nodelets must give the
// recorded estimates again (same filters, same data; only the delivery timing differs).
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <string>

#include "pole_quad/FilterState.h"

namespace {

struct Collector {
  std::mutex mutex;
  std::map<double, std::vector<double>> live, recorded, live_alt, recorded_alt;
  ros::WallTime last_clock;
  void add(std::map<double, std::vector<double>>* m, const pole_quad::FilterState::ConstPtr& s) {
    std::lock_guard<std::mutex> lock(mutex);
    (*m)[s->header.stamp.toSec()] = s->state;
  }
};

}  // namespace

TEST(ReplayNodelets, LiveNodeletsReproduceTheRecordedEstimates) {
  ros::NodeHandle nh;
  Collector c;
  auto sub = [&](const std::string& topic, std::map<double, std::vector<double>>* m) {
    return nh.subscribe<pole_quad::FilterState>(
        topic, 200, [&c, m](const pole_quad::FilterState::ConstPtr& s) { c.add(m, s); });
  };
  ros::Subscriber a = sub("/estimation/horizontal", &c.live);
  ros::Subscriber b = sub("/recorded/estimation/horizontal", &c.recorded);
  ros::Subscriber d = sub("/estimation/altitude", &c.live_alt);
  ros::Subscriber e = sub("/recorded/estimation/altitude", &c.recorded_alt);
  ros::Subscriber clock =
      nh.subscribe<rosgraph_msgs::Clock>("/clock", 10, [&c](const rosgraph_msgs::Clock::ConstPtr&) {
        std::lock_guard<std::mutex> lock(c.mutex);
        c.last_clock = ros::WallTime::now();
      });
  ros::AsyncSpinner spinner(2);
  spinner.start();
  // Until the bag has played: /clock started and then stopped for 2 s (wall time).
  const ros::WallTime start = ros::WallTime::now();
  while ((ros::WallTime::now() - start).toSec() < 100.0) {
    ros::WallDuration(0.2).sleep();
    std::lock_guard<std::mutex> lock(c.mutex);
    if (!c.last_clock.isZero() && (ros::WallTime::now() - c.last_clock).toSec() > 2.0) break;
  }
  spinner.stop();
  std::lock_guard<std::mutex> lock(c.mutex);
  ASSERT_GT(c.recorded.size(), 2000u) << "the bag did not play";
  // The live EKF publishes a state for (almost) every recorded cycle, with the same stamps.
  // After the first 2 s (the two filters may start from different first lines) the same
  // filter on the same data must agree closely.
  std::size_t matched = 0, compared = 0;
  double sq = 0.0, max_err = 0.0;
  const double settled = c.recorded.begin()->first + 2.0;
  for (const auto& r : c.recorded) {
    const auto it = c.live.find(r.first);
    if (it == c.live.end() || it->second.size() < 6 || r.second.size() < 6) continue;
    ++matched;
    if (r.first < settled) continue;
    ++compared;
    for (int i = 0; i < 2; ++i) {
      const double e = it->second[i] - r.second[i];
      sq += e * e;
      max_err = std::max(max_err, std::abs(e));
    }
  }
  EXPECT_GT(matched, 0.95 * c.recorded.size()) << matched << " of " << c.recorded.size();
  ASSERT_GT(compared, 0u);
  const double rms = std::sqrt(sq / (2.0 * compared));
  // Not zero: live, each cycle uses the IMU sample that happened to arrive last.
  EXPECT_LT(rms, 0.005) << "live vs recorded x, y RMS " << rms << " m";
  std::printf(
      "replay_nodelets: %zu of %zu recorded horizontal states matched; after 2 s x/y RMS "
      "%.6f m, max %.6f m\n",
      matched, c.recorded.size(), rms, max_err);
  std::size_t alt = 0;
  double alt_sq = 0.0;
  for (const auto& r : c.recorded_alt) {
    const auto it = c.live_alt.find(r.first);
    if (it == c.live_alt.end() || it->second.empty() || r.second.empty()) continue;
    ++alt;
    alt_sq += std::pow(it->second[0] - r.second[0], 2);
  }
  EXPECT_GT(alt, 0.9 * c.recorded_alt.size());
  if (alt > 0) {
    EXPECT_LT(std::sqrt(alt_sq / alt), 0.003);
  }
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "replay_nodelets_test");
  return RUN_ALL_TESTS();
}
