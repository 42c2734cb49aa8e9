#include "pole_quad/control/mission_plan.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace pole_quad {
namespace control {

std::string MissionPlan::validate(const std::vector<MissionStep>& steps, double end_s) {
  if (steps.empty()) return "the mission has no steps";
  std::ostringstream err;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const MissionStep& s = steps[i];
    if (!std::isfinite(s.t_s) || !s.point_m.allFinite()) {
      err << "step " << i << " ('" << s.label << "') has a non-finite time or point";
      return err.str();
    }
    if (s.t_s < 0.0) {
      err << "step " << i << " ('" << s.label << "') starts at a negative time " << s.t_s;
      return err.str();
    }
    if (i > 0 && s.t_s <= steps[i - 1].t_s) {
      err << "step " << i << " ('" << s.label << "') at " << s.t_s << " s does not come after step "
          << i - 1 << " at " << steps[i - 1].t_s << " s";
      return err.str();
    }
  }
  if (!std::isfinite(end_s) || end_s <= steps.back().t_s) {
    err << "the end time " << end_s << " s is not after the last step at " << steps.back().t_s
        << " s";
    return err.str();
  }
  return "";
}

MissionPlan::MissionPlan(std::vector<MissionStep> steps, double end_s)
    : steps_(std::move(steps)), end_s_(end_s) {
  const std::string err = validate(steps_, end_s_);
  if (!err.empty()) throw std::invalid_argument(err);
}

int MissionPlan::activeStep(double t_s) const {
  int active = -1;
  for (std::size_t i = 0; i < steps_.size() && steps_[i].t_s <= t_s; ++i) {
    active = static_cast<int>(i);
  }
  return active;
}

}  // namespace control
}  // namespace pole_quad
