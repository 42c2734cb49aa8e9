// Synthetic inputs for the estimation tests: the IMU sample of a level vehicle at rest, and the
// pole edges the default camera sees from a pose, exact, as the tracker reports them.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>

#include "pole_quad/estimation/horizontal_ekf.h"
#include "pole_quad/estimation/imu_sample.h"
#include "pole_quad/geometry/pole_projection.h"

namespace estimation_test {

constexpr double kG = 9.81;

// Level and at rest: the specific force is -g along body z.
inline pole_quad::estimation::ImuSample hoverImu(double t) {
  pole_quad::estimation::ImuSample s;
  s.stamp_s = t;
  s.specific_force_mps2 = Eigen::Vector3d(0, 0, -kG);
  return s;
}

// The edges seen from (x, y) in the paper's W with the given roll and pitch, yaw 0, stamped t.
inline pole_quad::estimation::LineMeasurement linesAt(double t, double x, double y, double roll = 0,
                                                      double pitch = 0) {
  pole_quad::geometry::PoleView view;
  EXPECT_TRUE(pole_quad::geometry::projectPoleEdges(pole_quad::geometry::CameraIntrinsics(),
                                                    pole_quad::geometry::PoleParams(), x, y, roll,
                                                    pitch, 0.0, &view));
  pole_quad::estimation::LineMeasurement z;
  z.stamp_s = t;
  z.lines = view.lines;
  return z;
}

}  // namespace estimation_test
