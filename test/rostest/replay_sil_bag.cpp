// replay_sil_bag.test: a bag recorded from the software-in-the-loop stack, replayed with
// replay_flight, reproduces the onboard delayed cores' states: the altitude bit for bit, the
// horizontal within 1e-9 (the join starts the inputs no FilterState records afresh). They depend
// on the inputs' stamps alone (estimation/horizontal_estimator.h), and the bag holds every input.
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sys/wait.h>
#include <unistd.h>

#include <boost/filesystem.hpp>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "pole_quad/FilterState.h"
#include "sil_harness.h"

namespace fs = boost::filesystem;

namespace {

std::vector<std::string> closedBags(const std::string& prefix, bool* active) {
  std::vector<std::string> out;
  *active = false;
  const fs::path dir = fs::path(prefix).parent_path();
  const std::string stem = fs::path(prefix).filename().string();
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(stem + "_", 0) != 0) continue;
    if (e.path().extension() == ".active") *active = true;
    if (e.path().extension() == ".bag") out.push_back(e.path().string());
  }
  return out;
}

// Stamp [ns] -> the states published at it, in order.
std::map<std::int64_t, std::vector<pole_quad::FilterState>> statesByStamp(
    const std::string& path, const std::string& topic) {
  std::map<std::int64_t, std::vector<pole_quad::FilterState>> out;
  rosbag::Bag bag(path, rosbag::bagmode::Read);
  for (const rosbag::MessageInstance& mi :
       rosbag::View(bag, rosbag::TopicQuery({topic, topic.substr(1)}))) {
    const auto m = mi.instantiate<pole_quad::FilterState>();
    if (m) out[static_cast<std::int64_t>(m->header.stamp.toNSec())].push_back(*m);
  }
  return out;
}

struct Agreement {
  int skipped = 0;  // recorded before the replay joined (replay_flight: where every topic is)
  int compared = 0, identical = 0, missing = 0;
  double largest = 0.0;
};

// The recorded states against the replayed ones of the same stamps, from the first the replay
// reproduces (its join) on.
Agreement compare(const std::string& replayed_bag, const std::string& name) {
  const auto rec = statesByStamp(replayed_bag, "/recorded/estimation/" + name);
  const auto rep = statesByStamp(replayed_bag, "/estimation/" + name);
  Agreement a;
  bool joined = false;
  for (const auto& [stamp, list] : rec) {
    const auto it = rep.find(stamp);
    for (std::size_t i = 0; i < list.size(); ++i) {
      const bool have = it != rep.end() && it->second.size() > i;
      const pole_quad::FilterState& r = list[i];
      const bool same =
          have && r.state == it->second[i].state && r.covariance == it->second[i].covariance;
      // The join: the first state the replay reproduces within the horizontal filter's 1e-9
      // (below: its hidden inputs restart at the join, and the rounding need not wash out).
      bool close = have && r.state.size() == it->second[i].state.size();
      for (std::size_t k = 0; close && k < r.state.size(); ++k)
        close = std::abs(r.state[k] - it->second[i].state[k]) <= 1e-9;
      if (!joined && !close) {
        ++a.skipped;
        continue;
      }
      joined = true;
      ++a.compared;
      if (!have) {
        ++a.missing;
        continue;
      }
      for (std::size_t k = 0; k < r.state.size() && k < it->second[i].state.size(); ++k) {
        a.largest = std::max(a.largest, std::abs(r.state[k] - it->second[i].state[k]));
      }
      a.identical += same;
    }
  }
  return a;
}

}  // namespace

TEST(ReplaySilBag, ReplayReproducesTheOnboardDelayedCoresBitForBit) {
  ros::NodeHandle pnh("~");
  std::string prefix;
  ASSERT_TRUE(pnh.getParam("prefix", prefix));
  sil_test::SilHarness h;
  ASSERT_TRUE(h.waitForTracking(40.0)) << "the tracker never tracked the simulated pole";
  // The approach: the vehicle moves, so the states change at every input.
  h.setSetpoint(sil_test::kStandoffM, 0.0, sil_test::kHeightM);
  h.sleep(0.3);
  ASSERT_TRUE(h.enable());
  h.sleep(8.0);
  ASSERT_EQ(std::system("rosnode kill /flight_recorder > /dev/null 2>&1"), 0);
  std::vector<std::string> bags;
  bool active = true;
  ASSERT_TRUE(h.waitFor(
      [&] {
        bags = closedBags(prefix, &active);
        return !active && !bags.empty();
      },
      20.0))
      << "the recorder left no closed bag";
  ASSERT_EQ(bags.size(), 1u);
  const std::string out = prefix + "_replayed.bag";
  const std::string cmd = ros_test::toolDir() + "/replay_flight" + " " + bags[0] +
                          " --start-from-recorded --out " + out + " > " + prefix +
                          "_replay.log 2>&1";
  const int rc = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 0) << cmd;
  for (const char* name : {"horizontal_delayed", "altitude_delayed"}) {
    const Agreement a = compare(out, name);
    std::printf(
        "replay_sil_bag: %s: %d recorded states before the join, %d after, %d of them "
        "bit-identical, %d not replayed, largest difference %.3g\n",
        name, a.skipped, a.compared, a.identical, a.missing, a.largest);
    std::fflush(stdout);
    // The join is 0.2 s after the last input topic's first message (about 20-40 states).
    EXPECT_LT(a.skipped, 150) << name;
    // About 8 s: 100 Hz frames, 61 Hz IMU samples and their echoes.
    EXPECT_GT(a.compared, 400) << name;
    if (std::string(name) == "altitude_delayed") {
      EXPECT_EQ(a.identical, a.compared) << name;
    } else {
      // The horizontal filter carries inputs no FilterState records: the previous FC sample
      // (its rates are FC angle differences) and the gating and bias-hold timers. A replay that
      // joins mid-flight starts them afresh, so its first steps differ in the last bits and the
      // rounding never washes out exactly (7e-16 seen). Within 1e-9 is what can be asked; a
      // replay from the flight's start is bit for bit.
      EXPECT_LE(a.largest, 1e-9) << name;
    }
    EXPECT_EQ(a.missing, 0) << name;
  }
  // The published (output predictor) states are not what a replay reproduces: they depend on
  // what had arrived when each frame did.
  const Agreement out_h = compare(out, "horizontal");
  std::printf("replay_sil_bag: horizontal (output predictor): %d of %d bit-identical\n",
              out_h.identical, out_h.compared);
  for (const std::string& b : bags) fs::remove(b);
  fs::remove(out);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "replay_sil_bag_test");
  return RUN_ALL_TESTS();
}
