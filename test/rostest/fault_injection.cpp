// Fault injection in the software-in-the-loop flight, one fault per .test file
// (test/rostest/fault_*.test), all with this gtest node. The vehicle servos at the 1.2 m
// stand-off, the fault is injected through sil_simulator's ~inject_fault (or, for
// "kill_manager", the nodelet manager is killed with SIGKILL and respawned by roslaunch), and
// the test asserts what the design promises:
//   - the vehicle never comes inside ~safety_radius_m (0.6 m) of the pole axis;
//   - with ~must_stay_servoing the controller never leaves servoing (the fault is absorbed),
//     otherwise it may hold level / hand back, and is back at the stand-off within
//     ~recover_within_s of the fault's end (after a hand-back, which is latched, and for
//     kill_manager, whose respawned stack starts idle, after enabling again);
//   - the onboard diagnostics name what happened: the counter ~diag_key of the status whose
//     name contains ~diag_status grows (e.g. the bridge's rejected_bad_crc);
//   - the simulated FlightCtrl's own state agrees: with ~must_stay_servoing it never handed
//     back (hand_backs_to_pilot unchanged) and applies ExternControl at the end; a fault that
//     made the controller hand back made the FlightCtrl hand back too; after recovery the
//     FlightCtrl applies ExternControl again; a hand-back comes at most its watchdog
//     (fc_extern_timeout_s) after the last ExternControl that asked for control.
// Faults that are not simulator commands: "kill_manager" (SIGKILL /onboard_manager),
// "kill_node NAME" (SIGKILL that node; roslaunch respawns it), "stall_manager S" (SIGSTOP
// /onboard_manager, SIGCONT S seconds later), "set_gain NAME VALUE" (pole_controller's
// dynamic_reconfigure; ~clear may be another set_gain).
// Parameters: ~fault, ~clear (command that ends the fault, sent ~fault_duration_s after it),
// ~fault_duration_s, ~must_stay_servoing, ~recover_within_s, ~diag_status, ~diag_key,
// ~safety_radius_m, ~max_rms_m (bound on the x, y, z RMS during the fault, when staying).
#include <signal.h>

#include <cstdio>
#include <cstdlib>
#include <sstream>

#include <ros/master.h>
#include <ros/network.h>
#include <xmlrpcpp/XmlRpcClient.h>

#include "sil_harness.h"

namespace {

using sil_test::kHeightM;
using sil_test::kStandoffM;

struct FaultSpec {
  std::string fault, clear, diag_status, diag_key;
  double duration_s = 0.0, recover_within_s = 15.0, safety_radius_m = 0.6, max_rms_m = 0.1;
  bool must_stay_servoing = false;
};

FaultSpec loadSpec() {
  ros::NodeHandle pnh("~");
  FaultSpec f;
  pnh.getParam("fault", f.fault);
  pnh.getParam("clear", f.clear);
  pnh.getParam("fault_duration_s", f.duration_s);
  pnh.getParam("recover_within_s", f.recover_within_s);
  pnh.getParam("safety_radius_m", f.safety_radius_m);
  pnh.getParam("max_rms_m", f.max_rms_m);
  pnh.getParam("must_stay_servoing", f.must_stay_servoing);
  pnh.getParam("diag_status", f.diag_status);
  pnh.getParam("diag_key", f.diag_key);
  f.recover_within_s *= sil_test::SilHarness::timeScale();
  return f;
}

// The pid of a node of this master: lookupNode, then the node's own getPid.
int nodePid(const std::string& node) {
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  args[1] = node;
  if (!ros::master::execute("lookupNode", args, result, payload, true)) return -1;
  std::string host;
  uint32_t port = 0;
  if (!ros::network::splitURI(static_cast<std::string>(payload), host, port)) return -1;
  XmlRpc::XmlRpcClient client(host.c_str(), static_cast<int>(port), "/");
  XmlRpc::XmlRpcValue req, res;
  req[0] = ros::this_node::getName();
  if (!client.execute("getPid", req, res) || res.getType() != XmlRpc::XmlRpcValue::TypeArray ||
      res.size() < 3 || static_cast<int>(res[0]) != 1) {
    return -1;
  }
  return static_cast<int>(res[2]);
}

// "set_gain NAME VALUE" through pole_controller's dynamic_reconfigure; false if not that form
// or the call failed.
bool setGain(const std::string& cmd) {
  std::istringstream in(cmd);
  std::string verb, name;
  double value = 0.0;
  if (!(in >> verb >> name >> value) || verb != "set_gain") return false;
  return ros_test::setParameter("pole_controller", name, value);
}
bool startsWith(const std::string& s, const std::string& p) {
  return s.compare(0, p.size(), p) == 0;
}

bool atStandoff(sil_test::SilHarness& h, double tol) {
  const sil_test::TruthSample s = h.latestTruth();
  return std::abs(s.x - kStandoffM) < tol && std::abs(s.y) < tol && std::abs(s.z - kHeightM) < tol;
}

long counter(sil_test::SilHarness& h, const FaultSpec& f) {
  return f.diag_key.empty() ? 0 : std::atol(h.diag(f.diag_status, f.diag_key).c_str());
}

}  // namespace

TEST(FaultInjection, VehicleStaysClearAndRecoversAndDiagnosticsNameTheFault) {
  const FaultSpec f = loadSpec();
  ASSERT_FALSE(f.fault.empty()) << "~fault is not set";
  sil_test::SilHarness h;
  ASSERT_TRUE(h.servoToStandoff(kStandoffM, kHeightM));
  h.sleep(2.0);
  if (!f.diag_key.empty()) {
    ASSERT_TRUE(h.waitFor([&] { return !h.diag(f.diag_status, f.diag_key).empty(); }, 3.0))
        << "no diagnostics key '" << f.diag_key << "' in a status named '" << f.diag_status << "'";
  }
  const long before = counter(h, f);
  ASSERT_TRUE(h.fcExternal()) << "the FlightCtrl is not applying ExternControl before the fault";
  const long hand_backs_before = h.handBacksToPilot();
  ASSERT_GE(hand_backs_before, 0);
  const double fc_timeout_s = std::atof(h.diag("sil_simulator", "fc_extern_timeout_s").c_str());
  ASSERT_GT(fc_timeout_s, 0.0) << "no fc_extern_timeout_s in sil_simulator's diagnostics";

  const double t_fault = h.now();
  const bool kill = f.fault == "kill_manager" || startsWith(f.fault, "kill_node ");
  if (kill) {
    // SIGKILL: no clean shutdown, the way a crash looks. roslaunch respawns the manager and
    // the loaders (launch/onboard.launch). The process is THIS test's manager, found through
    // this test's master (a pkill by name would also hit a parallel run's manager, and its own
    // shell, whose command line holds the pattern).
    const std::string node = f.fault == "kill_manager" ? "/onboard_manager" : f.fault.substr(10);
    const int pid = nodePid(node);
    ASSERT_GT(pid, 1) << "no pid for " << node << " from the master";
    ASSERT_EQ(::kill(pid, SIGKILL), 0);
  } else if (startsWith(f.fault, "stall_manager ")) {
    // The whole manager (estimators, controller, and the bridge while it lives there) frozen
    // and thawed, the way a scheduler or a swap storm stalls it.
    const double stall_s = std::atof(f.fault.substr(14).c_str());
    const int pid = nodePid("/onboard_manager");
    ASSERT_GT(pid, 1) << "no pid for /onboard_manager from the master";
    ASSERT_EQ(::kill(pid, SIGSTOP), 0);
    ros::WallDuration(stall_s).sleep();
    ASSERT_EQ(::kill(pid, SIGCONT), 0);
  } else if (startsWith(f.fault, "set_gain ")) {
    ASSERT_TRUE(setGain(f.fault)) << "dynamic_reconfigure refused '" << f.fault << "'";
  } else {
    h.inject(f.fault);
  }
  if (f.duration_s > 0.0) h.sleep(f.duration_s);
  if (startsWith(f.clear, "set_gain ")) {
    EXPECT_TRUE(setGain(f.clear)) << "dynamic_reconfigure refused '" << f.clear << "'";
  } else if (!f.clear.empty()) {
    h.inject(f.clear);
  }
  const double t_cleared = h.now();

  if (kill) {
    // The FlightCtrl's own timeout hands back to the pilot while the stack is dead; the
    // respawned controller publishes its (latched) mode idle; then the tracker tracks again.
    // In this order: the harness's mode and tracking state are the dead stack's until the
    // respawned nodelets publish.
    // At most the FlightCtrl's watchdog after the last frame (the stock 5.1 s when nothing
    // talks to it any more; sooner when a bridge that survives releases it), plus a
    // diagnostics period.
    EXPECT_TRUE(
        h.waitFor([&] { return h.diag("sil_simulator", "external_control_active") == "False"; },
                  fc_timeout_s + 1.5))
        << "the FlightCtrl must hand back to the pilot while the stack is dead";
    const double t_handed_back = h.now() - t_fault;
    ASSERT_TRUE(h.waitFor([&] { return h.mode() == "idle"; }, 30.0))
        << "a respawned controller must start idle, mode is '" << h.mode() << "'";
    const double t_idle = h.now() - t_fault;
    ASSERT_TRUE(h.waitForTracking(30.0)) << "the stack did not come back after the respawn";
    std::printf(
        "after the kill: FC handed back by %.2f s, respawned controller idle at %.2f s, "
        "tracking at %.2f s\n",
        t_handed_back, t_idle, h.now() - t_fault);
    ASSERT_TRUE(h.enable());
  } else {
    // A hand-back during the fault is latched (~resume_after_hand_back false): the pilot keeps
    // the vehicle after the fault until the operator enables again, which the test then does.
    bool handed_back = false;
    for (const auto& m : h.modes()) handed_back |= m.t >= t_fault && m.mode == "handed_back";
    if (handed_back) {
      h.sleep(2.0);
      EXPECT_EQ(h.mode(), "handed_back") << "a latched hand-back must not resume by itself";
      EXPECT_EQ(h.diag("pole_controller", "hand_back_latched"), "True");
      std::printf("fault '%s': handed back, still so 2 s after the fault ended: re-enabling\n",
                  f.fault.c_str());
      ASSERT_TRUE(h.enable());
    } else if (!h.waitFor([&] { return h.fcExternal(); }, 2.5)) {
      // The FlightCtrl handed back though the controller did not (e.g. the pilot's takeover,
      // and a bridge that latches any hand-back until it is enabled again).
      std::printf(
          "fault '%s': the FlightCtrl is still with the pilot 2.5 s after the fault "
          "ended: re-enabling\n",
          f.fault.c_str());
      ASSERT_TRUE(h.enable());
    }
  }
  // Recovered: the controller servoing the vehicle at the stand-off with the FlightCtrl
  // applying its commands (the pilot's hover can be there too while the controller is still
  // idle, or while the FlightCtrl ignores it).
  const bool recovered =
      h.waitFor([&] { return h.mode() == "servoing" && h.fcExternal() && atStandoff(h, 0.06); },
                f.recover_within_s);
  const double t_end = h.now();
  const sil_test::SilHarness::Score s = h.score(t_fault, t_end);
  // Diagnostics arrive about once a second: the count may show up to a period after the
  // vehicle is back (fault_imu_absurd once read 0 -> 0 right at its 1 s fault's end).
  if (!f.diag_key.empty()) h.waitFor([&] { return counter(h, f) > before; }, 3.0);
  const long after = counter(h, f);
  bool left_servoing = false;
  std::string modes_seen;
  for (const auto& m : h.modes()) {
    if (m.t < t_fault) continue;
    left_servoing |= m.mode != "servoing";
    modes_seen += m.mode + " ";
  }
  std::printf(
      "fault '%s': %.1f s active; back at the stand-off %.2f s after it ended (%s); "
      "distance to the pole %.3f..%.3f m; RMS x %.4f y %.4f z %.4f m; modes after the fault: "
      "%s; %s/%s %ld -> %ld\n",
      f.fault.c_str(), t_cleared - t_fault, t_end - t_cleared, recovered ? "yes" : "NO",
      s.min_distance, s.max_distance, s.rms_x, s.rms_y, s.rms_z, modes_seen.c_str(),
      f.diag_status.c_str(), f.diag_key.c_str(), before, after);

  EXPECT_GT(s.min_distance, f.safety_radius_m) << "the vehicle came inside the safety radius";
  EXPECT_TRUE(recovered) << "not back at the stand-off within " << f.recover_within_s << " s";
  EXPECT_EQ(h.mode(), "servoing");
  if (f.must_stay_servoing) {
    EXPECT_FALSE(left_servoing) << "the fault should have been absorbed; modes: " << modes_seen;
    EXPECT_LT(std::max({s.rms_x, s.rms_y, s.rms_z}), f.max_rms_m);
  }
  // The FlightCtrl's own state.
  const long hand_backs_after = h.handBacksAtEnd();
  const double latency =
      std::atof(h.diag("sil_simulator", "fc_hand_back_after_last_command_s").c_str());
  std::printf(
      "FlightCtrl: hand-backs %ld -> %ld, external %s, last hand-back %.3f s after the "
      "last command before it (watchdog %.2f s)\n",
      hand_backs_before, hand_backs_after, h.fcExternal() ? "yes" : "no", latency, fc_timeout_s);
  EXPECT_TRUE(h.fcExternal()) << "the FlightCtrl is not applying the stack's commands at the end";
  if (f.must_stay_servoing) {
    EXPECT_EQ(hand_backs_after, hand_backs_before) << "the FlightCtrl handed back to the pilot";
  }
  if (left_servoing && modes_seen.find("handed_back") != std::string::npos) {
    EXPECT_GT(hand_backs_after, hand_backs_before)
        << "the controller handed back but the FlightCtrl never gave the pilot the vehicle";
  }
  if (hand_backs_after > hand_backs_before) {
    // No firmware holds a command longer than its watchdog (20 ms ticks, 0.1 s for the loop).
    EXPECT_LE(latency, fc_timeout_s + 0.1);
  }
  if (kill) {
    EXPECT_GT(hand_backs_after, hand_backs_before);
  }
  if (!f.diag_key.empty()) {
    EXPECT_GT(after, before) << "diagnostics '" << f.diag_status << "/" << f.diag_key
                             << "' did not count the fault";
  }
  // sil_simulator's diagnostics update about once a second: give the clear time to show.
  EXPECT_TRUE(h.waitFor([&] { return h.diag("sil_simulator", "faults_active") == "none"; }, 3.0))
      << "a fault is still active: '" << h.diag("sil_simulator", "faults_active") << "'";
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "fault_injection");
  return RUN_ALL_TESTS();
}
