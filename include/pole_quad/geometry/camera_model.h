// Pinhole camera of eq. 6: intrinsics K and the 3x4 camera matrix C = K P0 xi_C^-1.
// Defaults are for a 320x240 PS3-Eye-class camera (the paper's Playstation EyeToy).
#pragma once

#include <Eigen/Dense>

namespace pole_quad {
namespace geometry {

// Lens distortion in camera_info's plumb_bob model (Brown-Conrady: k1, k2, k3 radial, p1, p2
// tangential, on normalised coordinates, so unchanged by scaled()). All zero: an ideal pinhole.
// geometry/lens_model.h maps pixels between the distorted image and the ideal one.
struct LensDistortion {
  double k1 = 0.0, k2 = 0.0, p1 = 0.0, p2 = 0.0, k3 = 0.0;
  bool any() const { return k1 != 0.0 || k2 != 0.0 || p1 != 0.0 || p2 != 0.0 || k3 != 0.0; }
  bool operator==(const LensDistortion& o) const {
    return k1 == o.k1 && k2 == o.k2 && p1 == o.p1 && p2 == o.p2 && k3 == o.k3;
  }
};

struct CameraIntrinsics {
  // Focal lengths [px]. 270 px at 320x240 is a horizontal field of view of 61 deg, what
  // published calibrations of the PS3 Eye's wide setting give (about 540 px at 640x480).
  double fx = 270.0;
  double fy = 270.0;
  double u0 = 160.0;  // principal point column [px]
  double v0 = 120.0;  // principal point row [px]
  int width = 320;    // image width [px]
  int height = 240;   // image height [px]
  // The image a camera delivers is distorted by this; lines and the model of eq. 6 live in the
  // ideal (undistorted) image with the same K. Set from camera_info, not from parameters.
  LensDistortion distortion;

  Eigen::Matrix3d K() const;
  // Valid when focal lengths are positive and the principal point lies inside the image.
  bool valid() const;
  // The same camera at another resolution (calibration scales with the image).
  CameraIntrinsics scaled(int new_width, int new_height) const;
  // Exact, field by field: one camera_info message converts to the same values every time, and
  // a calibration that differs at all is a new one.
  bool operator==(const CameraIntrinsics& o) const {
    return fx == o.fx && fy == o.fy && u0 == o.u0 && v0 == o.v0 && width == o.width &&
           height == o.height && distortion == o.distortion;
  }
  bool operator!=(const CameraIntrinsics& o) const { return !(*this == o); }
};

// Camera pose in the world: position of the optical centre and WRC.
struct CameraPose {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d world_from_camera = Eigen::Matrix3d::Identity();
};

// Eq. 6: C = K [I|0] xi_C^-1, mapping homogeneous world points to homogeneous pixels.
Eigen::Matrix<double, 3, 4> cameraMatrix(const CameraIntrinsics& intrinsics,
                                         const CameraPose& pose);

// Projects a world point; returns false when it lies behind the camera.
bool projectPoint(const CameraIntrinsics& intrinsics, const CameraPose& pose,
                  const Eigen::Vector3d& world_point_m, Eigen::Vector2d* pixel);

}  // namespace geometry
}  // namespace pole_quad
