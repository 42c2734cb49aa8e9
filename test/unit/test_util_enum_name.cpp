// util::enumName: every enumerator of the diagnostics enums has its name, and a value outside
// the enum (an integer cast to it, e.g. from a corrupted message) is "unknown", never a read
// past the table.
#include <gtest/gtest.h>

#include <string>

#include "pole_quad/control/pole_servo_controller.h"
#include "pole_quad/estimation/measurement_outcome.h"
#include "pole_quad/mikrokopter/link_state.h"
#include "pole_quad/mikrokopter/stream_decoder.h"

using namespace pole_quad;

TEST(EnumName, NamesFollowTheDeclarationOrder) {
  EXPECT_STREQ(control::servoModeName(control::ServoMode::kIdle), "idle");
  EXPECT_STREQ(control::servoModeName(control::ServoMode::kHandedBack), "handed_back");
  EXPECT_STREQ(estimation::outcomeName(estimation::Outcome::kAccepted), "accepted");
  EXPECT_STREQ(estimation::outcomeName(estimation::Outcome::kNoView), "no_view");
  EXPECT_STREQ(mikrokopter::portStateName(mikrokopter::PortState::kWaitingForData),
               "waiting for data");
  EXPECT_STREQ(mikrokopter::rejectionName(mikrokopter::Rejection::kUnknownCommand),
               "unknown_command");
}

TEST(EnumName, AValueOutsideTheEnumIsUnknown) {
  EXPECT_STREQ(control::servoModeName(static_cast<control::ServoMode>(200)), "unknown");
  // kCount is a sentinel, not an outcome.
  EXPECT_STREQ(estimation::outcomeName(estimation::Outcome::kCount), "unknown");
  EXPECT_STREQ(estimation::outcomeName(static_cast<estimation::Outcome>(-1)), "unknown");
  EXPECT_STREQ(mikrokopter::controlStateName(static_cast<mikrokopter::ControlState>(4)), "unknown");
}
