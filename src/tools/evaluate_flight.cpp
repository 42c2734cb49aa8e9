// evaluate_flight: the paper's Tables I and II, filter consistency and Fig. 12-style plots
// for recorded flights (DESIGN.md "Replay against Vicon"), one column per bag.
//   evaluate_flight BAG... --out DIR [--interval T0 T1] [--vicon-topic T]
//                   [--vicon-to-pole x,y,z,yaw_deg] [--marker-in-body x,y,z]
//                   [--latency-ms L] [--max-offset-ms M] [--truth auto|vicon|ground_truth]
//                   [--free-rotation]
// --truth auto (default): the simulator's exact truth (sim/ground_truth) when the bag has it,
// else Vicon. Vicon's world is taken as levelled (z up): only its yaw and translation are
// fitted, unless --free-rotation (a full 3-D rotation, which absorbs the filter's mean
// tilt error: for comparison only).
// The Vicon stamp offset, the Vicon world -> pole transform and the body-to-marker offset are
// estimated from each flight unless given. --vicon-to-pole: the pole frame (REP-103, z up)
// in the Vicon world, p_vicon = Rz(yaw) p_pole + (x, y, z) (as sil_simulator's
// vicon/pole_in_vicon_m and pole_yaw_in_vicon_deg). --interval: seconds from the first
// message of each bag. Writes DIR/report.md, tables.csv, metrics.json, fig12_<k>_<bag>.png
// and prints the report.
// Exit codes: 0 every bag fully evaluated; 2 evaluated with problems (missing topic or
// Vicon, gaps, refused messages: listed under "Problems"); 1 bad usage, no bag readable, or
// the outputs could not be written.
#include <Eigen/Geometry>
#include <boost/filesystem.hpp>
#include <boost/program_options.hpp>
#include <cmath>
#include <iostream>
#include <sstream>

#include "pole_quad/evaluation/flight_evaluation.h"
#include "pole_quad/evaluation/report_writer.h"
#include "pole_quad/geometry/frame_conventions.h"
#include "ros_adapters/flight_bag.h"
#include "tools/tool_options.h"

namespace po = boost::program_options;
namespace ev = pole_quad::evaluation;
namespace tools = pole_quad::tools;

namespace {

bool parseList(const std::string& s, std::size_t n, std::vector<double>* out) {
  std::stringstream ss(s);
  std::string cell;
  out->clear();
  while (std::getline(ss, cell, ',')) {
    try {
      std::size_t used = 0;
      out->push_back(std::stod(cell, &used));
      if (used != cell.size() || !std::isfinite(out->back())) return false;
    } catch (const std::exception&) {
      return false;
    }
  }
  return out->size() == n;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> bags;
  std::vector<double> interval;
  std::string out, vicon_topic, vicon_to_pole, marker, truth = "auto";
  double latency_ms = std::nan(""), max_offset_ms = 100.0;
  po::options_description opts("evaluate_flight BAG... --out DIR [options]");
  opts.add_options()("help,h", "this help")("out", po::value(&out), "output directory")(
      "interval", po::value(&interval)->multitoken(),
      "T0 T1: seconds from the first message (default: the whole bag)")(
      "vicon-topic", po::value(&vicon_topic),
      "Vicon TransformStamped topic (default: the first under /vicon/)")(
      "vicon-to-pole", po::value(&vicon_to_pole),
      "x,y,z,yaw_deg: the pole frame in the Vicon world (default: estimated)")(
      "marker-in-body", po::value(&marker),
      "x,y,z: the Vicon marker's origin in the body frame FLU [m] (default: estimated)")(
      "latency-ms", po::value(&latency_ms),
      "Vicon stamp minus estimate stamp [ms] (default: estimated)")(
      "max-offset-ms", po::value(&max_offset_ms), "search range of the offset [ms] (100)")(
      "truth", po::value(&truth),
      "auto (sim/ground_truth when recorded, else Vicon) | vicon | ground_truth")(
      "free-rotation", "fit a full 3-D Vicon rotation instead of yaw only (comparison)")(
      "bag", po::value(&bags), "bag files");
  po::positional_options_description pos;
  pos.add("bag", -1);
  po::variables_map vm;
  if (const auto stop = tools::parseCommandLine(argc, argv, "evaluate_flight", opts, 1, &vm, &pos))
    return *stop;
  if (bags.empty() || out.empty())
    return tools::usageError("evaluate_flight", "give at least one BAG and --out DIR", opts, 1);
  ev::EvaluationParams params;
  if (!interval.empty()) {
    if (interval.size() != 2 || !(interval[1] > interval[0]) || interval[0] < 0.0) {
      std::cerr << "evaluate_flight: --interval wants T0 T1 with 0 <= T0 < T1\n";
      return 1;
    }
    params.interval_start_s = interval[0];
    params.interval_end_s = interval[1];
  }
  if (truth == "vicon") {
    params.truth = ev::TruthSource::kVicon;
  } else if (truth == "ground_truth") {
    params.truth = ev::TruthSource::kGroundTruth;
  } else if (truth != "auto") {
    std::cerr << "evaluate_flight: --truth must be auto, vicon or ground_truth\n";
    return 1;
  }
  if (!(max_offset_ms > 0.0) || max_offset_ms > 2000.0) {
    std::cerr << "evaluate_flight: --max-offset-ms must be in (0, 2000]\n";
    return 1;
  }
  params.alignment.max_offset_s = max_offset_ms / 1000.0;
  params.alignment.level_vicon = vm.count("free-rotation") == 0;
  if (vm.count("latency-ms")) {
    if (!std::isfinite(latency_ms)) {
      std::cerr << "evaluate_flight: --latency-ms must be a number\n";
      return 1;
    }
    params.alignment.estimate_offset = false;
    params.alignment.fixed_offset_s = latency_ms / 1000.0;
  }
  std::vector<double> v;
  if (!vicon_to_pole.empty()) {
    if (!parseList(vicon_to_pole, 4, &v)) {
      std::cerr << "evaluate_flight: --vicon-to-pole wants x,y,z,yaw_deg\n";
      return 1;
    }
    const Eigen::Matrix3d s = pole_quad::geometry::paperToRep();  // W = S pole
    const Eigen::Matrix3d rz =
        Eigen::AngleAxisd(v[3] * M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    params.alignment.estimate_transform = false;
    params.alignment.fixed_rotation = s * rz.transpose();
    params.alignment.fixed_translation_m =
        -params.alignment.fixed_rotation * Eigen::Vector3d(v[0], v[1], v[2]);
  }
  if (!marker.empty()) {
    if (!parseList(marker, 3, &v)) {
      std::cerr << "evaluate_flight: --marker-in-body wants x,y,z\n";
      return 1;
    }
    params.alignment.estimate_marker_offset = false;
    params.alignment.fixed_marker_offset_m = -Eigen::Vector3d(v[0], v[1], v[2]);
  }
  boost::system::error_code ec;
  boost::filesystem::create_directories(out, ec);
  if (!boost::filesystem::is_directory(out)) {
    std::cerr << "evaluate_flight: cannot create output directory " << out << "\n";
    return 1;
  }

  pole_quad::tools::FlightBagTopics topics;
  topics.vicon = vicon_topic;
  std::vector<ev::FlightEvaluation> results;
  bool problems = false;
  for (const std::string& path : bags) {
    ev::FlightLog log;
    std::string error;
    if (!pole_quad::tools::readFlightBag(path, topics, &log, &error)) {
      std::cerr << "evaluate_flight: " << error << "\n";
      problems = true;
      continue;
    }
    results.push_back(ev::evaluateFlight(log, params));
    problems |= !results.back().complete();
  }
  if (results.empty()) {
    std::cerr << "evaluate_flight: no bag could be read\n";
    return 1;
  }
  std::vector<std::string> written;
  std::string error;
  if (!ev::writeReports(results, out, &written, &error)) {
    std::cerr << "evaluate_flight: " << error << "\n";
    return 1;
  }
  std::cout << ev::markdownReport(results) << "\nwrote:";
  for (const auto& w : written) std::cout << " " << w;
  std::cout << "\n";
  return problems ? 2 : 0;
}
