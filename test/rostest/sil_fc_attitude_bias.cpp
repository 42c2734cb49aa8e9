// sil_fc_attitude_bias.test: the approach of sil_hover (2 m -> 1.2 m at the 0.1 m/s limit) with
// a constant FlightCtrl attitude error injected just before enabling (fault
// "fc_attitude_bias ROLL PITCH", ~roll_deg ~pitch_deg, on top of the FC's wandering error).
// The horizontal EKF carries the FC's error as states, so against the simulator's exact truth:
// the vehicle arrives within ~arrival_s (8 s without a stall), the EKF's pitch error, in 1 s
// means from 5 s after the fault on, stays below ~max_pitch_error_deg, and the range-velocity
// error (EKF vx minus true vx, 1 s means over the approach) has an RMS below ~max_vx_rms_mps and
// no mean beyond ~max_vx_worst_mps (the 0.1 m/s limit: beyond it the approach stalls).
#include <pole_quad/FilterState.h>

#include <Eigen/Geometry>

#include "sil_harness.h"

using sil_test::kHeightM;
using sil_test::kStandoffM;

namespace {

struct Sample {
  double stamp = 0.0;
  double vx = 0.0, pitch = 0.0;  // paper W (pole_ned: x as the pole frame's, pitch up +)
};

class Recorder {
 public:
  Recorder() {
    est_sub_ = nh_.subscribe("estimation/horizontal", 200, &Recorder::onEstimate, this);
    truth_sub_ = nh_.subscribe("sim/ground_truth", 400, &Recorder::onTruth, this);
  }
  std::vector<Sample> estimates() {
    std::lock_guard<std::mutex> l(m_);
    return est_;
  }
  std::vector<Sample> truth() {
    std::lock_guard<std::mutex> l(m_);
    return truth_;
  }
  double latestTruthStamp() {
    std::lock_guard<std::mutex> l(m_);
    return truth_.empty() ? 0.0 : truth_.back().stamp;
  }

 private:
  void onEstimate(const pole_quad::FilterState::ConstPtr& m) {
    if (m->state.size() < 6) return;
    std::lock_guard<std::mutex> l(m_);
    est_.push_back({m->header.stamp.toSec(), m->state[2], m->state[5]});
  }
  void onTruth(const nav_msgs::Odometry::ConstPtr& m) {
    const auto& q = m->pose.pose.orientation;
    const Eigen::Matrix3d R = Eigen::Quaterniond(q.w, q.x, q.y, q.z).toRotationMatrix();
    // REP-103 (FLU in a z-up frame) to the paper's FRD: pitch changes sign.
    const double pitch_flu = std::asin(std::max(-1.0, std::min(1.0, -R(2, 0))));
    std::lock_guard<std::mutex> l(m_);
    truth_.push_back({m->header.stamp.toSec(), m->twist.twist.linear.x, -pitch_flu});
  }

  ros::NodeHandle nh_;
  ros::Subscriber est_sub_, truth_sub_;
  std::mutex m_;
  std::vector<Sample> est_, truth_;
};

// Truth interpolated at stamp t (false outside the record).
bool truthAt(const std::vector<Sample>& truth, double t, Sample* out) {
  auto it = std::lower_bound(truth.begin(), truth.end(), t,
                             [](const Sample& s, double v) { return s.stamp < v; });
  if (it == truth.begin() || it == truth.end()) return false;
  const Sample& b = *it;
  const Sample& a = *(it - 1);
  const double w = (t - a.stamp) / std::max(1e-9, b.stamp - a.stamp);
  out->stamp = t;
  out->vx = a.vx + w * (b.vx - a.vx);
  out->pitch = a.pitch + w * (b.pitch - a.pitch);
  return true;
}

// 1 s means of the estimate's error over [t0, t1) (stamps).
struct Means {
  std::vector<double> vx, pitch;
};
Means oneSecondMeans(const std::vector<Sample>& est, const std::vector<Sample>& truth, double t0,
                     double t1) {
  Means m;
  for (double a = t0; a + 1.0 <= t1 + 1e-9; a += 1.0) {
    double sv = 0.0, sp = 0.0;
    int n = 0;
    for (const Sample& e : est) {
      Sample t;
      if (e.stamp < a || e.stamp >= a + 1.0 || !truthAt(truth, e.stamp, &t)) continue;
      sv += e.vx - t.vx;
      sp += e.pitch - t.pitch;
      ++n;
    }
    if (n < 20) continue;
    m.vx.push_back(sv / n);
    m.pitch.push_back(sp / n);
  }
  return m;
}

double rms(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x * x;
  return v.empty() ? 0.0 : std::sqrt(s / v.size());
}
double worst(const std::vector<double>& v) {
  double w = 0.0;
  for (double x : v) w = std::max(w, std::abs(x));
  return w;
}

}  // namespace

TEST(SilFcAttitudeBias, ApproachesWithoutStallingAndKeepsTheTruePitch) {
  ros::NodeHandle pnh("~");
  double roll_deg = 1.0, pitch_deg = -1.0, arrival_s = 15.0, max_pitch_error_deg = 0.3;
  double max_vx_rms = 0.04, max_vx_worst = 0.08;
  pnh.getParam("roll_deg", roll_deg);
  pnh.getParam("pitch_deg", pitch_deg);
  pnh.getParam("arrival_s", arrival_s);
  pnh.getParam("max_pitch_error_deg", max_pitch_error_deg);
  pnh.getParam("max_vx_rms_mps", max_vx_rms);
  pnh.getParam("max_vx_worst_mps", max_vx_worst);
  sil_test::SilHarness h;
  Recorder rec;
  ASSERT_TRUE(h.waitForTracking(25.0)) << "the tracker never tracked the simulated pole";
  ASSERT_TRUE(h.faultLinkUp(5.0)) << "sil_simulator/inject_fault has no subscriber";
  char fault[96];
  std::snprintf(fault, sizeof(fault), "fc_attitude_bias %g %g", roll_deg, pitch_deg);
  h.inject(fault);
  ASSERT_TRUE(
      h.waitFor([&] { return h.diag("sil_simulator", "last_fault").find(fault) == 0; }, 5.0))
      << "the simulator did not take '" << fault << "'";
  const double stamp_fault = rec.latestTruthStamp();
  h.setSetpoint(kStandoffM, 0.0, kHeightM);
  h.sleep(0.3);
  ASSERT_TRUE(h.enable());
  const double t_enable = h.now();
  const double stamp_enable = rec.latestTruthStamp();
  const bool arrived = h.waitForArrival(kStandoffM, kHeightM, 0.08, 30.0);
  const double approach_s = h.now() - t_enable;
  const double stamp_arrival = rec.latestTruthStamp();
  h.sleep(5.0);
  const std::vector<Sample> est = rec.estimates(), truth = rec.truth();
  const Means approach = oneSecondMeans(est, truth, stamp_enable, stamp_arrival);
  const Means settled = oneSecondMeans(est, truth, stamp_fault + 5.0, rec.latestTruthStamp());
  std::printf(
      "sil_fc_attitude_bias '%s': approach %.1f s (%s); range-velocity error (1 s means, %zu) "
      "RMS %.4f worst %.4f m/s; pitch error from 5 s after the fault (1 s means, %zu) RMS %.3f "
      "worst %.3f deg\n",
      fault, approach_s, arrived ? "arrived" : "NOT arrived", approach.vx.size(), rms(approach.vx),
      worst(approach.vx), settled.pitch.size(), rms(settled.pitch) * 180.0 / M_PI,
      worst(settled.pitch) * 180.0 / M_PI);
  std::fflush(stdout);
  EXPECT_TRUE(arrived);
  EXPECT_LT(approach_s, arrival_s * sil_test::SilHarness::timeScale());
  ASSERT_GE(approach.vx.size(), 3u);
  ASSERT_GE(settled.pitch.size(), 5u);
  EXPECT_LT(rms(approach.vx), max_vx_rms);
  EXPECT_LT(worst(approach.vx), max_vx_worst);
  EXPECT_LT(worst(settled.pitch) * 180.0 / M_PI, max_pitch_error_deg);
  EXPECT_EQ(h.mode(), "servoing");
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "sil_fc_attitude_bias_test");
  return RUN_ALL_TESTS();
}
