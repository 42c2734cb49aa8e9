// pole_quad_sim: the offline simulator (no ROS master). Runs a named scenario of the
// paper on the ROS-free core and writes DIR/metrics.json and figures.
//   pole_quad_sim --scenario fig6 --seed 1 --runs 50 --out DIR
#include <sys/stat.h>
#include <boost/program_options.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <opencv2/core.hpp>
#include <string>

#include "pole_quad/sim/fig6_scenario.h"
#include "pole_quad/sim/time_series_plot.h"

namespace po = boost::program_options;
using namespace pole_quad;

namespace {

bool makeDirs(const std::string& dir) {
  std::string partial;
  for (size_t i = 0; i <= dir.size(); ++i) {
    if (i == dir.size() || dir[i] == '/') {
      if (!partial.empty()) mkdir(partial.c_str(), 0755);
    }
    if (i < dir.size()) partial += dir[i];
  }
  struct stat st;
  return stat(dir.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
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

}  // namespace

int main(int argc, char** argv) {
  po::options_description opts("pole_quad_sim: offline simulator (no ROS master)");
  opts.add_options()("help,h", "this help")(
      "scenario", po::value<std::string>()->default_value("fig6"), "fig6")(
      "seed", po::value<int>()->default_value(1), "random seed of the first run")(
      "runs", po::value<int>()->default_value(1), "Monte-Carlo runs")(
      "duration", po::value<double>()->default_value(10.0), "simulated time per run [s]")(
      "rate", po::value<double>()->default_value(100.0), "camera / filter rate [Hz]")(
      "imu-attitude", "fig6: also fuse the IMU attitude (eq. 19-20)")(
      "out", po::value<std::string>()->default_value("pole_quad_sim_out"), "output folder");
  po::variables_map vm;
  try {
    po::store(po::parse_command_line(argc, argv, opts), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    std::cerr << "pole_quad_sim: " << e.what() << "\n" << opts;
    return 2;
  }
  if (vm.count("help")) {
    std::cout << opts;
    return 0;
  }
  const std::string out = vm["out"].as<std::string>();
  if (!makeDirs(out)) {
    std::cerr << "pole_quad_sim: cannot create output folder " << out << "\n";
    return 1;
  }
  const std::string scenario = vm["scenario"].as<std::string>();
  if (scenario == "fig6") return runFig6Scenario(vm, out);
  std::cerr << "pole_quad_sim: unknown scenario '" << scenario << "' (known: fig6)\n";
  return 2;
}
