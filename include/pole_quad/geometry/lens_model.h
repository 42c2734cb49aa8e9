// The lens model: pixels of the distorted image a real lens delivers <-> pixels of the ideal
// pinhole image of eq. 6 with the same K (camera_info's plumb_bob model, as OpenCV's
// undistortPoints with P = K). The tracker gathers edge samples in the distorted image and fits
// its lines to the undistorted samples, so the lines and the EKF's model stay the paper's; no
// image is remapped on board. The simulator's lens post-process (sim/lens_distortion.h) uses the
// same functions the other way round.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "pole_quad/geometry/camera_model.h"
#include "pole_quad/geometry/image_line.h"

namespace pole_quad {
namespace geometry {

// Ideal pixel -> distorted pixel (closed form).
Eigen::Vector2d distortPixel(const CameraIntrinsics& camera, const Eigen::Vector2d& ideal_px);

// Distorted pixel -> ideal pixel (Newton's method on the closed form, to 1e-6 px). False where
// the model has no unique inverse (beyond the fold of a strong barrel model: the far corners of
// a wide lens with k1 alone) or the iteration does not converge; *ideal_px is then unchanged.
bool undistortPixel(const CameraIntrinsics& camera, const Eigen::Vector2d& distorted_px,
                    Eigen::Vector2d* ideal_px);

// A point set; ok[i] as undistortPixel's result (a failed point is copied unchanged).
void undistortPixels(const CameraIntrinsics& camera, const std::vector<Eigen::Vector2d>& distorted,
                     std::vector<Eigen::Vector2d>* ideal, std::vector<bool>* ok = nullptr);

// A line found in the distorted image (e.g. the Hough bootstrap's) as the straight line of the
// ideal image through the undistorted points of its rows: a least-squares fit of `rows` points
// spread over the image height. Unchanged without distortion; false if too few points map.
bool undistortLine(const CameraIntrinsics& camera, const ImageLine& distorted, ImageLine* ideal,
                   int rows = 16);

// The ideal line as the curve it is in the distorted image, as pixel points at `rows` rows
// (for drawing on the camera's image). Points outside the image are kept.
std::vector<Eigen::Vector2d> distortedLinePoints(const CameraIntrinsics& camera,
                                                 const ImageLine& ideal, int rows = 24);

// The camera of a calibration message's fields (camera_info: K row-major, D, width, height,
// distortion model), ROS-free. Accepts plumb_bob (D of 4 or 5 values; 4 is k3 = 0) and an empty
// model or D (no distortion). Returns "" and sets *camera, or the reason it refused (unknown
// model, wrong D length, non-finite values, an invalid pinhole) and leaves *camera unchanged.
std::string cameraFromCalibration(const double k[9], const std::vector<double>& d,
                                  const std::string& distortion_model, int width, int height,
                                  CameraIntrinsics* camera);

}  // namespace geometry
}  // namespace pole_quad
