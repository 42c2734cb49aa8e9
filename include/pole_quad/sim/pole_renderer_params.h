// Parameters of the synthetic front camera (pole_renderer.h): the scene behind the pole,
// the pole's shading, the sensor's noise and the optional motion blur, rolling shutter and
// exposure change. Defaults are the cluttered, noisy scene the vision tests run on.
#pragma once

namespace pole_quad {
namespace sim {

struct RenderParams {
  // --- sensor
  double noise_sigma_grey = 3.0;  // additive white Gaussian noise [grey levels]; >= 0
  double exposure_gain = 1.0;     // multiplies the scene radiance [-]; > 0 (exposure change)
  // Optical blur: width of the linear intensity ramp that replaces a step edge, on top of
  // the pixel's own footprint [px]; >= 0. About 1 px is what a PS3-Eye-class lens shows.
  double edge_blur_px = 1.0;
  // Motion blur: exposure time [s]; 0 = instantaneous. Used only by the two-pose render().
  double exposure_s = 0.0;
  // Rolling shutter: time between the first and the last row's exposure start [s]; 0 =
  // global shutter. A PS3 Eye at 100 Hz reads its rows out in about 8 ms.
  double readout_s = 0.0;
  // Time between the two poses passed to the two-pose render() [s]; > 0.
  double pose_interval_s = 0.01;

  // --- pole appearance (Lambertian cylinder lit from one side)
  double pole_ambient_grey = 35.0;   // radiance of the unlit side [grey levels]
  double pole_diffuse_grey = 60.0;   // added at normal incidence [grey levels]
  double light_azimuth_deg = -35.0;  // light direction from the viewing ray, + = from the right
  // Uneven edges: per-row zero-mean Gaussian jitter of each edge's column [px]; >= 0.
  // Models paint, dents and texture on a real pole; the truth line is the mean edge.
  double edge_jitter_px = 0.05;

  // --- background (a panorama far behind the pole; moves with the camera's rotation only)
  bool cluttered_background = true;        // false: a plain light gradient only
  double background_grey = 165.0;          // mean background radiance [grey levels]
  double background_gradient_grey = 40.0;  // left-to-right light gradient across the view
  double texture_grey = 10.0;              // amplitude of the low-frequency texture
  // A building corner: a strong vertical edge at this azimuth from the view axis [deg].
  double building_corner_azimuth_deg = -24.0;
  // A second, thinner and fainter pole further away, at this azimuth [deg].
  double second_pole_azimuth_deg = 9.0;
  double second_pole_width_px = 8.0;
  double second_pole_grey = 110.0;
  int horizontal_edges = 4;  // horizontal strips (window sills, a wall's top) [count]
  // Nearest-neighbour instead of bilinear resampling of the background panorama: several
  // times cheaper and blockier. The pole and its truth are unaffected; the
  // closed-loop simulator uses it to stay far faster than real time.
  bool fast_background = false;

  // --- deliberate nuisances for the bad-input tests (off by default)
  // A strong vertical step edge parallel to the right pole edge, this many pixels to its
  // right [px]; 0 = none. Its sign is that of the pole's right edge (dark to bright).
  double distractor_offset_px = 0.0;
  double distractor_step_grey = 70.0;  // brightness step of the distractor [grey levels]
  // An occluder (a uniform band across the whole image width) over the rows
  // [occluder_top_fraction, occluder_bottom_fraction) of the image height [-]; equal = none.
  double occluder_top_fraction = 0.0;
  double occluder_bottom_fraction = 0.0;
  double occluder_grey = 120.0;
  // The occluder over part of one edge only (a bracket or sign on the pole, a branch in
  // front of it): on the occluder's rows it spans the columns from the left edge plus
  // occluder_left_offset_px to the left edge plus occluder_right_offset_px, moving with
  // the pole; false = the band spans the whole width.
  bool occluder_follows_left_edge = false;
  double occluder_left_offset_px = -12.0;
  double occluder_right_offset_px = 6.0;
};

}  // namespace sim
}  // namespace pole_quad
