// The stream requests (asked at start, again only for a stream that stays missing) and the
// MAVLink bridge's parameter table (defaults valid; PX4's 1 s rule and the cross-checks refused).
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "pole_quad/mavlink/codec.h"
#include "pole_quad/mavlink/mavlink_param_table.h"
#include "pole_quad/mavlink/stream_requests.h"

using namespace pole_quad::mavlink;

namespace {
bool has(const std::vector<StreamRequest>& v, uint32_t id, double rate) {
  return std::any_of(v.begin(), v.end(), [&](const StreamRequest& r) {
    return r.message_id == id && r.rate_hz == rate;
  });
}
}  // namespace

TEST(MavlinkStreamRequests, AskedAtStartAndAgainOnlyWhileMissing) {
  MavlinkLinkParams p;
  p.range_rate_hz = 0.0;  // not wanted: never asked for
  StreamRequests s(p);
  s.onMessage(ids::kHighresImu, 0.0);  // flowing at the autopilot's default rate: asked anyway
  const auto first = s.due(0.0);
  EXPECT_EQ(first.size(), 4u);
  EXPECT_TRUE(has(first, ids::kAttitudeQuaternion, 100.0));
  EXPECT_TRUE(has(first, ids::kHighresImu, 100.0));
  EXPECT_TRUE(has(first, ids::kBatteryStatus, 2.0));
  EXPECT_TRUE(has(first, ids::kSysStatus, 2.0));
  EXPECT_TRUE(s.due(1.0).empty());  // within the retry period
  // Attitude comes as ATTITUDE (its stand-in), the IMU as asked; the battery never.
  for (double t = 0.1; t < 2.5; t += 0.1) {
    s.onMessage(ids::kAttitude, t);
    s.onMessage(ids::kHighresImu, t);
  }
  const auto again = s.due(2.5);
  EXPECT_EQ(again.size(), 2u);
  EXPECT_TRUE(has(again, ids::kBatteryStatus, 2.0));
  EXPECT_TRUE(has(again, ids::kSysStatus, 2.0));
  EXPECT_EQ(s.requestsSent(), 6u);
  // The link came back: all four again, though two are flowing.
  s.onMessage(ids::kAttitude, 2.6);
  s.onMessage(ids::kHighresImu, 2.6);
  s.restart();
  EXPECT_EQ(s.due(2.7).size(), 4u);
}

TEST(MavlinkStreamRequests, ArduPilotIsAskedForScaledImu) {
  StreamRequests s(MavlinkLinkParams(), Autopilot::kArduPilot);
  const auto first = s.due(0.0);
  EXPECT_EQ(first.size(), 5u);
  EXPECT_TRUE(has(first, ids::kScaledImu, 100.0));
  EXPECT_FALSE(has(first, ids::kHighresImu, 100.0));
}

TEST(MavlinkParamTable, DefaultsAreValidAndRulesAreEnforced) {
  MavlinkBridgeParams p;
  EXPECT_TRUE(validate(p).empty());
  p.engagement.px4_stream_before_mode_s = 0.5;  // PX4 would refuse OFFBOARD
  p.limits.thrust_min = 0.8;
  p.limits.thrust_max = 0.7;
  p.link.component_id = 1;  // the autopilot's own address
  const auto e = validate(p);
  EXPECT_EQ(e.size(), 3u);
  std::string all;
  for (const auto& s : e) all += s + "\n";
  EXPECT_NE(all.find("px4_stream_before_mode_s"), std::string::npos) << all;
  EXPECT_NE(all.find("thrust_min"), std::string::npos) << all;
  EXPECT_NE(all.find("target_component"), std::string::npos) << all;
}

TEST(MavlinkParamTable, DocsNodesMdListsEveryParameter) {
  std::ifstream in(std::string(POLE_QUAD_SOURCE_DIR) + "/docs/nodes.md");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  const std::size_t section = text.find("## mavlink_bridge\n");
  ASSERT_NE(section, std::string::npos);
  for (const auto& e : mavlinkBridgeParamTable().entries()) {
    EXPECT_NE(text.find("| `" + e.name + "` |", section), std::string::npos) << e.name;
  }
}
