#include "pole_quad/geometry/vehicle_frames.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace pole_quad {
namespace geometry {
namespace {

constexpr double kMaxTranslationM = 5.0;

bool readTriple(const YAML::Node& n, const std::string& where, Eigen::Vector3d* out,
                std::vector<std::string>* errors) {
  if (!n.IsDefined() || n.IsNull()) return true;  // absent: zero
  if (!n.IsSequence() || n.size() != 3) {
    errors->push_back(where + " must be a list of three numbers");
    return false;
  }
  for (int i = 0; i < 3; ++i) {
    try {
      (*out)(i) = n[i].as<double>();
    } catch (const YAML::Exception&) {
      errors->push_back(where + "[" + std::to_string(i) + "] is not a number");
      return false;
    }
    if (!std::isfinite((*out)(i))) {
      errors->push_back(where + "[" + std::to_string(i) + "] is not finite");
      return false;
    }
  }
  return true;
}

std::string readName(const YAML::Node& n, const std::string& key) {
  const YAML::Node v = n[key];
  if (!v.IsDefined() || !v.IsScalar()) return "";
  return v.Scalar();
}

}  // namespace

Eigen::Quaterniond MountedFrame::rotation() const {
  const Eigen::Vector3d r = rpy_deg * (M_PI / 180.0);
  return Eigen::Quaterniond(Eigen::AngleAxisd(r.z(), Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(r.y(), Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(r.x(), Eigen::Vector3d::UnitX()));
}

VehicleFramesResult parseVehicleFrames(const std::string& yaml_text) {
  VehicleFramesResult result;
  YAML::Node doc;
  try {
    doc = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    result.errors.push_back(std::string("not YAML: ") + e.what());
    return result;
  }
  const YAML::Node list = doc["frames"];
  if (!list.IsDefined() || !list.IsSequence() || list.size() == 0) {
    result.errors.push_back("no `frames:` list");
    return result;
  }
  std::set<std::string> names;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node n = list[i];
    const std::string where = "frames[" + std::to_string(i) + "]";
    if (!n.IsMap()) {
      result.errors.push_back(where + " is not a map");
      continue;
    }
    MountedFrame f;
    f.name = readName(n, "name");
    f.parent = readName(n, "parent");
    const std::string label = where + (f.name.empty() ? "" : " (" + f.name + ")");
    bool ok = true;
    if (f.name.empty()) {
      result.errors.push_back(where + ": name is missing or empty");
      ok = false;
    }
    if (f.parent.empty()) {
      result.errors.push_back(label + ": parent is missing or empty");
      ok = false;
    }
    if (!f.name.empty() && f.name == f.parent) {
      result.errors.push_back(label + ": a frame cannot be its own parent");
      ok = false;
    }
    if (!f.name.empty() && !names.insert(f.name).second) {
      result.errors.push_back(label + ": defined twice");
      ok = false;
    }
    ok = readTriple(n["xyz"], label + ".xyz", &f.translation_m, &result.errors) && ok;
    ok = readTriple(n["rpy_deg"], label + ".rpy_deg", &f.rpy_deg, &result.errors) && ok;
    if (f.translation_m.norm() > kMaxTranslationM) {
      std::ostringstream s;
      s << label << ".xyz is " << f.translation_m.norm() << " m from its parent (over "
        << kMaxTranslationM << " m: metres, not millimetres?)";
      result.errors.push_back(s.str());
      ok = false;
    }
    if (ok) result.frames.push_back(f);
  }
  // Cycles: follow each frame's parents; more steps than frames means a loop.
  std::map<std::string, std::string> parent_of;
  for (const MountedFrame& f : result.frames) parent_of[f.name] = f.parent;
  for (const MountedFrame& f : result.frames) {
    std::string at = f.name;
    std::size_t steps = 0;
    while (parent_of.count(at) && steps <= parent_of.size()) {
      at = parent_of[at];
      ++steps;
    }
    if (steps > parent_of.size()) {
      result.errors.push_back(f.name + ": its parents form a cycle");
      break;
    }
  }
  if (!result.ok()) result.frames.clear();
  return result;
}

VehicleFramesResult loadVehicleFrames(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    VehicleFramesResult r;
    r.errors.push_back("cannot read " + path);
    return r;
  }
  std::stringstream text;
  text << in.rdbuf();
  return parseVehicleFrames(text.str());
}

std::vector<std::string> chainToRoot(const std::vector<MountedFrame>& frames,
                                     const std::string& frame) {
  std::map<std::string, std::string> parent_of;
  for (const MountedFrame& f : frames) parent_of[f.name] = f.parent;
  std::vector<std::string> chain;
  if (!parent_of.count(frame)) return chain;
  std::string at = frame;
  chain.push_back(at);
  while (parent_of.count(at) && chain.size() <= frames.size() + 1) {
    at = parent_of[at];
    chain.push_back(at);
  }
  return chain;
}

}  // namespace geometry
}  // namespace pole_quad
