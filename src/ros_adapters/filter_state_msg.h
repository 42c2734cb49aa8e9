// One builder of pole_quad/FilterState from a core filter's Eigen state and covariance,
// shared by the horizontal EKF and altitude KF nodelets (row-major covariance, counters
// from the core's OutcomeCounters).
#pragma once

#include <ros/time.h>

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "pole_quad/FilterState.h"
#include "pole_quad/estimation/measurement_outcome.h"

namespace pole_quad {
namespace nodelets_ros {

template <int N>
FilterStatePtr makeFilterState(const ros::Time& stamp, const std::string& frame_id,
                               const std::vector<std::string>& names,
                               const Eigen::Matrix<double, N, 1>& x,
                               const Eigen::Matrix<double, N, N>& P,
                               const estimation::OutcomeCounters& counters) {
  FilterStatePtr s(new FilterState);
  s->header.stamp = stamp;
  s->header.frame_id = frame_id;
  s->names = names;
  s->state.assign(x.data(), x.data() + N);
  s->covariance.resize(N * N);
  for (int i = 0; i < N; ++i) {
    for (int j = 0; j < N; ++j) s->covariance[N * i + j] = P(i, j);
  }
  s->updates = static_cast<uint32_t>(counters.count(estimation::Outcome::kAccepted));
  s->rejections = static_cast<uint32_t>(counters.rejected());
  return s;
}

}  // namespace nodelets_ros
}  // namespace pole_quad
