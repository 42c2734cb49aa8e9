#include "pole_quad/params/node_params.h"

#include <sstream>

#include "pole_quad/camera/camera_param_table.h"
#include "pole_quad/control/control_param_table.h"
#include "pole_quad/estimation/estimation_param_table.h"
#include "pole_quad/geometry/geometry_param_table.h"
#include "pole_quad/mikrokopter/mikrokopter_param_table.h"
#include "pole_quad/params/node_settings.h"
#include "pole_quad/vision/vision_param_table.h"

namespace pole_quad {
namespace params {

std::vector<const Entry*> NodeParams::entries() const {
  std::vector<const Entry*> out;
  for (const std::vector<Entry>* t : tables)
    for (const Entry& e : *t) out.push_back(&e);
  return out;
}

const Entry* NodeParams::find(const std::string& name) const {
  for (const Entry* e : entries())
    if (e->name == name) return e;
  return nullptr;
}

const std::vector<NodeParams>& nodeParams() {
  static const std::vector<NodeParams> nodes = {
      {"camera_driver",
       "pole_quad/CameraDriverNodelet",
       "config/camera.yaml",
       "cfg/CameraDriver.cfg",
       {&camera::cameraDriverParamTable().entries()}},
      {"pole_tracker",
       "pole_quad/PoleTrackerNodelet",
       "config/pole_tracker.yaml",
       "cfg/PoleTracker.cfg",
       {&geometry::poleParamTable().entries(), &vision::visionParamTable().entries(),
        &vision::linePredictorParamTable().entries(), &trackerNodeSettingsTable().entries()}},
      {"horizontal_ekf",
       "pole_quad/HorizontalEkfNodelet",
       "config/horizontal_ekf.yaml",
       "cfg/HorizontalEkf.cfg",
       {&estimation::horizontalEkfParamTable().entries(),
        &estimation::horizontalCycleParamTable().entries(),
        &horizontalEkfNodeSettingsTable().entries()}},
      {"altitude_kf",
       "pole_quad/AltitudeKfNodelet",
       "config/altitude_kf.yaml",
       "cfg/AltitudeKf.cfg",
       {&estimation::altitudeKfParamTable().entries(), &altitudeKfNodeSettingsTable().entries()}},
      {"pole_controller",
       "pole_quad/PoleControllerNodelet",
       "config/pole_controller.yaml",
       "cfg/PoleController.cfg",
       {&control::servoParamTable().entries(), &control::servoCycleParamTable().entries(),
        &control::setpointParamTable().entries(), &control::joystickParamTable().entries(),
        &controllerNodeSettingsTable().entries()}},
      {"mikrokopter_bridge",
       "pole_quad/MikroKopterBridgeNodelet",
       "config/mikrokopter.yaml",
       "cfg/MikroKopterBridge.cfg",
       {&bridgeNodeSettingsTable().entries(), &mikrokopter::linkParamTable().entries(),
        &mikrokopter::commandScalingParamTable().entries(),
        &mikrokopter::sampleConditionerParamTable().entries(),
        &mikrokopter::analogMapParamTable().entries(),
        &mikrokopter::bridgeSafetyParamTable().entries()}},
  };
  return nodes;
}

namespace {
const char* typeName(Type t) {
  switch (t) {
    case Type::kBool:
      return "bool";
    case Type::kInt:
      return "int";
    case Type::kDouble:
      return "double";
    case Type::kString:
      return "string";
    default:
      return "enum";
  }
}
std::string cell(std::string s) {
  std::string out;
  for (char c : s) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}
}  // namespace

std::string parametersMarkdown() {
  std::ostringstream o;
  o << "# Parameters\n\n"
    << "<!-- Generated from the parameter tables (include/pole_quad/*/*_param_table.h,\n"
    << "     include/pole_quad/params/node_settings.h) by test_param_tables; do not edit:\n"
    << "     POLE_QUAD_WRITE_PARAMETERS_MD=1 devel/lib/pole_quad/test_param_tables rewrites it. "
       "-->\n\n"
    << "Every parameter each onboard node reads from its private namespace, declared once in a\n"
    << "table of the core. The default is the core struct's; config/*.yaml writes the same\n"
    << "values out (a unit test holds them, and cfg/*.cfg, to the tables). *reconfigurable*:\n"
    << "also a dynamic_reconfigure parameter, applied in flight at the next cycle; *start-up*:\n"
    << "read once when the node starts. A value outside its range refuses the start (FATAL\n"
    << "naming the parameter). Ranges: `[a, b]` closed, `(a, b]` excluding a.\n";
  for (const NodeParams& n : nodeParams()) {
    o << "\n## " << n.node << "\n\n"
      << "`" << n.nodelet << "` (also the standalone node `" << n.node << "`); parameters file `"
      << n.config << "`, reconfigure `" << n.cfg << "`.\n\n"
      << "| Parameter | Type | Default | Range | Unit | Change | Description |\n"
      << "| --- | --- | --- | --- | --- | --- | --- |\n";
    for (const Entry* e : n.entries()) {
      const std::string def = formatValue(*e, e->default_value);
      o << "| `" << e->name << "` | " << typeName(e->type) << " | "
        << (def.empty() ? "\"\"" : "`" + cell(def) + "`") << " | " << cell(formatRange(*e)) << " | "
        << cell(e->unit) << " | "
        << (e->change == Change::kReconfigurable ? "reconfigurable" : "start-up") << " | "
        << cell(e->description) << " |\n";
    }
  }
  return o.str();
}

}  // namespace params
}  // namespace pole_quad
