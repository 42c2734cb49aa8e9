// Parameter tables (params/param_table.h) of the line tracker and bootstrap and of the line
// predictor, named as config/pole_tracker.yaml spells them.
#pragma once

#include "pole_quad/params/param_table.h"
#include "pole_quad/vision/vision_params.h"

namespace pole_quad {
namespace vision {

const params::Table<VisionParams>& visionParamTable();
const params::Table<LinePredictorParams>& linePredictorParamTable();

}  // namespace vision
}  // namespace pole_quad
