#include "pole_quad/geometry/lens_model.h"

#include <cmath>

namespace pole_quad {
namespace geometry {
namespace {

// Distorted normalised point of ideal normalised x and its Jacobian.
Eigen::Vector2d distortNormalised(const LensDistortion& d, const Eigen::Vector2d& x,
                                  Eigen::Matrix2d* jacobian) {
  const double u = x.x(), v = x.y();
  const double r2 = u * u + v * v;
  const double radial = 1.0 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
  const Eigen::Vector2d out(u * radial + 2.0 * d.p1 * u * v + d.p2 * (r2 + 2.0 * u * u),
                            v * radial + d.p1 * (r2 + 2.0 * v * v) + 2.0 * d.p2 * u * v);
  if (jacobian != nullptr) {
    // d(radial)/du = g u, d(radial)/dv = g v.
    const double g = 2.0 * d.k1 + r2 * (4.0 * d.k2 + 6.0 * d.k3 * r2);
    (*jacobian)(0, 0) = radial + g * u * u + 2.0 * d.p1 * v + 6.0 * d.p2 * u;
    (*jacobian)(0, 1) = g * u * v + 2.0 * d.p1 * u + 2.0 * d.p2 * v;
    (*jacobian)(1, 0) = g * u * v + 2.0 * d.p1 * u + 2.0 * d.p2 * v;
    (*jacobian)(1, 1) = radial + g * v * v + 6.0 * d.p1 * v + 2.0 * d.p2 * u;
  }
  return out;
}

}  // namespace

Eigen::Vector2d distortPixel(const CameraIntrinsics& c, const Eigen::Vector2d& p) {
  if (!c.distortion.any()) return p;
  const Eigen::Vector2d x((p.x() - c.u0) / c.fx, (p.y() - c.v0) / c.fy);
  const Eigen::Vector2d xd = distortNormalised(c.distortion, x, nullptr);
  return Eigen::Vector2d(c.fx * xd.x() + c.u0, c.fy * xd.y() + c.v0);
}

bool undistortPixel(const CameraIntrinsics& c, const Eigen::Vector2d& p, Eigen::Vector2d* out) {
  if (!c.distortion.any()) {
    *out = p;
    return std::isfinite(p.x() + p.y());
  }
  const Eigen::Vector2d target((p.x() - c.u0) / c.fx, (p.y() - c.v0) / c.fy);
  if (!std::isfinite(target.x() + target.y())) return false;
  const double tol = 1e-6 / std::max(c.fx, c.fy);  // 1e-6 px
  Eigen::Vector2d x = target;
  Eigen::Matrix2d j;
  for (int it = 0; it < 30; ++it) {
    const Eigen::Vector2d r = distortNormalised(c.distortion, x, &j) - target;
    // A Jacobian that is not positive definite in its diagonal means the far side of the fold
    // (the model maps two ideal radii to one distorted radius there): no unique answer.
    if (!(j.determinant() > 1e-6) || !(j(0, 0) > 0.0) || !(j(1, 1) > 0.0)) return false;
    if (r.norm() < tol) {
      *out = Eigen::Vector2d(c.fx * x.x() + c.u0, c.fy * x.y() + c.v0);
      return true;
    }
    Eigen::Vector2d step = j.inverse() * r;
    // Damped: a full step from a point near the fold can overshoot onto its far side.
    const double max_step = 0.5 * (1.0 + x.norm());
    if (step.norm() > max_step) step *= max_step / step.norm();
    x -= step;
    if (!std::isfinite(x.x() + x.y())) return false;
  }
  return false;
}

void undistortPixels(const CameraIntrinsics& c, const std::vector<Eigen::Vector2d>& in,
                     std::vector<Eigen::Vector2d>* out, std::vector<bool>* ok) {
  out->resize(in.size());
  if (ok != nullptr) ok->assign(in.size(), false);
  for (size_t i = 0; i < in.size(); ++i) {
    Eigen::Vector2d p = in[i];
    const bool good = undistortPixel(c, in[i], &p);
    (*out)[i] = p;
    if (ok != nullptr) (*ok)[i] = good;
  }
}

bool undistortLine(const CameraIntrinsics& c, const ImageLine& distorted, ImageLine* ideal,
                   int rows) {
  if (!c.distortion.any()) {
    *ideal = distorted;
    return true;
  }
  // Least squares u = a + b (v - v0) on the undistorted points of the line's rows.
  double s1 = 0, sv = 0, svv = 0, su = 0, suv = 0;
  for (int k = 0; k < std::max(2, rows); ++k) {
    const double v = (k + 0.5) * c.height / std::max(2, rows);
    Eigen::Vector2d q;
    if (!undistortPixel(c, Eigen::Vector2d(distorted.columnAt(v, c.v0), v), &q)) continue;
    const double dv = q.y() - c.v0;
    s1 += 1;
    sv += dv;
    svv += dv * dv;
    su += q.x();
    suv += q.x() * dv;
  }
  const double det = s1 * svv - sv * sv;
  if (s1 < 2 || !(std::abs(det) > 1e-9)) return false;
  const double b = (s1 * suv - sv * su) / det;
  const double a = (su - b * sv) / s1;
  ideal->alpha = std::atan(b);
  ideal->beta = a;
  return std::isfinite(ideal->alpha + ideal->beta);
}

std::vector<Eigen::Vector2d> distortedLinePoints(const CameraIntrinsics& c, const ImageLine& ideal,
                                                 int rows) {
  std::vector<Eigen::Vector2d> pts;
  const int n = std::max(2, rows);
  // Ideal rows a little beyond the image: a barrel lens pulls them in.
  const double margin = 0.25 * c.height;
  for (int k = 0; k <= n; ++k) {
    const double v = -margin + k * (c.height + 2.0 * margin) / n;
    pts.push_back(distortPixel(c, Eigen::Vector2d(ideal.columnAt(v, c.v0), v)));
  }
  return pts;
}

std::string cameraFromCalibration(const double k[9], const std::vector<double>& d,
                                  const std::string& model, int width, int height,
                                  CameraIntrinsics* camera) {
  CameraIntrinsics c;
  c.fx = k[0];
  c.fy = k[4];
  c.u0 = k[2];
  c.v0 = k[5];
  c.width = width;
  c.height = height;
  if (k[1] != 0.0 || k[3] != 0.0 || k[6] != 0.0 || k[7] != 0.0 || k[8] != 1.0) {
    return "K is not [fx 0 u0; 0 fy v0; 0 0 1] (skew or a scaled matrix)";
  }
  bool all_zero = true;
  for (double x : d) all_zero = all_zero && x == 0.0;
  if (!all_zero || !(model.empty() || model == "plumb_bob")) {
    if (model != "plumb_bob") {
      return "distortion model '" + model + "' is not supported (plumb_bob only)";
    }
    if (d.size() != 4 && d.size() != 5) {
      return "plumb_bob wants 4 or 5 distortion coefficients, got " + std::to_string(d.size());
    }
    c.distortion.k1 = d[0];
    c.distortion.k2 = d[1];
    c.distortion.p1 = d[2];
    c.distortion.p2 = d[3];
    c.distortion.k3 = d.size() == 5 ? d[4] : 0.0;
  }
  if (!c.valid()) {
    return "not a valid camera (focal lengths > 0, principal point inside the " +
           std::to_string(width) + "x" + std::to_string(height) + " image, finite D)";
  }
  *camera = c;
  return "";
}

}  // namespace geometry
}  // namespace pole_quad
