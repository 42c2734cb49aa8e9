// evaluate_flight on bags written with the rosbag C++ API from the synthetic flight (known
// Vicon transform, marker offset, latency): the bag reader's conversions, the tool's exit
// codes, its tables in every format, and its messages for a missing topic.
#include <geometry_msgs/PointStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <std_msgs/String.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <opencv2/core.hpp>
#include <sstream>
#include <string>

#include "pole_quad/FilterState.h"
#include "pole_quad/PoleLines.h"
#include "pole_quad/evaluation/flight_evaluation.h"
#include "ros_adapters/flight_bag.h"
#include "test_evaluation_synthetic.h"

namespace ev = pole_quad::evaluation;
namespace syn = pole_quad::evaluation::synthetic;

namespace {

struct BagOptions {
  bool vicon = true, altitude = true, ground_truth = true;
  // The horizontal state named, with two bias states after the six physical ones (an EKF
  // that estimates the attitude bias); the first message lacks "pitch_rad" (refused).
  bool bias_states = false;
};

void writeBag(const std::string& path, const syn::Config& c, const BagOptions& o) {
  const ev::FlightLog log = syn::make(c);
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  const ros::Time t0(c.start_s);
  std_msgs::String mode;
  mode.data = "servoing";
  bag.write("/control/mode", t0, mode);
  geometry_msgs::PointStamped sp;
  sp.header.stamp = t0;
  sp.header.frame_id = "pole";  // REP-103: z up = height
  sp.point.x = -1.2;
  sp.point.z = 1.0;
  bag.write("/control/setpoint", t0, sp);
  for (const auto& h : log.horizontal) {
    pole_quad::FilterState m;
    m.header.stamp = ros::Time(h.t);
    m.header.frame_id = "pole_ned";
    m.state.assign(h.x.data(), h.x.data() + 6);
    if (o.bias_states) {
      m.names = {"x_m",      "y_m",       "vx_mps",        "vy_mps",
                 "roll_rad", "pitch_rad", "roll_bias_rad", "pitch_bias_rad"};
      if (&h == &log.horizontal.front()) m.names[5] = "pitch";
      m.state.push_back(0.3);
      m.state.push_back(-0.2);
      Eigen::Matrix<double, 8, 8> P8 = Eigen::Matrix<double, 8, 8>::Identity() * 0.01;
      P8.topLeftCorner<6, 6>() = h.P;
      P8(0, 6) = P8(6, 0) = 1e-5;  // a cross term that must not leak into the 6x6 block
      for (int i = 0; i < 8; ++i)
        for (int j = 0; j < 8; ++j) m.covariance.push_back(P8(i, j));
    } else {
      for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j) m.covariance.push_back(h.P(i, j));
    }
    bag.write("/estimation/horizontal", m.header.stamp, m);
    pole_quad::PoleLines l;
    l.header.stamp = m.header.stamp;
    l.status = pole_quad::PoleLines::STATUS_TRACKING;
    bag.write("/pole/lines", m.header.stamp, l);
    if (o.ground_truth) {
      const syn::Truth tr = syn::truthAt(c, h.t - c.start_s);
      const Eigen::Matrix3d wrb = pole_quad::geometry::worldFromBody(tr.roll, tr.pitch, 0.0);
      const Eigen::Matrix3d pole_r_base = pole_quad::geometry::rotationToRep(wrb);
      const Eigen::Quaterniond q(pole_r_base);
      nav_msgs::Odometry g;
      g.header.stamp = m.header.stamp;
      g.header.frame_id = "pole";
      g.child_frame_id = "base_link";
      const Eigen::Vector3d p = pole_quad::geometry::vectorToRep(tr.p),
                            v = pole_r_base.transpose() * pole_quad::geometry::vectorToRep(tr.v);
      g.pose.pose.position.x = p.x();
      g.pose.pose.position.y = p.y();
      g.pose.pose.position.z = p.z();
      g.pose.pose.orientation.w = q.w();
      g.pose.pose.orientation.x = q.x();
      g.pose.pose.orientation.y = q.y();
      g.pose.pose.orientation.z = q.z();
      g.twist.twist.linear.x = v.x();
      g.twist.twist.linear.y = v.y();
      g.twist.twist.linear.z = v.z();
      bag.write("/sim/ground_truth", m.header.stamp, g);
    }
  }
  if (o.altitude) {
    for (const auto& a : log.altitude) {
      pole_quad::FilterState m;
      m.header.stamp = ros::Time(a.t);
      m.state = {a.x[0], a.x[1]};
      m.covariance = {a.P(0, 0), a.P(0, 1), a.P(1, 0), a.P(1, 1)};
      bag.write("/estimation/altitude", m.header.stamp, m);
    }
  }
  if (o.vicon) {
    for (const auto& v : log.vicon) {
      geometry_msgs::TransformStamped m;
      m.header.stamp = ros::Time(v.t);
      m.header.frame_id = "vicon_world";
      m.child_frame_id = "vicon/pole_quad/pole_quad";
      m.transform.translation.x = v.position_m.x();
      m.transform.translation.y = v.position_m.y();
      m.transform.translation.z = v.position_m.z();
      m.transform.rotation.w = v.orientation.w();
      m.transform.rotation.x = v.orientation.x();
      m.transform.rotation.y = v.orientation.y();
      m.transform.rotation.z = v.orientation.z();
      bag.write("/vicon/pole_quad/pole_quad", m.header.stamp, m);
    }
  }
  bag.close();
}

int run(const std::string& args, std::string* output) {
  const std::string log = ::testing::TempDir() + "/evaluate_flight.log";
  const std::string cmd =
      std::string(POLE_QUAD_TOOL_DIR) + "/evaluate_flight " + args + " > " + log + " 2>&1";
  const int rc = std::system(cmd.c_str());
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  *output = ss.str();
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

class EvaluateFlightBag : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = ::testing::TempDir() + "/evaluation_bag";
    std::system(("mkdir -p " + dir_).c_str());
    syn::Config c;
    c.duration_s = 20.0;
    writeBag(dir_ + "/full.bag", c, BagOptions());
    BagOptions no_vicon;
    no_vicon.vicon = false;
    no_vicon.ground_truth = false;
    writeBag(dir_ + "/no_vicon.bag", c, no_vicon);
    BagOptions biased;
    biased.bias_states = true;
    writeBag(dir_ + "/biased.bag", c, biased);
  }
  static std::string dir_;
};
std::string EvaluateFlightBag::dir_;

}  // namespace

TEST_F(EvaluateFlightBag, ReaderConvertsFramesAndFindsTheViconTopic) {
  ev::FlightLog log;
  std::string error;
  ASSERT_TRUE(pole_quad::tools::readFlightBag(dir_ + "/full.bag",
                                              pole_quad::tools::FlightBagTopics(), &log, &error))
      << error;
  EXPECT_EQ(log.name, "full");
  EXPECT_EQ(log.horizontal.size(), 2000u);
  EXPECT_EQ(log.altitude.size(), 1400u);
  EXPECT_EQ(log.vicon.size(), 2000u);
  EXPECT_EQ(log.tracks.size(), 2000u);
  ASSERT_EQ(log.setpoints.size(), 1u);
  EXPECT_NEAR(log.setpoints[0].position_m.z(), -1.0, 1e-12);  // height 1 m up = z -1 in W
  ASSERT_EQ(log.modes.size(), 1u);
  EXPECT_TRUE(log.notes.empty()) << log.notes.front();
  // Ground truth back in W: position, velocity and attitude of the synthetic trajectory.
  syn::Config c;
  const syn::Truth tr = syn::truthAt(c, log.ground_truth[500].t - c.start_s);
  EXPECT_LT((log.ground_truth[500].position_m - tr.p).norm(), 1e-6);
  EXPECT_LT((log.ground_truth[500].velocity_mps - tr.v).norm(), 1e-6);
  EXPECT_NEAR(log.ground_truth[500].roll_rad, tr.roll, 1e-6);
  EXPECT_NEAR(log.ground_truth[500].pitch_rad, tr.pitch, 1e-6);
}

TEST_F(EvaluateFlightBag, ToolRecoversTheLatencyAndWritesTables) {
  std::string out;
  const std::string res = dir_ + "/out_full";
  const int rc = run(dir_ + "/full.bag --truth vicon --out " + res, &out);
  ASSERT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("Table I"), std::string::npos);
  cv::FileStorage fs(res + "/metrics.json", cv::FileStorage::READ | cv::FileStorage::FORMAT_JSON);
  ASSERT_TRUE(fs.isOpened());
  const cv::FileNode f = fs["flights"][0];
  EXPECT_EQ(static_cast<std::string>(f["truth_source"]), "vicon");
  // 20 s of 1 cm position noise: the offset is known to ~1.1 ms (1 sigma).
  EXPECT_NEAR(static_cast<double>(f["alignment"]["time_offset"]), 17.0, 3.5);  // ms
  EXPECT_NEAR(static_cast<double>(f["alignment"]["pole_yaw_in_vicon"]), 30.0, 0.3);
  EXPECT_NEAR(static_cast<double>(f["table1"]["x"]), 0.01, 0.0015);
  EXPECT_NEAR(static_cast<double>(f["table1"]["roll"]), 0.573, 0.09);  // 0.01 rad in deg
  EXPECT_GT(static_cast<int>(f["table2"]["samples"]), 1900);
  std::ifstream png(res + "/fig12_0_full.png");
  EXPECT_TRUE(png.good());
}

TEST_F(EvaluateFlightBag, ToolDefaultsToTheExactTruth) {
  std::string out;
  const std::string res = dir_ + "/out_default";
  ASSERT_EQ(run(dir_ + "/full.bag --out " + res, &out), 0) << out;
  EXPECT_NE(out.find("full = ground_truth"), std::string::npos) << out;
  cv::FileStorage fs(res + "/metrics.json", cv::FileStorage::READ | cv::FileStorage::FORMAT_JSON);
  const cv::FileNode f = fs["flights"][0];
  EXPECT_EQ(static_cast<std::string>(f["truth_source"]), "ground_truth");
  EXPECT_EQ(static_cast<double>(f["truth_noise"]["vx"]), 0.0);
  EXPECT_NEAR(static_cast<double>(f["table1"]["x"]), 0.01, 0.0015);
  EXPECT_NEAR(static_cast<double>(f["nees_per_state"]["x"]), 1.0, 0.1);
  // With Vicon as the truth its noise is part of the consistency figures.
  const std::string vi = dir_ + "/out_vicon_noise";
  ASSERT_EQ(run(dir_ + "/full.bag --truth vicon --out " + vi, &out), 0) << out;
  cv::FileStorage fv(vi + "/metrics.json", cv::FileStorage::READ | cv::FileStorage::FORMAT_JSON);
  EXPECT_NEAR(static_cast<double>(fv["flights"][0]["truth_noise"]["x"]), 0.0005, 1e-9);
  EXPECT_NEAR(static_cast<double>(fv["flights"][0]["truth_noise"]["pitch"]), 0.1, 1e-9);  // deg
}

TEST_F(EvaluateFlightBag, StatesAreSelectedByName) {
  ev::FlightLog plain, biased;
  std::string error;
  ASSERT_TRUE(pole_quad::tools::readFlightBag(dir_ + "/full.bag",
                                              pole_quad::tools::FlightBagTopics(), &plain, &error))
      << error;
  ASSERT_TRUE(pole_quad::tools::readFlightBag(dir_ + "/biased.bag",
                                              pole_quad::tools::FlightBagTopics(), &biased, &error))
      << error;
  // The first message of biased.bag lacks "pitch_rad": refused and named.
  ASSERT_EQ(biased.horizontal.size() + 1, plain.horizontal.size());
  bool named = false;
  for (const auto& n : biased.notes)
    named |= n.find("estimation/horizontal: 1 messages refused") != std::string::npos;
  EXPECT_TRUE(named);
  for (std::size_t k : {std::size_t(0), std::size_t(500), biased.horizontal.size() - 1}) {
    EXPECT_EQ(biased.horizontal[k].t, plain.horizontal[k + 1].t);
    EXPECT_EQ((biased.horizontal[k].x - plain.horizontal[k + 1].x).norm(), 0.0) << k;
    EXPECT_EQ((biased.horizontal[k].P - plain.horizontal[k + 1].P).norm(), 0.0) << k;
  }
  const ev::FlightEvaluation e = ev::evaluateFlight(biased, ev::EvaluationParams());
  EXPECT_NEAR(e.consistency.horizontal_nees_mean, 6.0, 0.6);
}

TEST_F(EvaluateFlightBag, GivenTransformAndGroundTruthAgree) {
  std::string out;
  syn::Config c;
  std::ostringstream given;
  given << c.pole_in_vicon_m.x() << "," << c.pole_in_vicon_m.y() << "," << c.pole_in_vicon_m.z()
        << "," << c.yaw_vicon_deg;
  const std::string res = dir_ + "/out_given";
  ASSERT_EQ(run(dir_ + "/full.bag --vicon-to-pole " + given.str() + " --interval 2 18 --out " + res,
                &out),
            0)
      << out;
  const std::string gt = dir_ + "/out_gt";
  ASSERT_EQ(run(dir_ + "/full.bag --truth ground_truth --interval 2 18 --out " + gt, &out), 0)
      << out;
  cv::FileStorage a(res + "/metrics.json", cv::FileStorage::READ | cv::FileStorage::FORMAT_JSON);
  cv::FileStorage b(gt + "/metrics.json", cv::FileStorage::READ | cv::FileStorage::FORMAT_JSON);
  for (const char* s : {"x", "y", "z", "vx", "vy", "vz"}) {
    const double va = a["flights"][0]["table1"][s], vb = b["flights"][0]["table1"][s];
    EXPECT_NEAR(va, vb, 0.1 * vb) << s;
  }
  EXPECT_EQ(static_cast<std::string>(b["flights"][0]["truth_source"]), "ground_truth");
}

TEST_F(EvaluateFlightBag, MissingViconIsNamedAndTheRestEvaluated) {
  std::string out;
  const std::string res = dir_ + "/out_two";
  const int rc = run(dir_ + "/full.bag " + dir_ + "/no_vicon.bag --out " + res, &out);
  EXPECT_EQ(rc, 2) << out;  // evaluated with problems
  EXPECT_NE(out.find("no_vicon: topic /vicon/<subject>/<segment> (geometry_msgs/TransformStamped) "
                     "is not in the bag"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("| quantity | unit | full | no_vicon |"), std::string::npos);
  std::ifstream csv(res + "/tables.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "table,quantity,unit,full,no_vicon");
}

TEST_F(EvaluateFlightBag, BadInputsGiveClearErrors) {
  std::string out;
  EXPECT_EQ(run(dir_ + "/does_not_exist.bag --out " + dir_ + "/out_bad", &out), 1);
  EXPECT_NE(out.find("cannot open bag"), std::string::npos) << out;
  EXPECT_EQ(run(dir_ + "/full.bag", &out), 1);  // no --out
  EXPECT_NE(out.find("--out"), std::string::npos);
  EXPECT_EQ(run(dir_ + "/full.bag --out " + dir_ + "/o --vicon-to-pole 1,2", &out), 1);
  EXPECT_NE(out.find("x,y,z,yaw_deg"), std::string::npos);
  EXPECT_EQ(run(dir_ + "/full.bag --out " + dir_ + "/o --interval 5 2", &out), 1);
  EXPECT_EQ(run(dir_ + "/full.bag --out " + dir_ + "/o --truth oracle", &out), 1);
  // A bag cut short (a recorder killed mid-write, a copy interrupted): refused, no crash.
  {
    std::ifstream in(dir_ + "/full.bag", std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(dir_ + "/cut.bag", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  }
  EXPECT_EQ(run(dir_ + "/cut.bag --out " + dir_ + "/o", &out), 1);
  EXPECT_NE(out.find("cannot open bag"), std::string::npos) << out;
  // A file that is not a bag.
  std::ofstream(dir_ + "/junk.bag") << "not a bag";
  EXPECT_EQ(run(dir_ + "/junk.bag --out " + dir_ + "/o", &out), 1);
  EXPECT_NE(out.find("cannot open bag"), std::string::npos) << out;
}
