// The scripted mission: which set-point is in force when, and plans that cannot be flown.
#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

#include "pole_quad/control/mission_plan.h"

using pole_quad::control::MissionPlan;
using pole_quad::control::MissionStep;

namespace {

std::vector<MissionStep> demoSteps() {
  return {{0.0, {-1.2, 0.0, 1.0}, "servo_in"},
          {15.0, {-1.2, 0.3, 1.0}, "side_step"},
          {25.0, {-1.2, 0.3, 1.4}, "climb"}};
}

}  // namespace

TEST(MissionPlan, StepInForceAtEachTime) {
  const MissionPlan plan(demoSteps(), 40.0);
  EXPECT_EQ(plan.activeStep(-0.1), -1);  // before enable: no set-point of the mission
  EXPECT_EQ(plan.activeStep(0.0), 0);
  EXPECT_EQ(plan.activeStep(14.999), 0);
  EXPECT_EQ(plan.activeStep(15.0), 1);
  EXPECT_EQ(plan.activeStep(39.0), 2);
  EXPECT_FALSE(plan.finished(39.99));
  EXPECT_TRUE(plan.finished(40.0));
}

// Each bad plan is refused with a message naming what is wrong, never flown.
TEST(MissionPlan, RefusesPlansThatCannotBeFlown) {
  EXPECT_NE(MissionPlan::validate({}, 10.0).find("no steps"), std::string::npos);

  auto steps = demoSteps();
  steps[1].t_s = 30.0;  // after step 2: out of order
  EXPECT_NE(MissionPlan::validate(steps, 40.0).find("does not come after"), std::string::npos);

  steps = demoSteps();
  steps[2].point_m.y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(MissionPlan::validate(steps, 40.0).find("'climb'"), std::string::npos);

  steps = demoSteps();
  steps[0].t_s = -1.0;
  EXPECT_NE(MissionPlan::validate(steps, 40.0).find("negative"), std::string::npos);

  EXPECT_NE(MissionPlan::validate(demoSteps(), 25.0).find("end time"), std::string::npos);
  EXPECT_THROW(MissionPlan(demoSteps(), std::numeric_limits<double>::infinity()),
               std::invalid_argument);
  EXPECT_EQ(MissionPlan::validate(demoSteps(), 40.0), "");
}
