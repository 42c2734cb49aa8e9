// sonar_calibrate: fits the sonar's scale and offset against ground truth by least
// squares (section IV-B) and prints them as YAML for config/.
//   sonar_calibrate --csv FILE          columns raw_range_m,true_height_m[,roll_rad,pitch_rad]
//   sonar_calibrate --bag FILE [--sonar-topic T] [--vicon-topic T] [--ground-z M]
// From a bag, each sonar reading is paired with the Vicon transform nearest in time
// (within 10 ms); the true range is the Vicon height above --ground-z divided by the
// tilt, and the Vicon frames are taken as z-up (vicon_bridge's convention).
#include <geometry_msgs/TransformStamped.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/Range.h>

#include "pole_quad/bag/bag_file_check.h"

#include <Eigen/Geometry>
#include <boost/program_options.hpp>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "pole_quad/estimation/sonar_calibration.h"
#include "tools/tool_options.h"

namespace po = boost::program_options;
using pole_quad::estimation::SonarCalibration;

namespace {

bool readCsv(const std::string& path, std::vector<double>* raw, std::vector<double>* truth,
             std::string* error) {
  std::ifstream in(path);
  if (!in) {
    *error = "cannot open " + path;
    return false;
  }
  std::string line;
  int row = 0;
  while (std::getline(in, line)) {
    ++row;
    if (line.empty() || line[0] == '#') continue;
    std::stringstream ss(line);
    std::vector<double> cols;
    std::string cell;
    while (std::getline(ss, cell, ',')) {
      try {
        cols.push_back(std::stod(cell));
      } catch (const std::exception&) {
        cols.clear();
        break;
      }
    }
    if (cols.empty() && row == 1) continue;  // header
    if (cols.size() != 2 && cols.size() != 4) {
      *error = path + ":" + std::to_string(row) + ": expected 2 or 4 numeric columns";
      return false;
    }
    const double tilt = cols.size() == 4 ? std::cos(cols[2]) * std::cos(cols[3]) : 1.0;
    raw->push_back(cols[0]);
    truth->push_back(cols[1] / tilt);
  }
  return true;
}

void readMessages(rosbag::Bag& bag, const std::string& sonar_topic, const std::string& vicon_topic,
                  double ground_z, std::map<double, std::pair<double, double>>* vicon,
                  std::vector<std::pair<double, double>>* sonar) {
  for (const rosbag::MessageInstance& m : rosbag::View(bag)) {
    if (m.getTopic() == vicon_topic) {
      if (auto tf = m.instantiate<geometry_msgs::TransformStamped>()) {
        const auto& q = tf->transform.rotation;
        const Eigen::Quaterniond quat(q.w, q.x, q.y, q.z);
        const double cos_tilt = (quat.normalized() * Eigen::Vector3d::UnitZ()).z();
        (*vicon)[tf->header.stamp.toSec()] = {tf->transform.translation.z - ground_z, cos_tilt};
      }
    } else if (m.getTopic() == sonar_topic) {
      if (auto r = m.instantiate<sensor_msgs::Range>())
        sonar->push_back({r->header.stamp.toSec(), r->range});
    }
  }
}

bool readBag(const std::string& path, const std::string& sonar_topic,
             const std::string& vicon_topic, double ground_z, std::vector<double>* raw,
             std::vector<double>* truth, std::string* error) {
  // rosbag trusts a corrupted file's lengths and offsets (heap overflows found by fuzzing):
  // the structural check first, as evaluate_flight and replay_flight do.
  std::string check_error;
  pole_quad::bag::BagCheckParams check;
  check.allow_compressed_chunks = true;
  if (!pole_quad::bag::checkBagFile(path, &check_error, check)) {
    *error = "cannot read bag: " + check_error;
    return false;
  }
  rosbag::Bag bag;
  std::map<double, std::pair<double, double>> vicon;  // stamp -> (height, tilt cosine)
  std::vector<std::pair<double, double>> sonar;       // stamp -> range
  try {
    bag.open(path, rosbag::bagmode::Read);
    readMessages(bag, sonar_topic, vicon_topic, ground_z, &vicon, &sonar);
  } catch (const rosbag::BagException& e) {
    *error = std::string("cannot read bag: ") + e.what();
    return false;
  } catch (const ros::Exception& e) {  // a message that does not deserialise
    *error = std::string("corrupted message in bag: ") + e.what();
    return false;
  } catch (const std::runtime_error& e) {  // rostime: a record's time out of 32-bit range
    *error = std::string("cannot read bag: ") + e.what();
    return false;
  } catch (const std::bad_alloc&) {  // a corrupted length field asking for gigabytes
    *error = "corrupted bag: a message claims more memory than there is";
    return false;
  }

  if (vicon.empty() || sonar.empty()) {
    *error = "bag has " + std::to_string(sonar.size()) + " messages on " + sonar_topic + " and " +
             std::to_string(vicon.size()) + " on " + vicon_topic + "; need both";
    return false;
  }
  for (const auto& s : sonar) {
    auto it = vicon.lower_bound(s.first);
    double best = 1e9;
    std::pair<double, double> v{};
    for (auto c : {it, it == vicon.begin() ? it : std::prev(it)}) {
      if (c != vicon.end() && std::abs(c->first - s.first) < best) {
        best = std::abs(c->first - s.first);
        v = c->second;
      }
    }
    if (best > 0.01 || v.second < 0.5) continue;
    raw->push_back(s.second);
    truth->push_back(v.first / v.second);
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  po::options_description opts("sonar_calibrate: least-squares sonar scale and offset");
  opts.add_options()("help,h", "this help")("csv", po::value<std::string>(), "CSV of samples")(
      "bag", po::value<std::string>(), "rosbag with sonar and Vicon")(
      "sonar-topic", po::value<std::string>()->default_value("/mikrokopter/sonar"), "Range topic")(
      "vicon-topic", po::value<std::string>()->default_value("/vicon/pole_quad/pole_quad"),
      "TransformStamped topic")("ground-z", po::value<double>()->default_value(0.0),
                                "Vicon z of the ground under the vehicle [m]");
  po::variables_map vm;
  if (const auto stop =
          pole_quad::tools::parseCommandLine(argc, argv, "sonar_calibrate", opts, 2, &vm))
    return *stop;
  if ((vm.count("csv") == 0) == (vm.count("bag") == 0))
    return pole_quad::tools::usageError("sonar_calibrate", "give exactly one of --csv or --bag",
                                        opts, 2);
  std::vector<double> raw, truth;
  std::string error;
  const bool read = vm.count("csv")
                        ? readCsv(vm["csv"].as<std::string>(), &raw, &truth, &error)
                        : readBag(vm["bag"].as<std::string>(), vm["sonar-topic"].as<std::string>(),
                                  vm["vicon-topic"].as<std::string>(), vm["ground-z"].as<double>(),
                                  &raw, &truth, &error);
  if (!read) {
    std::cerr << "sonar_calibrate: " << error << "\n";
    return 1;
  }
  const SonarCalibration c = pole_quad::estimation::fitSonarCalibration(raw, truth);
  if (!c.ok) {
    std::cerr << "sonar_calibrate: " << c.error << " (" << raw.size() << " samples)\n";
    return 1;
  }
  std::cout << "# sonar calibration from " << c.used << " samples (" << c.rejected
            << " rejected), residual RMS " << c.rms_m << " m\n"
            << "sonar_scale: " << c.scale << "\nsonar_offset_m: " << c.offset_m << "\n";
  return 0;
}
