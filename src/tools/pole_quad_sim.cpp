// pole_quad_sim: the offline simulator (no ROS master). Runs a named scenario of the
// paper on the ROS-free core and writes DIR/metrics.json and figures.
//   pole_quad_sim --scenario fig6 --seed 1 --runs 50 --out DIR
#include <boost/filesystem.hpp>
#include <boost/program_options.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <opencv2/core.hpp>
#include <string>

#include "pole_quad/sim/closed_loop_sim.h"
#include "pole_quad/sim/fig6_scenario.h"
#include "pole_quad/sim/time_series_plot.h"
#include "tools/tool_options.h"

namespace po = boost::program_options;
using namespace pole_quad;

namespace {

bool makeDirs(const std::string& dir) {
  boost::system::error_code ec;
  boost::filesystem::create_directories(dir, ec);
  return boost::filesystem::is_directory(dir, ec);
}

// Paper's units for the figures and tables: metres, m/s and degrees.
double displayScale(int state) { return state >= 4 ? 180.0 / M_PI : 1.0; }

void writeFig6Figure(const std::string& path, const sim::Fig6Trace& tr) {
  static const char* titles[6] = {"x [m]",    "y [m]",      "vx [m/s]",
                                  "vy [m/s]", "roll [deg]", "pitch [deg]"};
  std::vector<sim::PlotPanel> panels;
  for (int i = 0; i < 6; ++i) {
    const double k = displayScale(i);
    sim::PlotPanel p;
    p.title = std::string("Simulated ") + titles[i] + " estimate with 3-sigma bound";
    p.x_label = "time [s]";
    sim::PlotBand band{"3 sigma", tr.t, {}, {}};
    sim::PlotSeries est{"estimate", tr.t, {}, cv::Scalar(200, 60, 0), 1};
    sim::PlotSeries truth{"truth", tr.t, {}, cv::Scalar(0, 0, 0), 1};
    for (size_t j = 0; j < tr.t.size(); ++j) {
      est.y.push_back(k * tr.estimate[j][i]);
      truth.y.push_back(k * tr.truth[j][i]);
      band.low.push_back(k * (tr.estimate[j][i] - 3 * tr.sigma[j][i]));
      band.high.push_back(k * (tr.estimate[j][i] + 3 * tr.sigma[j][i]));
    }
    p.bands.push_back(band);
    p.series.push_back(est);
    p.series.push_back(truth);
    panels.push_back(p);
  }
  if (!sim::writePlot(path, "Fig. 6 reproduced: horizontal EKF on perturbed pole lines (run 0)",
                      panels, 2)) {
    std::cerr << "warning: could not write " << path << "\n";
  }
}

int runFig6Scenario(const po::variables_map& vm, const std::string& out) {
  sim::Fig6Config config;
  config.duration_s = vm["duration"].as<double>();
  config.rate_hz = vm["rate"].as<double>();
  config.fuse_imu_attitude = vm.count("imu-attitude") > 0;
  const int runs = vm["runs"].as<int>();
  const auto seed = static_cast<std::uint32_t>(vm["seed"].as<int>());
  if (!(config.rate_hz > 0 && config.rate_hz <= 1000) || !(config.duration_s > 0) || runs < 1) {
    std::cerr << "fig6: need --rate in (0, 1000], --duration > 0, --runs >= 1\n";
    return 2;
  }
  sim::Fig6Trace trace;
  const sim::Fig6Summary s = sim::runFig6(config, runs, seed, &trace);

  cv::FileStorage fs(out + "/metrics.json", cv::FileStorage::WRITE | cv::FileStorage::FORMAT_JSON);
  if (!fs.isOpened()) {
    std::cerr << "fig6: cannot write " << out << "/metrics.json\n";
    return 1;
  }
  fs << "scenario"
     << "fig6"
     << "seed" << static_cast<int>(seed) << "runs" << runs << "rate_hz" << config.rate_hz
     << "duration_s" << config.duration_s << "alpha_sigma_rad" << config.alpha_sigma_rad
     << "beta_sigma_px" << config.beta_sigma_px << "fuse_imu_attitude"
     << static_cast<int>(config.fuse_imu_attitude);
  fs << "states"
     << "{";
  for (int i = 0; i < 6; ++i) {
    fs << sim::horizontalStateNames()[i] << "{"
       << "rms" << s.rms[i] << "within_3sigma" << s.within_3sigma[i] << "}";
  }
  fs << "}";
  fs << "nees"
     << "{"
     << "mean" << s.mean_nees << "band_95_low" << s.nees_band_low << "band_95_high"
     << s.nees_band_high << "dof" << 6 << "steps_in_band" << s.steps_nees_in_band << "}";
  fs << "line_outcomes" << s.line_outcomes.summary();
  fs.release();

  std::ofstream csv(out + "/fig6_run0.csv");
  csv << "t,x,y,vx,vy,roll,pitch,x_true,y_true,vx_true,vy_true,roll_true,pitch_true,"
         "x_sigma,y_sigma,vx_sigma,vy_sigma,roll_sigma,pitch_sigma\n";
  for (size_t j = 0; j < trace.t.size(); ++j) {
    csv << trace.t[j];
    for (const auto* v : {&trace.estimate[j], &trace.truth[j], &trace.sigma[j]}) {
      for (int i = 0; i < 6; ++i) csv << ',' << (*v)[i];
    }
    csv << '\n';
  }
  writeFig6Figure(out + "/fig6.png", trace);

  std::printf(
      "Fig. 6: horizontal EKF, %d runs x %.0f s at %.0f Hz, sigma_alpha %.1f deg, "
      "sigma_beta %.1f px, %s\n",
      runs, config.duration_s, config.rate_hz, config.alpha_sigma_rad * 180 / M_PI,
      config.beta_sigma_px,
      config.fuse_imu_attitude ? "lines + IMU attitude" : "vision only (IMU-driven predict)");
  std::printf("%-10s %12s %10s %14s\n", "state", "RMS", "unit", "within 3 sigma");
  static const char* units[6] = {"m", "m", "m/s", "m/s", "deg", "deg"};
  for (int i = 0; i < 6; ++i) {
    std::printf("%-10s %12.4f %10s %13.1f%%\n", sim::horizontalStateNames()[i],
                s.rms[i] * displayScale(i), units[i], 100 * s.within_3sigma[i]);
  }
  std::printf(
      "mean NEES %.2f (95%% band of the %d-run average: %.2f .. %.2f; %.1f%% of steps in band)\n",
      s.mean_nees, runs, s.nees_band_low, s.nees_band_high, 100 * s.steps_nees_in_band);
  std::printf("line updates: %s\n", s.line_outcomes.summary().c_str());
  std::printf("wrote %s/metrics.json, %s/fig6.png, %s/fig6_run0.csv\n", out.c_str(), out.c_str(),
              out.c_str());
  return 0;
}

// ------------------------------------------------------------------ closed-loop scenarios

const char* kTableUnits[8] = {"m", "m", "m", "m/s", "m/s", "m/s", "deg", "deg"};
double tableScale(int i) { return i >= 6 ? 180.0 / M_PI : 1.0; }

sim::ClosedLoopConfig closedLoopConfig(const po::variables_map& vm) {
  sim::ClosedLoopConfig c;
  c.duration_s = vm["duration"].as<double>();
  c.camera_rate_hz = vm["rate"].as<double>();
  if (vm["lines"].as<std::string>() == "perturbed") c.vision = sim::VisionMode::kPerturbedLines;
  c.camera.distortion.k1 = vm["lens-k1"].as<double>();
  c.tracker_ignores_distortion = vm.count("no-lens-calibration") > 0;
  c.render_search_band = vm.count("full-frames") == 0;
  c.metrics_end_s = c.duration_s;
  return c;
}

void writeTraceFigure(const std::string& path, const std::string& title,
                      const std::vector<sim::ClosedLoopSample>& trace, bool velocity_setpoints) {
  static const char* titles[8] = {"x [m]",    "y [m]",    "z [m] (down)", "vx [m/s]",
                                  "vy [m/s]", "vz [m/s]", "roll [deg]",   "pitch [deg]"};
  std::vector<sim::PlotPanel> panels;
  for (int i = 0; i < 8; ++i) {
    const double k = tableScale(i);
    sim::PlotPanel p;
    p.title = titles[i];
    p.x_label = "time [s]";
    sim::PlotBand band{"3 sigma", {}, {}, {}};
    sim::PlotSeries est{"estimate", {}, {}, cv::Scalar(200, 60, 0), 1};
    sim::PlotSeries truth{"truth", {}, {}, cv::Scalar(0, 0, 0), 1};
    sim::PlotSeries sp{"set-point", {}, {}, cv::Scalar(0, 0, 220), 1};
    for (const auto& s : trace) {
      band.t.push_back(s.t);
      band.low.push_back(k * (s.estimate[i] - 3 * s.sigma[i]));
      band.high.push_back(k * (s.estimate[i] + 3 * s.sigma[i]));
      est.t.push_back(s.t);
      est.y.push_back(k * s.estimate[i]);
      truth.t.push_back(s.t);
      truth.y.push_back(k * s.truth[i]);
      if (i < 3) {
        sp.t.push_back(s.t);
        sp.y.push_back(s.setpoint[i]);
      } else if (velocity_setpoints && i < 5) {
        sp.t.push_back(s.t);
        sp.y.push_back(s.velocity_setpoint[i - 3]);
      }
    }
    p.bands.push_back(band);
    p.series.push_back(est);
    p.series.push_back(truth);
    if (!sp.t.empty()) p.series.push_back(sp);
    panels.push_back(p);
  }
  if (!sim::writePlot(path, title, panels, 2))
    std::cerr << "warning: could not write " << path << "\n";
}

void writeTables(cv::FileStorage& fs, const sim::ClosedLoopResult& r) {
  fs << "estimation_rms"
     << "{";
  for (int i = 0; i < 8; ++i) fs << sim::tableStateNames()[i] << r.estimation_rms[i];
  fs << "}"
     << "within_3sigma"
     << "{";
  for (int i = 0; i < 8; ++i) fs << sim::tableStateNames()[i] << r.within_3sigma[i];
  fs << "}"
     << "control_rms"
     << "{";
  for (int i = 0; i < 6; ++i) fs << sim::tableStateNames()[i] << r.control_rms[i];
  fs << "}";
  fs << "min_distance_to_pole_m" << r.min_distance_to_pole_m << "frames"
     << static_cast<int>(r.frames) << "frames_lost" << static_cast<int>(r.frames_lost)
     << "ekf_initialisations" << static_cast<int>(r.ekf_reinitialisations) << "hold_level_cycles"
     << static_cast<int>(r.hold_level_cycles) << "handed_back_cycles"
     << static_cast<int>(r.handed_back_cycles) << "line_outcomes" << r.line_outcomes.summary()
     << "sonar_outcomes" << r.sonar_outcomes.summary();
}

void printTables(const std::vector<std::string>& columns,
                 const std::vector<sim::ClosedLoopResult>& results) {
  std::printf("\nTable I: RMS error of the estimators against truth\n%-10s", "state");
  for (const auto& c : columns) std::printf(" %10s", c.c_str());
  std::printf("  unit\n");
  for (int i = 0; i < 8; ++i) {
    std::printf("%-10s", sim::tableStateNames()[i]);
    for (const auto& r : results) std::printf(" %10.4f", r.estimation_rms[i] * tableScale(i));
    std::printf("  %s\n", kTableUnits[i]);
  }
  std::printf("%-10s", "in 3 sigma");
  for (const auto& r : results) std::printf(" %9.1f%%", 100.0 * r.within_3sigma.minCoeff());
  std::printf("  (worst state)\n");
  std::printf("\nTable II: RMS error of the control against the set-point\n%-10s", "state");
  for (const auto& c : columns) std::printf(" %10s", c.c_str());
  std::printf("  unit\n");
  for (int i = 0; i < 6; ++i) {
    std::printf("%-10s", sim::tableStateNames()[i]);
    for (const auto& r : results) std::printf(" %10.4f", r.control_rms[i]);
    std::printf("  %s\n", kTableUnits[i]);
  }
  std::printf("%-10s", "lost");
  for (const auto& r : results) std::printf(" %10d", static_cast<int>(r.frames_lost));
  std::printf("  frames\n");
}

int runStepScenario(const po::variables_map& vm, const std::string& out) {
  sim::ClosedLoopConfig c = closedLoopConfig(vm);
  if (vm["duration"].defaulted()) c.duration_s = c.metrics_end_s = 30.0;
  const double x0 = -1.5, x1 = -1.0;
  c.start_position_m = Eigen::Vector3d(x0, 0.0, -0.6);
  c.setpoints = {{0.0, {x0, 0.0, 0.6}}, {1.0, {x1, 0.0, 0.6}}};
  c.metrics_start_s = 6.0;
  const sim::ClosedLoopResult r =
      sim::runClosedLoop(c, static_cast<std::uint32_t>(vm["seed"].as<int>()));
  const double rise = sim::riseTime(r.trace, 1.0, x0, x1);
  const double std_x = sim::truthStd(r.trace, 0, 5.0, 30.0);
  cv::FileStorage fs(out + "/metrics.json", cv::FileStorage::WRITE | cv::FileStorage::FORMAT_JSON);
  fs << "scenario"
     << "step"
     << "seed" << vm["seed"].as<int>() << "rate_hz" << c.camera_rate_hz << "step_from_m" << x0
     << "step_to_m" << x1 << "step_time_s" << 1.0 << "rise_time_s" << rise << "x_std_5_30_m"
     << std_x;
  writeTables(fs, r);
  fs.release();
  writeTraceFigure(out + "/step.png",
                   "Fig. 10 reproduced: x step response, PI position / P velocity", r.trace, true);
  std::printf(
      "Fig. 10 step %.1f -> %.1f m at t = 1 s (%s lines, %.0f Hz): rise time (10-90%%) %.2f s, "
      "x std in 5-30 s %.4f m (paper: about 5 s, 0.031 m)\n",
      x0, x1, c.vision == sim::VisionMode::kRendered ? "rendered" : "perturbed", c.camera_rate_hz,
      rise, std_x);
  std::printf("wrote %s/metrics.json, %s/step.png\n", out.c_str(), out.c_str());
  return 0;
}

sim::ClosedLoopConfig hoverConfig(const po::variables_map& vm) {
  sim::ClosedLoopConfig c = closedLoopConfig(vm);
  if (vm["duration"].defaulted()) c.duration_s = c.metrics_end_s = 70.0;
  c.metrics_start_s = std::min(10.0, 0.5 * c.duration_s);
  c.start_position_m = Eigen::Vector3d(-1.2, 0.0, -0.6);
  const double y = vm["hover-y"].as<double>();
  c.start_position_m.y() = y;
  c.setpoints = {{0.0, {-1.2, y, 0.6}}};
  if (vm.count("blackout")) {
    c.blackout_start_s = vm["blackout"].as<double>();
    c.blackout_end_s = c.blackout_start_s + 1.0;
  }
  return c;
}

int runHoverScenario(const po::variables_map& vm, const std::string& out) {
  const sim::ClosedLoopConfig c = hoverConfig(vm);
  const sim::ClosedLoopResult r =
      sim::runClosedLoop(c, static_cast<std::uint32_t>(vm["seed"].as<int>()));
  cv::FileStorage fs(out + "/metrics.json", cv::FileStorage::WRITE | cv::FileStorage::FORMAT_JSON);
  fs << "scenario"
     << "hover"
     << "seed" << vm["seed"].as<int>() << "rate_hz" << c.camera_rate_hz << "interval_s"
     << "[:" << c.metrics_start_s << c.metrics_end_s << "]";
  writeTables(fs, r);
  fs.release();
  writeTraceFigure(out + "/hover.png",
                   "Fig. 12 reproduced: hover at (-1.2, 0, 0.6) m with vision in the loop", r.trace,
                   true);
  printTables({std::to_string(static_cast<int>(c.camera_rate_hz)) + " Hz"}, {r});
  std::printf(
      "closest approach to the pole axis %.3f m; EKF initialisations %d; line updates: %s\n",
      r.min_distance_to_pole_m, static_cast<int>(r.ekf_reinitialisations),
      r.line_outcomes.summary().c_str());
  std::printf(
      "frames drawn in the tracker's search band: %llu of %llu (%llu completed for a "
      "recovery)\n",
      (unsigned long long)r.frames_rendered_band, (unsigned long long)r.frames,
      (unsigned long long)r.frames_completed_for_recovery);
  std::printf("wrote %s/metrics.json, %s/hover.png\n", out.c_str(), out.c_str());
  return 0;
}

int runRatesScenario(const po::variables_map& vm, const std::string& out) {
  const std::vector<double> rates = {30.0, 60.0, 100.0, 200.0};
  // Each column is the mean RMS over --runs seeds (default 3): one flight's noise is
  // about as large as the difference between 60 and 100 Hz.
  const int runs = vm["runs"].defaulted() ? 3 : std::max(1, vm["runs"].as<int>());
  const int seed0 = vm["seed"].as<int>();
  std::vector<sim::ClosedLoopResult> results;
  std::vector<std::string> columns;
  cv::FileStorage fs(out + "/metrics.json", cv::FileStorage::WRITE | cv::FileStorage::FORMAT_JSON);
  fs << "scenario"
     << "rates"
     << "seed" << seed0 << "runs" << runs << "columns"
     << "{";
  for (double rate : rates) {
    sim::ClosedLoopConfig c = hoverConfig(vm);
    c.camera_rate_hz = rate;
    // The processing delay is two frames at every rate, as the paper's budget (Fig. 9).
    c.processing_delay_s = 2.0 / rate;
    sim::ClosedLoopResult mean;
    for (int r = 0; r < runs; ++r) {
      sim::ClosedLoopResult one = sim::runClosedLoop(c, static_cast<std::uint32_t>(seed0 + r));
      if (r == 0) {
        writeTraceFigure(out + "/hover_" + std::to_string(static_cast<int>(rate)) + "hz.png",
                         "Hover at " + std::to_string(static_cast<int>(rate)) +
                             " Hz camera rate, fixed gains (seed " + std::to_string(seed0) + ")",
                         one.trace, true);
        mean = one;
        mean.trace.clear();
        mean.estimation_rms /= runs;
        mean.within_3sigma /= runs;
        mean.control_rms /= runs;
      } else {
        mean.estimation_rms += one.estimation_rms / runs;
        mean.within_3sigma += one.within_3sigma / runs;
        mean.control_rms += one.control_rms / runs;
        mean.frames_lost += one.frames_lost;
        mean.min_distance_to_pole_m =
            std::min(mean.min_distance_to_pole_m, one.min_distance_to_pole_m);
      }
    }
    results.push_back(mean);
    columns.push_back(std::to_string(static_cast<int>(rate)) + " Hz");
    fs << ("hz_" + std::to_string(static_cast<int>(rate))) << "{";
    writeTables(fs, results.back());
    fs << "}";
  }
  fs << "}";
  fs.release();
  std::printf("hover at (-1.2, 0, 0.6) m, fixed gains, mean of %d seeds from %d\n", runs, seed0);
  printTables(columns, results);
  std::printf("wrote %s/metrics.json and hover_<rate>hz.png\n", out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  po::options_description opts("pole_quad_sim: offline simulator (no ROS master)");
  opts.add_options()  // clang-format off
      ("help,h", "this help")
      ("scenario", po::value<std::string>()->default_value("fig6"), "fig6 | step | hover | rates")
      ("seed", po::value<int>()->default_value(1), "random seed (of the first run)")
      ("runs", po::value<int>()->default_value(1), "Monte-Carlo runs (fig6; rates: seeds per column, default 3)")
      ("duration", po::value<double>()->default_value(10.0),
       "simulated time [s] (defaults: fig6 10, step 30, hover and rates 70)")
      ("rate", po::value<double>()->default_value(100.0), "camera / filter rate [Hz]")
      ("imu-attitude", "fig6: also fuse the IMU attitude (eq. 19-20)")
      ("lines", po::value<std::string>()->default_value("rendered"),
       "closed loop: rendered (renderer + tracker) | perturbed (true lines + noise)")
      ("blackout", po::value<double>(), "hover: blank the camera for 1 s from this time [s]")
      ("hover-y", po::value<double>()->default_value(0.0),
       "hover: beside the pole by this much [m] (0.4: the pole 18 deg off the image centre)")
      ("lens-k1", po::value<double>()->default_value(0.0),
       "rendered: a wide lens of this radial k1 (e.g. -0.3), its calibration given to the tracker")
      ("no-lens-calibration", "with --lens-k1: the tracker is not told the lens (a flight without D)")
      ("full-frames", "rendered: draw every frame whole, not only the tracker's search band (same results, slower)")
      ("out", po::value<std::string>()->default_value("pole_quad_sim_out"), "output folder");
  // clang-format on
  po::variables_map vm;
  if (const auto stop = tools::parseCommandLine(argc, argv, "pole_quad_sim", opts, 2, &vm))
    return *stop;
  const std::string out = vm["out"].as<std::string>();
  if (!makeDirs(out)) {
    std::cerr << "pole_quad_sim: cannot create output folder " << out << "\n";
    return 1;
  }
  const std::string scenario = vm["scenario"].as<std::string>();
  if (scenario == "fig6") return runFig6Scenario(vm, out);
  if (scenario == "step") return runStepScenario(vm, out);
  if (scenario == "hover") return runHoverScenario(vm, out);
  if (scenario == "rates") return runRatesScenario(vm, out);
  std::cerr << "pole_quad_sim: unknown scenario '" << scenario
            << "' (known: fig6 step hover rates)\n";
  return 2;
}
