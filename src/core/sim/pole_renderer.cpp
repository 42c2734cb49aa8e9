#include "pole_quad/sim/pole_renderer.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "pole_quad/geometry/plucker_line.h"
#include "pole_quad/geometry/rotations.h"

namespace pole_quad {
namespace sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kNoiseTableSize = 1 << 16;
constexpr int kShadeBins = 512;

// Fraction of pixel u lying right of an edge at column e, for a linear ramp of width w.
inline double rampCoverage(double d, double w) {
  const double x = d / w + 0.5;
  return x <= 0.0 ? 0.0 : (x >= 1.0 ? 1.0 : x);
}
// Integral of rampCoverage from -inf to d.
inline double rampIntegral(double d, double w) {
  const double h = 0.5 * w;
  if (d <= -h) return 0.0;
  if (d >= h) return d;
  return (d + h) * (d + h) / (2.0 * w);
}
// Coverage averaged while the edge moves uniformly from a to b during the exposure.
inline double movingCoverage(double u, double a, double b, double w) {
  if (std::abs(b - a) < 1e-6) return rampCoverage(u - a, w);
  return (rampIntegral(u - a, w) - rampIntegral(u - b, w)) / (b - a);
}

// Background plus noise over columns [from, to) of a row, in integers (vectorises: the
// restrict qualifiers tell the compiler the byte stores alias nothing it reads).
inline void plainRow(const std::uint8_t* __restrict b, const std::int16_t* __restrict noise,
                     int gain_q8, int from, int to, std::uint8_t* __restrict o) {
  for (int u = from; u < to; ++u) {
    const int x = ((b[u] * gain_q8) >> 8) + noise[u];
    o[u] = static_cast<std::uint8_t>(x < 0 ? 0 : (x > 255 ? 255 : x));
  }
}

// Small fast generator for the per-row noise offsets (seeded from the caller's mt19937).
struct XorShift32 {
  std::uint32_t s;
  std::uint32_t next() {
    s ^= s << 13;
    s ^= s >> 17;
    s ^= s << 5;
    return s;
  }
};

// Depth in the camera of the point of a world line at the camera's height.
double depthOfLine(const geometry::CameraPose& pose, const geometry::PluckerLine& line) {
  const Eigen::Vector3d d = line.direction;
  const Eigen::Vector3d p0 = d.cross(line.moment) / d.squaredNorm();
  const Eigen::Vector3d p = p0 + d * ((pose.position_m.z() - p0.z()) / d.z());
  return (pose.world_from_camera.transpose() * (p - pose.position_m)).z();
}

}  // namespace

PoleRenderer::PoleRenderer(const geometry::CameraIntrinsics& camera,
                           const geometry::PoleParams& pole, const RenderParams& params,
                           std::uint32_t seed)
    : camera_(camera), pole_(pole), params_(params) {
  std::mt19937 rng(seed);
  margin_u_ = camera_.width;
  margin_v_ = camera_.height / 2 + 8;
  const int pw = camera_.width + 2 * margin_u_, ph = camera_.height + 2 * margin_v_;
  cv::Mat pano(ph, pw, CV_32F);
  const double centre_u = margin_u_ + camera_.u0;
  for (int c = 0; c < pw; ++c) {
    const float g =
        static_cast<float>(params_.background_grey +
                           params_.background_gradient_grey * (c - centre_u) / camera_.width);
    for (int r = 0; r < ph; ++r) pano.at<float>(r, c) = g;
  }
  if (params_.cluttered_background) {
    std::uniform_real_distribution<float> uni(-1.0f, 1.0f);
    // Low-frequency texture: a coarse random grid upsampled smoothly.
    cv::Mat coarse(ph / 16 + 2, pw / 16 + 2, CV_32F);
    for (int r = 0; r < coarse.rows; ++r)
      for (int c = 0; c < coarse.cols; ++c)
        coarse.at<float>(r, c) = static_cast<float>(params_.texture_grey) * uni(rng);
    cv::Mat smooth;
    cv::resize(coarse, smooth, pano.size(), 0, 0, cv::INTER_CUBIC);
    pano += smooth;
    // Fine fixed texture (brick, foliage): small, spatially correlated over a few pixels.
    // Drawn from a generator of this renderer's own, seeded from its seed: cv::randn's default
    // is OpenCV's process-wide cv::theRNG(), which made a panorama depend on how many
    // renderers the process had built before it.
    cv::Mat fine(ph, pw, CV_32F);
    const std::uint64_t fine_seed_hi = rng();
    cv::RNG fine_rng(fine_seed_hi << 32 | rng());
    fine_rng.fill(fine, cv::RNG::NORMAL, 0.0, 3.0);
    cv::GaussianBlur(fine, fine, cv::Size(3, 3), 0.8);
    pano += fine;
    // Building corner: the wall left of it is in shade (a strong dark-to-bright edge), with
    // a few windows (more vertical and horizontal edges).
    const int corner = static_cast<int>(
        std::lround(centre_u + camera_.fx * params_.building_corner_azimuth_deg * kPi / 180.0));
    if (corner > 0) {
      cv::Mat wall = pano(cv::Rect(0, 0, std::min(corner, pw), ph));
      wall -= 35.0;
      std::uniform_int_distribution<int> wx(0, std::max(1, std::min(corner, pw) - 30));
      std::uniform_int_distribution<int> wy(0, ph - 30);
      for (int k = 0; k < 6; ++k) {
        cv::Rect win(wx(rng), wy(rng), 14, 20);
        win &= cv::Rect(0, 0, std::min(corner, pw) - 2, ph);
        if (win.area() > 0) pano(win) += 25.0;
      }
    }
    // Horizontal strips across the whole panorama.
    std::uniform_int_distribution<int> sy(0, ph - 20), sh(4, 16);
    for (int k = 0; k < params_.horizontal_edges; ++k) {
      const cv::Rect strip(0, sy(rng), pw, sh(rng));
      pano(strip & cv::Rect(0, 0, pw, ph)) += (k % 2 ? 18.0 : -14.0);
    }
    // Second pole, far away: thin, fainter, soft edges.
    const double sc = centre_u + camera_.fx * params_.second_pole_azimuth_deg * kPi / 180.0;
    const double half = 0.5 * params_.second_pole_width_px;
    for (int c = std::max(0, static_cast<int>(sc - half - 3));
         c < std::min(pw, static_cast<int>(sc + half + 3)); ++c) {
      const double cov = rampCoverage(c - (sc - half), 1.5) - rampCoverage(c - (sc + half), 1.5);
      for (int r = 0; r < ph; ++r) {
        float& p = pano.at<float>(r, c);
        p = static_cast<float>(p * (1.0 - cov) + params_.second_pole_grey * cov);
      }
    }
  }
  pano.convertTo(panorama_, CV_8U);  // saturating

  std::normal_distribution<double> normal(0.0, 1.0);
  noise_table_.resize(kNoiseTableSize + camera_.width + 1);
  for (auto& n : noise_table_)
    n = static_cast<std::int16_t>(std::lround(params_.noise_sigma_grey * normal(rng)));
  // Lambertian shading across the pole: surface normal at asin(2s - 1) from the viewing ray.
  const double light = params_.light_azimuth_deg * kPi / 180.0;
  shade_table_.resize(kShadeBins);
  for (int k = 0; k < kShadeBins; ++k) {
    const double s = k / (kShadeBins - 1.0);
    shade_table_[k] = static_cast<float>(
        params_.pole_ambient_grey +
        params_.pole_diffuse_grey * std::max(0.0, std::cos(std::asin(2.0 * s - 1.0) - light)));
  }
  shade_rounded_.resize(kShadeBins);
  for (int k = 0; k < kShadeBins; ++k) {
    const double x = shade_table_[k];
    shade_rounded_[k] = cvRound(x);
    if (x - std::floor(x) == 0.5) {
      shade_rounded_.clear();
      break;
    }
  }
  jitter_table_.resize(kNoiseTableSize);
  for (auto& j : jitter_table_) j = static_cast<float>(params_.edge_jitter_px * normal(rng));
}

geometry::CameraPose PoleRenderer::cameraPoseFromVehicle(double x, double y, double z, double roll,
                                                         double pitch, double yaw) {
  geometry::CameraPose pose;
  pose.position_m = Eigen::Vector3d(x, y, z);
  pose.world_from_camera = geometry::worldFromCamera(roll, pitch, yaw);
  return pose;
}

bool PoleRenderer::truthLines(const geometry::CameraPose& pose,
                              std::array<geometry::ImageLine, 2>* lines) const {
  if (!pose.position_m.allFinite() || !pose.world_from_camera.allFinite()) return false;
  std::array<geometry::PluckerLine, 2> edges;
  if (!geometry::poleEdgeLines(pole_, pose.position_m.x(), pose.position_m.y(), &edges))
    return false;
  for (int i = 0; i < 2; ++i) {
    if (!(depthOfLine(pose, edges[i]) > 1e-3)) return false;
    const Eigen::Vector3d l = geometry::projectPluckerLine(camera_, pose, edges[i]);
    if (!geometry::imageLineFromHomogeneous(l, camera_.v0, &(*lines)[i])) return false;
  }
  if ((*lines)[0].beta > (*lines)[1].beta) std::swap((*lines)[0], (*lines)[1]);
  return true;
}

void PoleRenderer::renderBackground(const geometry::CameraPose& pose, int u_first, int u_last,
                                    cv::Mat* bg) const {
  // The background is far away: a pixel's ray direction alone picks its panorama texel
  // (azimuth -> column, elevation -> row). That map is linearised by fitting the affine
  // transform through three pixels mapped exactly, so camera roll rotates the background
  // consistently with the pole lines.
  const Eigen::Matrix3d& r = pose.world_from_camera;
  auto toPano = [&](double u, double v) {
    const Eigen::Vector3d ray =
        r * Eigen::Vector3d((u - camera_.u0) / camera_.fx, (v - camera_.v0) / camera_.fy, 1.0);
    const double az = std::atan2(ray.y(), ray.x());
    const double el = std::atan2(-ray.z(), std::hypot(ray.x(), ray.y()));
    return cv::Point2f(static_cast<float>(margin_u_ + camera_.u0 + camera_.fx * az),
                       static_cast<float>(margin_v_ + camera_.v0 - camera_.fy * el));
  };
  const double du = 0.25 * camera_.width, dv = 0.25 * camera_.height;
  const cv::Point2f img[3] = {cv::Point2f(camera_.u0, camera_.v0),
                              cv::Point2f(camera_.u0 + du, camera_.v0),
                              cv::Point2f(camera_.u0, camera_.v0 + dv)};
  const cv::Point2f pan[3] = {toPano(camera_.u0, camera_.v0), toPano(camera_.u0 + du, camera_.v0),
                              toPano(camera_.u0, camera_.v0 + dv)};
  const cv::Mat a = cv::getAffineTransform(img, pan);
  if (!params_.fast_background) {
    // Whole frame even for a band: warpAffine's fixed-point walk starts at column 0, and a
    // shifted map would round differently.
    cv::warpAffine(panorama_, *bg, a, cv::Size(camera_.width, camera_.height),
                   cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_REFLECT);
    return;
  }
  // Nearest-neighbour sampling written out: the map is affine, so each row is a straight
  // walk through the panorama in 16.16 fixed point. cv::warpAffine(INTER_NEAREST) builds
  // per-block coordinate tables first and costs 122 us a frame here on one core; rows that
  // leave the panorama fall back to reflection (OpenCV's BORDER_REFLECT).
  const double* m = a.ptr<double>(0);
  const int w = camera_.width, h = camera_.height, pw = panorama_.cols, ph = panorama_.rows;
  bg->create(h, w, CV_8UC1);
  auto reflect = [](int i, int n) {
    while (i < 0 || i >= n) i = i < 0 ? -i - 1 : 2 * n - i - 1;
    return i;
  };
  const std::int64_t one = 1 << 16;
  const std::int64_t dx = std::llround(m[0] * one), dy = std::llround(m[3] * one);
  // Held in locals: a byte store may alias any member, which would reload them per pixel.
  const std::uint8_t* const pano = panorama_.data;
  const std::size_t pano_step = panorama_.step[0];
  for (int v = 0; v < h; ++v) {
    std::uint8_t* __restrict o = bg->ptr<std::uint8_t>(v);
    // Column u of the row is at (x0 + dx u, y0 + dy u) whatever columns are drawn, so a band
    // samples exactly the full frame's texels.
    const std::int64_t row_x = std::llround((m[1] * v + m[2]) * one) + one / 2;
    const std::int64_t row_y = std::llround((m[4] * v + m[5]) * one) + one / 2;
    const std::int64_t x0 = row_x + dx * u_first, y0 = row_y + dy * u_first;
    const std::int64_t x1 = row_x + dx * u_last, y1 = row_y + dy * u_last;
    const bool inside = std::min(x0, x1) >= 0 && (std::max(x0, x1) >> 16) < pw &&
                        std::min(y0, y1) >= 0 && (std::max(y0, y1) >> 16) < ph;
    std::int64_t x = x0, y = y0;
    if (inside) {
      for (int u = u_first; u <= u_last; ++u, x += dx, y += dy) {
        o[u] =
            pano[static_cast<std::size_t>(y >> 16) * pano_step + static_cast<std::size_t>(x >> 16)];
      }
    } else {
      for (int u = u_first; u <= u_last; ++u, x += dx, y += dy) {
        const int yi = reflect(static_cast<int>(y >> 16), ph);
        o[u] = pano[static_cast<std::size_t>(yi) * pano_step +
                    static_cast<std::size_t>(reflect(static_cast<int>(x >> 16), pw))];
      }
    }
  }
}

bool PoleRenderer::render(const geometry::CameraPose& pose, std::mt19937& rng,
                          RenderedFrame* out) const {
  return render(pose, pose, rng, out);
}

bool PoleRenderer::render(const geometry::CameraPose& pose_start,
                          const geometry::CameraPose& pose_end, std::mt19937& rng,
                          RenderedFrame* out) const {
  return render(pose_start, pose_end, rng, out, cv::Range::all());
}

bool PoleRenderer::render(const geometry::CameraPose& pose_start,
                          const geometry::CameraPose& pose_end, std::mt19937& rng,
                          RenderedFrame* out, cv::Range columns) const {
  if (!pose_start.position_m.allFinite() || !pose_start.world_from_camera.allFinite() ||
      !pose_end.position_m.allFinite() || !pose_end.world_from_camera.allFinite())
    return false;
  const int w = camera_.width, h = camera_.height;
  const double v0 = camera_.v0;
  // The drawn columns [cb, ce); every per-row draw from the generators below happens whatever
  // the band, so the pixels inside it are the full frame's.
  const bool all = columns == cv::Range::all();
  const int cb = all ? 0 : std::max(0, columns.start);
  const int ce = all ? w : std::min(w, columns.end);
  cv::Mat bg(h, w, CV_8UC1);
  if (ce > cb) renderBackground(pose_start, cb, ce - 1, &bg);
  out->image.create(h, w, CV_8UC1);
  if (cb > 0 || ce < w) out->image.setTo(cv::Scalar(0));

  std::array<geometry::ImageLine, 2> l0, l1;
  out->pole_in_front = truthLines(pose_start, &l0);
  const bool end_ok = truthLines(pose_end, &l1);
  if (out->pole_in_front) out->truth = l0;
  if (!end_ok) l1 = l0;
  out->pole_in_view = out->pole_in_front && l0[0].beta >= 0.0 && l0[1].beta <= w - 1.0;

  XorShift32 xs{static_cast<std::uint32_t>(rng() | 1u)};
  const int gain_q8 = static_cast<int>(std::lround(256.0 * params_.exposure_gain));
  const double gain = params_.exposure_gain;
  const double ramp = 1.0 + params_.edge_blur_px;  // pixel footprint plus optical blur
  const double interval = params_.pose_interval_s > 0.0 ? params_.pose_interval_s : 1.0;
  const int occ_top = static_cast<int>(std::lround(params_.occluder_top_fraction * h));
  const int occ_bot = static_cast<int>(std::lround(params_.occluder_bottom_fraction * h));
  // At unit gain the interior's round(shade + noise) is round(shade) + noise, the noise being
  // whole grey levels, unless a shade lies exactly half-way (round-half-even): then the
  // general loop.
  const bool integer_shade = gain == 1.0 && !shade_rounded_.empty();
  double t0[2], t1[2];  // per line: tan(alpha) at start and end
  for (int i = 0; i < 2; ++i) {
    t0[i] = std::tan(l0[i].alpha);
    t1[i] = std::tan(l1[i].alpha);
  }

  for (int v = 0; v < h; ++v) {
    const std::uint8_t* b = bg.ptr<std::uint8_t>(v);
    std::uint8_t* o = out->image.ptr<std::uint8_t>(v);
    const std::int16_t* noise = &noise_table_[xs.next() % kNoiseTableSize];
    const bool occluded = v >= occ_top && v < occ_bot;
    if (occluded && !params_.occluder_follows_left_edge) {
      const int val = static_cast<int>(std::lround(params_.occluder_grey * gain));
      for (int u = cb; u < ce; ++u) o[u] = cv::saturate_cast<std::uint8_t>(val + noise[u]);
      continue;
    }
    // Plain background with noise: the bulk of the frame, kept to integer arithmetic.
    auto plain = [b, o, noise, gain_q8](int from, int to) {
      plainRow(b, noise, gain_q8, from, to, o);
    };
    if (!out->pole_in_front) {
      plain(cb, ce);
      continue;
    }

    // Edge columns at the start and end of this row's exposure.
    const double ts = (h > 1 ? v / (h - 1.0) : 0.0) * params_.readout_s / interval;
    const double te = ts + params_.exposure_s / interval;
    double ea[2], eb[2];
    for (int i = 0; i < 2; ++i) {
      const double c0 = l0[i].beta + t0[i] * (v - v0), c1 = l1[i].beta + t1[i] * (v - v0);
      const double jitter = jitter_table_[xs.next() % kNoiseTableSize];
      ea[i] = c0 + ts * (c1 - c0) + jitter;
      eb[i] = c0 + te * (c1 - c0) + jitter;
    }
    const double lo = std::min(ea[0], eb[0]) - ramp, hi = std::max(ea[1], eb[1]) + ramp;
    const double dist = params_.distractor_offset_px;
    const double dist_edge = 0.5 * (ea[1] + eb[1]) + dist;
    const int u_begin = std::max(cb, static_cast<int>(std::floor(lo)));
    const int u_end = std::min(ce - 1, static_cast<int>(std::ceil(dist > 0.0 ? w - 1.0 : hi)));
    const double mid0 = 0.5 * (ea[0] + eb[0]), mid1 = 0.5 * (ea[1] + eb[1]);
    const double inv_width = mid1 > mid0 ? 1.0 / (mid1 - mid0) : 0.0;
    // Interior fast path: with still edges and no distractor, pixels farther than half a
    // ramp inside both edges are fully covered (coverage exactly 1, no limb refinement),
    // so only the shading remains; the result is identical to the general loop below.
    int in_begin = u_end + 1, in_end = u_end;
    if (dist <= 0.0 && std::abs(eb[0] - ea[0]) < 1e-6 && std::abs(eb[1] - ea[1]) < 1e-6) {
      in_begin = std::max(u_begin, static_cast<int>(std::ceil(ea[0] + 0.5 * ramp)));
      in_end = std::min(u_end, static_cast<int>(std::floor(ea[1] - 0.5 * ramp)));
    }
    // The pole's columns [u_begin, u_end] are all written below: the plain loop skips them.
    plain(cb, std::min(ce, u_begin));
    plain(std::max(cb, u_end + 1), ce);
    for (int u = u_begin; u <= u_end; ++u) {
      if (u == in_begin && in_begin <= in_end) {
        if (integer_shade) {
          for (; u <= in_end; ++u) {
            const double s = std::min(1.0, std::max(0.0, (u - mid0) * inv_width));
            const int x = shade_rounded_[static_cast<int>(s * (kShadeBins - 1) + 0.5)] + noise[u];
            o[u] = static_cast<std::uint8_t>(x < 0 ? 0 : (x > 255 ? 255 : x));
          }
        } else {
          for (; u <= in_end; ++u) {
            const double s = std::min(1.0, std::max(0.0, (u - mid0) * inv_width));
            const double pole = shade_table_[static_cast<int>(s * (kShadeBins - 1) + 0.5)];
            o[u] = cv::saturate_cast<std::uint8_t>(pole * gain + noise[u]);
          }
        }
        if (u > u_end) break;
      }
      double val = b[u];
      if (dist > 0.0) val += params_.distractor_step_grey * rampCoverage(u - dist_edge, ramp);
      if (u <= hi) {
        const double cov = std::max(
            0.0, movingCoverage(u, ea[0], eb[0], ramp) - movingCoverage(u, ea[1], eb[1], ramp));
        if (cov > 0.0) {
          // Lambertian shading: surface normal at angle asin(2s - 1) from the viewing ray.
          // Shade at the centre of the pixel's covered part: a pixel straddling a limb
          // averages the radiance of the pole inside it, not the radiance at its centre
          // (which lies off the pole and would bias the edge outwards).
          double x = u;
          if (u - 0.5 < mid0) x = 0.5 * (std::max(mid0, u - 0.5) + u + 0.5);
          if (u + 0.5 > mid1) x = 0.5 * (u - 0.5 + std::min(mid1, u + 0.5));
          const double s = std::min(1.0, std::max(0.0, (x - mid0) * inv_width));
          const double pole = shade_table_[static_cast<int>(s * (kShadeBins - 1) + 0.5)];
          val = val * (1.0 - cov) + pole * cov;
        }
      }
      o[u] = cv::saturate_cast<std::uint8_t>(val * gain + noise[u]);
    }
    if (occluded) {
      // In front of the pole, hard-edged, over the exposure's mean left-edge column.
      const double e = 0.5 * (ea[0] + eb[0]);
      const int a =
          std::max(cb, static_cast<int>(std::lround(e + params_.occluder_left_offset_px)));
      const int z =
          std::min(ce - 1, static_cast<int>(std::lround(e + params_.occluder_right_offset_px)));
      const int val = static_cast<int>(std::lround(params_.occluder_grey * gain));
      for (int u = a; u <= z; ++u) o[u] = cv::saturate_cast<std::uint8_t>(val + noise[u]);
    }
  }
  return true;
}

void drawDistractorBand(const std::array<geometry::ImageLine, 2>& edges, double v0,
                        double offset_px, double band_px, double darker_grey, cv::Mat* image) {
  if (image == nullptr || image->empty() || image->type() != CV_8UC1) return;
  if (!(band_px > 0.0) || !std::isfinite(offset_px) || !std::isfinite(darker_grey)) return;
  // The pole's near-side edge is the one further left in the image.
  const int left = edges[0].beta <= edges[1].beta ? 0 : 1;
  for (int v = 0; v < image->rows; ++v) {
    const double right = edges[left].columnAt(v, v0) - offset_px;
    const double lo = right - band_px;
    if (!std::isfinite(right)) return;
    std::uint8_t* o = image->ptr<std::uint8_t>(v);
    const int u0 = std::max(0, static_cast<int>(std::floor(lo)));
    const int u1 = std::min(image->cols - 1, static_cast<int>(std::ceil(right)));
    for (int u = u0; u <= u1; ++u) {
      // Area coverage of the pixel [u - 0.5, u + 0.5] by [lo, right]: anti-aliased edges.
      const double cov = std::max(0.0, std::min(u + 0.5, right) - std::max(u - 0.5, lo));
      if (cov > 0.0)
        o[u] = cv::saturate_cast<std::uint8_t>(o[u] - darker_grey * std::min(1.0, cov));
    }
  }
}

}  // namespace sim
}  // namespace pole_quad
