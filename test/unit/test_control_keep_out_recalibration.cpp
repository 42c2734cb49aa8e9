// The keep-out monitor's geometry re-sent with every frame, as the controller nodelet does with
// each camera_info (the camera publishes one per image, 100 Hz): an unchanged calibration and
// diameter must keep the edge history, or the closing-speed check (a window of frames) and the
// disagreement check (a persistence time) never see more than one frame; a changed one must
// still start afresh, the old ranges being in another scale.
#include <gtest/gtest.h>

#include <cmath>

#include "pole_quad/control/keep_out_monitor.h"
#include "pole_quad/control/servo_cycle.h"
#include "pole_quad/geometry/pole_projection.h"

using namespace pole_quad::control;
namespace geo = pole_quad::geometry;

namespace {

// The exact edges of a 0.15 m pole seen from (x, 0) facing it with the default camera.
std::array<geo::ImageLine, 2> edges(double x) {
  geo::PoleParams pole;
  pole.diameter_m = 0.15;
  geo::PoleView v;
  EXPECT_TRUE(geo::projectPoleEdges(geo::CameraIntrinsics(), pole, x, 0.0, 0.0, 0.0, 0.0, &v));
  return v.lines;
}

HorizontalEstimate horizontal(double stamp_s, std::uint64_t updates, double x, double vx) {
  HorizontalEstimate h;
  h.stamp_s = stamp_s;
  h.position_m << x, 0.0;
  h.velocity_mps << vx, 0.0;
  h.updates = updates;
  return h;
}

AltitudeEstimate altitude(double stamp_s) {
  AltitudeEstimate a;
  a.stamp_s = stamp_s;
  a.z_m = -0.6;
  return a;
}

// What cameraFromCalibration makes of the same camera_info message each time: equal fields.
geo::CameraIntrinsics calibration() { return geo::CameraIntrinsics(); }

// Closing at 0.6 m/s from 0.84 m (inside min_range_m + closing_guard_m = 0.85 m) at 100 Hz, the
// geometry set before every frame when `resend`; the first closing-speed breach's time after the
// first frame, or -1 when none within 0.3 s (the range then still 0.66 m, above min_range_m).
double firstClosingBreach(bool resend) {
  KeepOutMonitor m;
  m.setGeometry(calibration(), 0.15);
  for (int i = 0; i <= 30; ++i) {
    const double t = 0.01 * i;
    if (resend) m.setGeometry(calibration(), 0.15);
    const double x = -0.84 + 0.6 * t;
    m.onEdges(t, edges(x));
    if (m.check(t, -x) == KeepOutBreach::kClosingSpeed) return t;
  }
  return -1.0;
}

}  // namespace

TEST(KeepOutRecalibration, AnUnchangedGeometryEveryFrameKeepsTheClosingSpeedCheck) {
  // Set once (the offline sims): the window fills and 0.6 m/s > 0.4 m/s trips the check once
  // 3/4 of the 0.2 s window is there (0.15 s).
  const double once = firstClosingBreach(false);
  ASSERT_GE(once, 0.0);
  EXPECT_NEAR(once, 0.15, 0.01 + 1e-9);  // one frame: the first with a span >= 0.15 s
  // Re-sent before every frame (the nodelet with camera_info at 100 Hz): the same.
  EXPECT_EQ(firstClosingBreach(true), once);
}

TEST(KeepOutRecalibration, AnUnchangedGeometryEveryFrameKeepsTheDisagreementPersisting) {
  KeepOutMonitor m;
  m.setGeometry(calibration(), 0.15);
  // Edges at 0.8 m, the filter at 1.2 m: 0.4 m apart against 0.15 m + 15% of 1.2 m = 0.33 m.
  double tripped = -1.0;
  for (int i = 0; i <= 30 && tripped < 0.0; ++i) {
    const double t = 0.01 * i;
    m.setGeometry(calibration(), 0.15);
    m.onEdges(t, edges(-0.8));
    if (m.check(t, 1.2) == KeepOutBreach::kDisagreement) tripped = t;
  }
  EXPECT_NEAR(tripped, 0.1, 1e-9);  // disagreement_persist_s after the first disagreeing frame
  EXPECT_EQ(m.counters().disagreement, 1u);
}

TEST(KeepOutRecalibration, AChangedCalibrationOrDiameterStillStartsAfresh) {
  // Each change alone: the history (ranges in the old scale) goes, so no closing speed until
  // the window has refilled, and no disagreement carried over.
  const auto change = [](int which, geo::CameraIntrinsics* c, double* d) {
    switch (which) {
      case 0:
        c->fx += 1.0;
        break;
      case 1:
        c->fy += 1.0;
        break;
      case 2:
        c->u0 += 1.0;
        break;
      case 3:
        c->v0 += 1.0;
        break;
      case 4:
        c->width = 640;
        break;
      case 5:
        c->height = 480;
        break;
      case 6:
        c->distortion.k1 = -0.1;
        break;
      case 7:
        c->distortion.k2 = 0.01;
        break;
      case 8:
        c->distortion.p1 = 0.001;
        break;
      case 9:
        c->distortion.p2 = 0.001;
        break;
      case 10:
        c->distortion.k3 = 0.001;
        break;
      default:
        *d = 0.16;
        break;
    }
  };
  for (int which = 0; which <= 11; ++which) {
    KeepOutMonitor m;
    m.setGeometry(calibration(), 0.15);
    for (int i = 0; i <= 20; ++i) m.onEdges(0.01 * i, edges(-0.84 + 0.6 * 0.01 * i));
    ASSERT_NEAR(m.closingSpeed(), 0.6, 0.01) << which;  // exact edges: the fit is exact
    geo::CameraIntrinsics c = calibration();
    double d = 0.15;
    change(which, &c, &d);
    m.setGeometry(c, d);
    EXPECT_TRUE(std::isnan(m.closingSpeed())) << which;
    EXPECT_TRUE(std::isnan(m.edgesRange())) << which;
    m.onEdges(0.21, edges(-0.84 + 0.6 * 0.21));
    EXPECT_TRUE(std::isnan(m.closingSpeed())) << which;  // one frame is no window
  }
  // And the unchanged one keeps it: the same 21 frames, re-sent, one more frame.
  KeepOutMonitor m;
  m.setGeometry(calibration(), 0.15);
  for (int i = 0; i <= 20; ++i) m.onEdges(0.01 * i, edges(-0.84 + 0.6 * 0.01 * i));
  m.setGeometry(calibration(), 0.15);
  EXPECT_NEAR(m.closingSpeed(), 0.6, 0.01);
  m.onEdges(0.21, edges(-0.84 + 0.6 * 0.21));
  EXPECT_NEAR(m.closingSpeed(), 0.6, 0.01);
}

TEST(KeepOutRecalibration, TheServoCycleHandsBackOnClosingWithTheGeometryResentEveryFrame) {
  // The nodelet's order per frame: camera_info (setKeepOutGeometry), the tracker's lines
  // (onEdges), the EKF's estimate (a cycle). Servoing at 1.2 m, then the vehicle (filter and
  // edges agreeing) closes at 0.6 m/s: the monitor must hand back inside the guard (0.85 m)
  // within the window (0.2 s), i.e. before 0.85 - 0.6 * 0.2 = 0.73 m, above min_range_m.
  ServoCycle c;
  c.setKeepOutGeometry(calibration(), 0.15);
  c.enable(true, 0.0);
  std::uint64_t n = 0;
  double range_at_breach = -1.0;
  for (int i = 0; i <= 200 && range_at_breach < 0.0; ++i) {
    const double t = 0.01 * i;
    const double x = t < 1.0 ? -1.2 : -1.2 + 0.6 * (t - 1.0);
    const double vx = t < 1.0 ? 0.0 : 0.6;
    c.setKeepOutGeometry(calibration(), 0.15);
    c.onAltitude(altitude(t));
    c.onEdges(t, true, edges(x));
    const CycleResult r = c.cycle(c.onHorizontal(horizontal(t, ++n, x, vx), t + 0.02), t + 0.02);
    if (t < 1.0) {
      ASSERT_EQ(r.breach, KeepOutBreach::kNone) << t;
      if (t >= 0.5) {
        ASSERT_EQ(c.mode(), ServoMode::kServoing) << t;
      }
    }
    if (r.breach != KeepOutBreach::kNone) {
      EXPECT_EQ(r.breach, KeepOutBreach::kClosingSpeed);
      EXPECT_EQ(c.handBackReason(), HandBackReason::kKeepOut);
      range_at_breach = -x;
    }
  }
  EXPECT_LE(range_at_breach, 0.85);
  EXPECT_GE(range_at_breach, 0.73);
}
