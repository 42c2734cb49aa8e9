// The flight evaluator's core on a synthetic flight with a known Vicon transform, marker
// offset and latency: it must recover them, and its Table I must match the injected noise.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <opencv2/core.hpp>
#include <string>

#include "pole_quad/evaluation/flight_evaluation.h"
#include "pole_quad/evaluation/report_writer.h"
#include "pole_quad/evaluation/time_series.h"
#include "pole_quad/evaluation/vicon_alignment.h"
#include "test_evaluation_synthetic.h"

namespace ev = pole_quad::evaluation;
namespace syn = pole_quad::evaluation::synthetic;

namespace {

double angleBetween(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

}  // namespace

TEST(EvaluationTimeSeries, GapsAndBrackets) {
  const std::vector<double> t = {0.0, 0.01, 0.02, 0.03, 0.5, 0.51, 0.52};
  EXPECT_NEAR(ev::medianSpacing(t), 0.01, 1e-12);
  const double thr = ev::gapThreshold(t, 5.0, 0.05);
  EXPECT_NEAR(thr, 0.05, 1e-12);
  const auto gaps = ev::findGaps(t, thr);
  ASSERT_EQ(gaps.size(), 1u);
  EXPECT_NEAR(gaps[0].start_s, 0.03, 1e-12);
  EXPECT_NEAR(gaps[0].length(), 0.47, 1e-12);
  std::size_t i = 0;
  double w = 0;
  ASSERT_TRUE(ev::bracket(t, 0.015, thr, &i, &w));
  EXPECT_EQ(i, 1u);
  EXPECT_NEAR(w, 0.5, 1e-9);
  ASSERT_TRUE(ev::bracket(t, 0.52, thr, &i, &w));  // the last stamp itself
  EXPECT_EQ(i, 5u);
  EXPECT_NEAR(w, 1.0, 1e-9);
  // Inside the gap, before the start, after the end, NaN: refused, never extrapolated.
  EXPECT_FALSE(ev::bracket(t, 0.2, thr, &i, &w));
  EXPECT_FALSE(ev::bracket(t, -0.01, thr, &i, &w));
  EXPECT_FALSE(ev::bracket(t, 0.53, thr, &i, &w));
  EXPECT_FALSE(ev::bracket(t, std::nan(""), thr, &i, &w));
  EXPECT_FALSE(ev::bracket({1.0}, 1.0, thr, &i, &w));  // one sample: nothing to interpolate
  EXPECT_FALSE(ev::isSorted({0.0, 0.2, 0.1}));
}

TEST(EvaluationAlignment, RollPitchInvertsEquationOne) {
  const Eigen::Matrix3d r = pole_quad::geometry::worldFromBody(0.2, -0.3, 0.7);
  const Eigen::Vector2d rp = ev::rollPitchOf(r);
  EXPECT_NEAR(rp[0], 0.2, 1e-12);
  EXPECT_NEAR(rp[1], -0.3, 1e-12);
}

TEST(EvaluationAlignment, RecoversLatencyTransformAndMarkerOffset) {
  syn::Config c;
  // The marker offset is observable only through tilts: +-0.4 rad here (a hover's few
  // degrees leave it to the ridge, see GivenTransformAndOffsetAreUsed).
  c.attitude_amplitude_rad = 0.4;
  const ev::FlightLog log = syn::make(c);
  ev::EvaluationParams p;
  const ev::FlightEvaluation e = ev::evaluateFlight(log, p);
  ASSERT_EQ(e.truth_source, "vicon");
  ASSERT_TRUE(e.alignment.ok) << e.alignment.message;
  EXPECT_EQ(e.alignment.rotation_method, "yaw_positions");
  EXPECT_NEAR(e.alignment.time_offset_s, c.vicon_latency_s, 0.001);  // within 1 ms
  EXPECT_LT(angleBetween(e.alignment.rotation, syn::worldFromVicon(c)), 0.2 * M_PI / 180.0);
  // Translation and marker offset share the 1 cm position noise through the attitude
  // excitation: a few mm per axis each, plus the ridge's shrinkage of the offset.
  EXPECT_LT((e.alignment.translation_m - syn::worldTranslation(c)).norm(), 0.01);
  EXPECT_LT((e.alignment.marker_offset_m - c.marker_offset_m).norm(), 0.012);
  // Residual = the injected position noise (1 cm per axis, 3 axes).
  EXPECT_NEAR(e.alignment.residual_rms_m, std::sqrt(3.0) * c.position_sigma_m, 0.002);
  // Table I: the injected noise within 10 %.
  for (int i : {ev::kX, ev::kY, ev::kZ}) EXPECT_NEAR(e.estimation.rms[i], 0.01, 0.001) << i;
  // Velocities: the injected 0.02 m/s plus the differentiated Vicon noise (~5 mm/s).
  for (int i : {ev::kVx, ev::kVy, ev::kVz}) EXPECT_NEAR(e.estimation.rms[i], 0.0206, 0.002) << i;
  for (int i : {ev::kRoll, ev::kPitch}) EXPECT_NEAR(e.estimation.rms[i], 0.01, 0.001) << i;
  // Consistent covariances: NEES near its dof, ~99.7 % inside 3 sigma.
  EXPECT_NEAR(e.consistency.horizontal_nees_mean, 6.0, 0.6);
  EXPECT_NEAR(e.consistency.altitude_nees_mean, 2.0, 0.25);
  for (int i = 0; i < 8; ++i) EXPECT_GT(e.estimation.within_3sigma[i], 0.99) << i;
  // Table II against the constant set-point: the trajectory's own RMS about it.
  EXPECT_NEAR(e.control.rms[0], 0.3 / std::sqrt(2.0), 0.01);
  EXPECT_TRUE(e.complete()) << e.problems.front();
}

TEST(EvaluationAlignment, HoverUsesTheAttitudeForTheRotation) {
  syn::Config c;
  c.motion_scale = 0.02;  // +-6 mm in x: Umeyama's rotation would be noise
  const ev::FlightEvaluation e = ev::evaluateFlight(syn::make(c), ev::EvaluationParams());
  ASSERT_TRUE(e.alignment.ok) << e.alignment.message;
  EXPECT_EQ(e.alignment.rotation_method, "yaw_attitude");
  // The attitude noise (0.01 rad per sample) averages down over 3000 samples.
  EXPECT_LT(angleBetween(e.alignment.rotation, syn::worldFromVicon(c)), 0.1 * M_PI / 180.0);
  EXPECT_NEAR(e.estimation.rms[ev::kX], 0.01, 0.0015);
}

TEST(EvaluationAlignment, FreeRotationIsStillAvailable) {
  syn::Config c;
  c.attitude_amplitude_rad = 0.4;
  ev::EvaluationParams p;
  p.alignment.level_vicon = false;
  const ev::FlightEvaluation e = ev::evaluateFlight(syn::make(c), p);
  ASSERT_TRUE(e.alignment.ok) << e.alignment.message;
  EXPECT_EQ(e.alignment.rotation_method, "umeyama");
  EXPECT_LT(angleBetween(e.alignment.rotation, syn::worldFromVicon(c)), 0.2 * M_PI / 180.0);
  c.motion_scale = 0.02;
  const ev::FlightEvaluation h = ev::evaluateFlight(syn::make(c), p);
  EXPECT_EQ(h.alignment.rotation_method, "attitude");
  EXPECT_LT(angleBetween(h.alignment.rotation, syn::worldFromVicon(c)), 0.1 * M_PI / 180.0);
}

// A constant pitch error of the filter (0.6 deg, the demo's) in a hover: a free rotation
// fitted to the attitudes tilts the truth by it and reports none; the levelled Vicon world
// (gravity fixes the tilt, only the yaw is fitted) reports it.
TEST(EvaluationAlignment, LevelViconKeepsTheFiltersMeanAttitudeError) {
  syn::Config c;
  c.motion_scale = 0.02;
  c.pitch_bias_rad = 0.6 * M_PI / 180.0;
  const ev::FlightLog log = syn::make(c);
  const ev::FlightEvaluation level = ev::evaluateFlight(log, ev::EvaluationParams());
  ASSERT_TRUE(level.alignment.ok) << level.alignment.message;
  EXPECT_NEAR(level.estimation.bias[ev::kPitch], c.pitch_bias_rad, 0.0005);
  EXPECT_LT(angleBetween(level.alignment.rotation, syn::worldFromVicon(c)), 0.05 * M_PI / 180.0);
  // 0.6 deg against 0.57 deg of noise: part of the samples leave 3 sigma.
  EXPECT_LT(level.estimation.within_3sigma[ev::kPitch], 0.99);
  ev::EvaluationParams free_p;
  free_p.alignment.level_vicon = false;
  const ev::FlightEvaluation free_e = ev::evaluateFlight(log, free_p);
  ASSERT_TRUE(free_e.alignment.ok);
  EXPECT_LT(std::abs(free_e.estimation.bias[ev::kPitch]), 0.1 * c.pitch_bias_rad);
}

// The simulator's exact truth is the default when the log has it; Vicon's noise enters the
// consistency figures only when Vicon is the truth.
TEST(EvaluationFlight, ExactTruthByDefaultAndViconNoiseInTheNees) {
  syn::Config c;
  c.ground_truth = true;
  // Estimates as precise as Vicon: its noise is half of the error.
  c.position_sigma_m = 0.0005;
  c.velocity_sigma_mps = 0.005;
  c.attitude_amplitude_rad = 0.4;
  c.marker_offset_m.setZero();
  // Vicon samples at the estimates' instants: an interpolated one would carry less noise.
  c.vicon_phase = 0.0;
  c.vicon_latency_s = 0.0;
  const ev::FlightLog log = syn::make(c);
  const ev::FlightEvaluation gt = ev::evaluateFlight(log, ev::EvaluationParams());
  EXPECT_EQ(gt.truth_source, "ground_truth");
  EXPECT_EQ(gt.truth_sigma.norm(), 0.0);
  EXPECT_NEAR(gt.consistency.horizontal_nees_mean, 6.0, 0.5);
  for (int i = 0; i < 8; ++i) EXPECT_NEAR(gt.estimation.nees[i], 1.0, 0.12) << i;

  ev::EvaluationParams p;
  p.truth = ev::TruthSource::kVicon;
  p.vicon_attitude_sigma_rad = 0.0;  // the synthetic Vicon's orientation is exact
  p.alignment.estimate_marker_offset = false;
  p.alignment.estimate_offset = false;
  const ev::FlightEvaluation vi = ev::evaluateFlight(log, p);
  ASSERT_EQ(vi.truth_source, "vicon");
  // Slope over +-5 samples at 100 Hz: 0.5 mm / sqrt(0.011 s^2) = 4.8 mm/s.
  EXPECT_NEAR(vi.truth_sigma[ev::kVx], 0.0005 / std::sqrt(0.011), 1e-5);
  EXPECT_NEAR(vi.truth_sigma[ev::kX], 0.0005, 1e-12);
  EXPECT_NEAR(vi.consistency.horizontal_nees_mean, 6.0, 0.7);
  EXPECT_NEAR(vi.estimation.nees[ev::kX], 1.0, 0.15);
  EXPECT_NEAR(vi.estimation.nees[ev::kVx], 1.0, 0.15);
  // Without it the same flight looks inconsistent: x, y, vx, vy errors twice their variance.
  p.vicon_position_sigma_m = 0.0;
  const ev::FlightEvaluation bare = ev::evaluateFlight(log, p);
  EXPECT_GT(bare.consistency.horizontal_nees_mean, 8.5);
  EXPECT_GT(bare.estimation.nees[ev::kX], 1.6);
}

TEST(EvaluationAlignment, GivenTransformAndOffsetAreUsed) {
  syn::Config c;
  const ev::FlightLog log = syn::make(c);
  ev::EvaluationParams p;
  p.alignment.estimate_transform = false;
  p.alignment.fixed_rotation = syn::worldFromVicon(c);
  p.alignment.fixed_translation_m = syn::worldTranslation(c);
  const ev::FlightEvaluation e = ev::evaluateFlight(log, p);
  ASSERT_TRUE(e.alignment.ok);
  EXPECT_EQ(e.alignment.rotation_method, "given");
  EXPECT_NEAR(e.alignment.time_offset_s, c.vicon_latency_s, 0.001);
  EXPECT_LT((e.alignment.marker_offset_m - c.marker_offset_m).norm(), 0.01);
  // A wrong fixed offset shows up as a larger velocity error than the right one.
  p.alignment.estimate_offset = false;
  p.alignment.fixed_offset_s = 0.0;
  const ev::FlightEvaluation wrong = ev::evaluateFlight(log, p);
  EXPECT_GT(wrong.estimation.rms[ev::kX], e.estimation.rms[ev::kX] * 1.05);
}

TEST(EvaluationAlignment, OffsetBeyondTheSearchRangeIsReported) {
  syn::Config c;
  c.vicon_latency_s = 0.25;  // outside the default +-100 ms
  const ev::FlightEvaluation e = ev::evaluateFlight(syn::make(c), ev::EvaluationParams());
  EXPECT_TRUE(e.alignment.offset_at_limit);
  bool named = false;
  for (const auto& s : e.problems) named |= s.find("edge of the search range") != std::string::npos;
  EXPECT_TRUE(named);
}

TEST(EvaluationFlight, ViconGapIsNamedAndSkipped) {
  syn::Config c;
  ev::FlightLog log = syn::make(c);
  const std::size_t before = log.vicon.size();
  // Drop Vicon between 10 and 10.5 s after the start.
  log.vicon.erase(std::remove_if(log.vicon.begin(), log.vicon.end(),
                                 [&](const ev::PoseSample& v) {
                                   return v.t > c.start_s + 10.0 && v.t < c.start_s + 10.5;
                                 }),
                  log.vicon.end());
  ASSERT_LT(log.vicon.size(), before - 40);
  const ev::FlightEvaluation e = ev::evaluateFlight(log, ev::EvaluationParams());
  ASSERT_EQ(e.vicon_gaps.size(), 1u);
  EXPECT_NEAR(e.vicon_gaps[0].length(), 0.51, 0.02);
  EXPECT_NEAR(e.vicon_gaps[0].start_s, 10.0 - c.vicon_latency_s, 0.02);
  bool named = false;
  for (const auto& s : e.problems) named |= s.find("Vicon: gap of 0.5") != std::string::npos;
  EXPECT_TRUE(named);
  // ~50 of the 3000 horizontal estimates fall inside the gap and are not judged.
  EXPECT_LT(e.estimation.samples[ev::kX], 3000 - 40);
  EXPECT_GT(e.estimation.samples[ev::kX], 3000 - 70);
  EXPECT_NEAR(e.estimation.rms[ev::kX], 0.01, 0.001);
}

TEST(EvaluationFlight, NoViconEvaluatesWhatItCan) {
  syn::Config c;
  ev::FlightLog log = syn::make(c);
  log.vicon.clear();
  const ev::FlightEvaluation e = ev::evaluateFlight(log, ev::EvaluationParams());
  EXPECT_TRUE(e.truth_source.empty());
  EXPECT_FALSE(e.complete());
  EXPECT_NE(e.problems.front().find("no Vicon"), std::string::npos);
  EXPECT_TRUE(std::isnan(e.estimation.rms[ev::kX]));
  // Table II from the estimates, labelled as such.
  EXPECT_EQ(e.control.source, "estimate");
  EXPECT_NEAR(e.control.rms[0], 0.3 / std::sqrt(2.0), 0.01);
  EXPECT_EQ(e.tracker.frames, 3000);
}

TEST(EvaluationFlight, MissingTopicsAndBadValuesAreNamed) {
  syn::Config c;
  ev::FlightLog log = syn::make(c);
  log.altitude.clear();
  log.tracks.clear();
  log.horizontal[100].x[0] = std::nan("");
  log.vicon[5].orientation.coeffs().setZero();
  const ev::FlightEvaluation e = ev::evaluateFlight(log, ev::EvaluationParams());
  auto has = [&](const std::string& what) {
    for (const auto& s : e.problems)
      if (s.find(what) != std::string::npos) return true;
    return false;
  };
  EXPECT_TRUE(has("no estimation/altitude"));
  EXPECT_TRUE(has("no pole/lines"));
  EXPECT_TRUE(has("estimation/horizontal: 1 messages with non-finite values ignored"));
  EXPECT_TRUE(has("Vicon: 1 messages with non-finite or zero-norm poses ignored"));
  EXPECT_TRUE(std::isnan(e.estimation.rms[ev::kZ]));
  EXPECT_TRUE(std::isfinite(e.estimation.rms[ev::kX]));
  EXPECT_TRUE(e.estimation.rms.allFinite() == false);
}

TEST(EvaluationFlight, IntervalRestrictsTheTables) {
  syn::Config c;
  ev::EvaluationParams p;
  p.interval_start_s = 5.0;
  p.interval_end_s = 15.0;
  const ev::FlightEvaluation e = ev::evaluateFlight(syn::make(c), p);
  EXPECT_NEAR(e.estimation.samples[ev::kX], 1000, 2);
  EXPECT_NEAR(e.horizontal_trace.front().t, 5.0, 0.011);
  p.interval_start_s = 20.0;
  p.interval_end_s = 10.0;  // empty: named
  const ev::FlightEvaluation bad = ev::evaluateFlight(syn::make(c), p);
  EXPECT_NE(bad.problems.front().find("empty interval"), std::string::npos);
  EXPECT_EQ(bad.estimation.samples[ev::kX], 0);
}

TEST(EvaluationReport, OneColumnPerFlightInEveryFormat) {
  syn::Config c;
  c.duration_s = 8.0;
  c.marker_offset_m.setZero();  // 8 s: the format is tested here, the offset fit above
  ev::FlightEvaluation a = ev::evaluateFlight(syn::make(c), ev::EvaluationParams());
  a.name = "first";
  ev::FlightLog no_vicon = syn::make(c);
  no_vicon.vicon.clear();
  ev::FlightEvaluation b = ev::evaluateFlight(no_vicon, ev::EvaluationParams());
  b.name = "second";
  const std::string dir = ::testing::TempDir();
  std::vector<std::string> written;
  std::string error;
  ASSERT_TRUE(ev::writeReports({a, b}, dir, &written, &error)) << error;
  ASSERT_EQ(written.size(), 5u);  // md, csv, json, two PNGs
  std::ifstream csv(dir + "/tables.csv");
  std::string header, row;
  std::getline(csv, header);
  EXPECT_EQ(header, "table,quantity,unit,first,second");
  std::getline(csv, row);
  EXPECT_EQ(row.rfind("table1,x,m,0.0", 0), 0u) << row;
  EXPECT_EQ(row.back(), ',');  // no truth for the second flight: empty cell
  cv::FileStorage fs(dir + "/metrics.json", cv::FileStorage::READ | cv::FileStorage::FORMAT_JSON);
  ASSERT_TRUE(fs.isOpened());
  const cv::FileNode f0 = fs["flights"][0];
  EXPECT_EQ(static_cast<std::string>(f0["name"]), "first");
  // 8 s of 1 cm noise: the offset's own standard deviation is ~1.6 ms.
  EXPECT_NEAR(static_cast<double>(f0["alignment"]["time_offset"]), 17.0, 5.0);
  EXPECT_NEAR(static_cast<double>(f0["table1"]["x"]), 0.01, 0.002);
  const cv::FileNode f1 = fs["flights"][1];
  EXPECT_TRUE(f1["table1"]["x"].empty());
  EXPECT_EQ(static_cast<int>(f1["complete"]), 0);
  // The alignment rows in the simulator's terms (pole pose in the Vicon world, marker in body).
  for (const ev::ReportRow& r : ev::reportRows({a})) {
    const double v = r.values[0];
    if (r.quantity == "pole_yaw_in_vicon") {
      EXPECT_NEAR(v, c.yaw_vicon_deg, 0.3);
    } else if (r.quantity == "pole_in_vicon_x") {
      EXPECT_NEAR(v, c.pole_in_vicon_m.x(), 0.01);
    } else if (r.quantity == "pole_in_vicon_y") {
      EXPECT_NEAR(v, c.pole_in_vicon_m.y(), 0.01);
    } else if (r.quantity == "marker_in_body_z") {
      EXPECT_NEAR(v, -c.marker_offset_m.z(), 0.02);
    }
  }
  const std::string md = ev::markdownReport({a, b});
  EXPECT_NE(md.find("| quantity | unit | first | second |"), std::string::npos);
  EXPECT_NE(md.find("second: no Vicon"), std::string::npos);
}
