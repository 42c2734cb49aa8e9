// Parameter tables (params/param_table.h) of the horizontal EKF, its cycle and the altitude KF,
// named as config/horizontal_ekf.yaml and config/altitude_kf.yaml spell them.
#pragma once

#include "pole_quad/estimation/estimation_params.h"
#include "pole_quad/params/param_table.h"

namespace pole_quad {
namespace estimation {

const params::Table<ImuGateParams>& imuGateParamTable();  // included under "imu_gate/"
// camera/*, pole_diameter_m, the noises, limits and imu_gate/*.
const params::Table<HorizontalEkfParams>& horizontalEkfParamTable();
const params::Table<HorizontalCycleParams>& horizontalCycleParamTable();
const params::Table<AltitudeKfParams>& altitudeKfParamTable();

// The range checks of the tables plus the cross-field checks (u0 within the image, the
// sonar's minimum range below its maximum): one "name = value (must be ...)" per wrong value.
std::vector<std::string> validate(const HorizontalEkfParams& p);
std::vector<std::string> validate(const HorizontalCycleParams& p);
std::vector<std::string> validate(const AltitudeKfParams& p);

}  // namespace estimation
}  // namespace pole_quad
