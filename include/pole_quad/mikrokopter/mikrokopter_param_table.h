// Parameter tables (params/param_table.h) of the MikroKopter link, the command scaling, the
// Analog map and the sample conditioner, named as config/mikrokopter.yaml spells them (read by
// the bridge nodelet and, the map and scaling, by the simulated FlightCtrl).
#pragma once

#include "pole_quad/mikrokopter/mikrokopter_params.h"
#include "pole_quad/params/param_table.h"

namespace pole_quad {
namespace mikrokopter {

const params::Table<AnalogMap>& analogMapParamTable();  // analog/<value>/{index, scale}
const params::Table<CommandScaling>& commandScalingParamTable();
const params::Table<LinkParams>& linkParamTable();
const params::Table<SampleConditionerParams>& sampleConditionerParamTable();
const params::Table<BridgeSafetyParams>& bridgeSafetyParamTable();

// The rates a Linux serial port accepts (termios B-constants); Boost.Asio refuses others.
bool isStandardBaud(int baud);

// Ranges from the tables plus the checks that are not ranges (a standard baud rate, signs of
// +1 or -1, gas_min below gas_max).
std::vector<std::string> validate(const LinkParams& p);
std::vector<std::string> validate(const CommandScaling& s);
std::vector<std::string> validate(const AnalogMap& m);
std::vector<std::string> validate(const SampleConditionerParams& p);
// Also: battery_hand_back_v below battery_warn_v below preflight_min_battery_v.
std::vector<std::string> validate(const BridgeSafetyParams& p);

}  // namespace mikrokopter
}  // namespace pole_quad
