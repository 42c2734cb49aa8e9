// Elementary rotations and the vehicle/camera frames of the paper (section III-A).
// Frames: world W and body B z-down, camera C with z along the optical axis;
// aRb rotates a vector expressed in b into a. Implements eq. 1-4.
#pragma once

#include <Eigen/Dense>

namespace pole_quad {
namespace geometry {

Eigen::Matrix3d rotX(double angle_rad);
Eigen::Matrix3d rotY(double angle_rad);
Eigen::Matrix3d rotZ(double angle_rad);

// Derivatives d/dangle of the elementary rotations (for analytic Jacobians).
Eigen::Matrix3d rotXDerivative(double angle_rad);
Eigen::Matrix3d rotYDerivative(double angle_rad);

// Eq. 1: WRB = Rx(roll) Ry(pitch) Rz(yaw).
Eigen::Matrix3d worldFromBody(double roll_rad, double pitch_rad, double yaw_rad);

// Eq. 2: BRC = Ry(pi/2) Rz(pi/2): optical axis along body x, image u along body y,
// image v along body z.
Eigen::Matrix3d bodyFromCamera();

// Eq. 3: WRC = WRB BRC.
Eigen::Matrix3d worldFromCamera(double roll_rad, double pitch_rad, double yaw_rad);

// Eq. 4: the matrix mapping the body angular velocity to Euler angle rates. Singular at
// pitch = +-90 deg, far outside the flight envelope; the caller guards |pitch| < 80 deg.
Eigen::Matrix3d eulerRateMatrix(double roll_rad, double pitch_rad);

// Eq. 4: Euler angle rates from the body angular velocity.
Eigen::Vector3d eulerRatesFromBodyRates(double roll_rad, double pitch_rad,
                                        const Eigen::Vector3d& body_rates_radps);

// Eq. 4 inverted: the body angular velocity that produces the given Euler rates (what a
// gyro reads; the simulators' IMU models).
Eigen::Vector3d bodyRatesFromEulerRates(double roll_rad, double pitch_rad,
                                        const Eigen::Vector3d& euler_rates_radps);

}  // namespace geometry
}  // namespace pole_quad
