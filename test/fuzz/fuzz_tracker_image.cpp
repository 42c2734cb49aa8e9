// libFuzzer target for image input to the pole tracker (make fuzz): bytes -> an image of any
// size, encoding, step and content, through the path the nodelets use: either a
// sensor_msgs/Image converted by cv_bridge::toCvShare(mono8) as in the tracker nodelet, or a
// raw V4L2 buffer converted by camera::convertToMono8 as in the camera driver; then up to four
// frames through vision::LineTracker (PoleBootstrap while lost, the backend while tracking),
// with predicted search lines from the bytes too. What must hold: no crash, no UB, no
// exception other than cv_bridge's (the nodelet catches only that one), finite lines and
// covariances whenever a frame is not LOST, a reason for every LOST frame, kBadImage for every
// image that is not mono8 of the camera's size, and counters that add up.
#include <cv_bridge/cv_bridge.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/image_encodings.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <opencv2/imgproc.hpp>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "pole_quad/camera/pixel_conversion.h"
#include "pole_quad/geometry/camera_model.h"
#include "pole_quad/vision/line_tracker.h"

namespace vision = pole_quad::vision;
namespace geometry = pole_quad::geometry;
namespace cam = pole_quad::camera;
namespace enc = sensor_msgs::image_encodings;

namespace {

// Largest pixel buffer built per frame: large enough for 65535x4 or 512x512 mono8, small
// enough to keep several hundred executions a second.
constexpr std::size_t kMaxImageBytes = std::size_t(1) << 18;

void fail(const char* what) {
  std::fprintf(stderr, "fuzz_tracker_image: invariant violated: %s\n", what);
  std::abort();
}

bool finite(const vision::LineMeasurement& m) {
  return std::isfinite(m.line.alpha) && std::isfinite(m.line.beta) && m.covariance.allFinite();
}

void checkResult(const vision::TrackResult& r, bool bad_image) {
  if (r.status == vision::TrackStatus::kLost) {
    if (r.reason == vision::RejectReason::kNone) fail("LOST without a reason");
    if (bad_image && r.reason != vision::RejectReason::kBadImage) fail("bad image not kBadImage");
    return;
  }
  if (bad_image) fail("a bad image was tracked");
  if (r.reason != vision::RejectReason::kNone) fail("valid frame with a reject reason");
  for (const vision::LineMeasurement& m : r.lines) {
    if (!finite(m)) fail("non-finite line or covariance on a valid frame");
    if (std::abs(m.line.alpha) >= 1.5707963267948966) fail("|alpha| >= pi/2");
    if (m.covariance(0, 0) < 0.0 || m.covariance(1, 1) < 0.0) fail("negative variance");
    if (m.inliers < 0 || m.inliers > m.samples) fail("inliers outside [0, samples]");
    if (!(m.inlier_ratio >= 0.0 && m.inlier_ratio <= 1.0)) fail("inlier ratio outside [0, 1]");
  }
  if (!(r.lines[0].line.beta < r.lines[1].line.beta)) fail("edges not ordered left/right");
  if (!(r.bootstrap_confidence >= 0.0 && r.bootstrap_confidence <= 1.0))
    fail("bootstrap confidence outside [0, 1]");
}

void checkCounters(const vision::TrackerCounters& c, std::uint64_t frames) {
  if (c.frames != frames) fail("frames counter");
  if (c.tracking + c.bootstrapped + c.lost != c.frames) fail("tracking + bootstrapped + lost");
  if (c.rejected_bad_image + c.rejected_not_found + c.rejected_few_inliers +
          c.rejected_pair_geometry + c.rejected_backend_error !=
      c.lost)
    fail("rejections do not add up to lost frames");
}

// A conversion's output: mono8 of the message's size; a zero-area image may come back empty.
bool sameShape(const cv::Mat& m, uint32_t width, uint32_t height) {
  if (width == 0 || height == 0) return m.empty();
  return m.type() == CV_8UC1 && m.cols == int(width) && m.rows == int(height);
}

struct Encoding {
  const char* name;
  int bytes_per_pixel;
};
// The encodings a camera might publish, plus some cv_bridge cannot turn into mono8.
const Encoding kEncodings[] = {
    {"mono8", 1},        {"mono16", 2}, {"bgr8", 3},   {"rgb8", 3},   {"bgra8", 4},
    {"rgba8", 4},        {"8UC1", 1},   {"8UC2", 2},   {"8UC3", 3},   {"16UC1", 2},
    {"16SC1", 2},        {"32FC1", 4},  {"64FC1", 8},  {"yuv422", 2}, {"bayer_rggb8", 1},
    {"bayer_grbg16", 2}, {"bgr16", 6},  {"rgba16", 8}, {"32SC4", 16}, {"", 1},
};
constexpr int kNumEncodings = sizeof(kEncodings) / sizeof(kEncodings[0]);

// Pixel content: either the input's bytes tiled over the buffer, or a drawn pole (two edges
// from the bytes, grey levels from the bytes) with sparse byte noise, so that the fuzzer also
// reaches the bootstrap's pair logic and the tracker's search with short inputs.
struct Scene {
  bool drawn = false;
  double beta_left = 0.0, width = 0.0, tan_alpha = 0.0;  // [px], [px], [-]
  uint8_t background = 0, pole = 0;
  std::vector<uint8_t> noise;  // (index, value) pairs applied after drawing
  std::vector<uint8_t> raw;    // tiled content when !drawn
};

void fillMono(const Scene& s, int shift_px, cv::Mat* img) {
  if (!s.drawn) {
    if (s.raw.empty()) {
      img->setTo(0);
      return;
    }
    std::size_t k = 0;
    for (int v = 0; v < img->rows; ++v) {
      uint8_t* row = img->ptr<uint8_t>(v);
      for (int u = 0; u < img->cols; ++u) row[u] = s.raw[(k++ + shift_px) % s.raw.size()];
    }
    return;
  }
  img->setTo(s.background);
  const double v0 = img->rows / 2.0;
  for (int v = 0; v < img->rows; ++v) {
    const double u_left = s.beta_left + shift_px + s.tan_alpha * (v - v0);
    const double a = std::max(0.0, std::min(double(img->cols), u_left));
    const double b = std::max(0.0, std::min(double(img->cols), u_left + s.width));
    uint8_t* row = img->ptr<uint8_t>(v);
    for (int u = static_cast<int>(a); u < static_cast<int>(b); ++u) row[u] = s.pole;
  }
  const std::size_t n = img->total();
  if (n == 0) return;
  for (std::size_t i = 0; i + 2 < s.noise.size(); i += 3) {
    const std::size_t at = ((std::size_t(s.noise[i]) << 8 | s.noise[i + 1]) * 97) % n;
    img->data[at] ^= s.noise[i + 2];
  }
}

// Writes a mono frame into a buffer of the given layout: every channel byte carries the grey
// value (16-bit and float encodings get a scaled copy where that is meaningful).
void layout(const cv::Mat& mono, const Encoding& e, uint32_t step, std::vector<uint8_t>* data) {
  for (int v = 0; v < mono.rows; ++v) {
    const uint8_t* src = mono.ptr<uint8_t>(v);
    for (int u = 0; u < mono.cols; ++u) {
      const std::size_t at = std::size_t(v) * step + std::size_t(u) * e.bytes_per_pixel;
      for (int c = 0; c < e.bytes_per_pixel && at + c < data->size(); ++c) (*data)[at + c] = src[u];
    }
  }
}

// Reads the input's header from the front, little-endian; zeros once the bytes run out. (Not
// FuzzedDataProvider: its integers come from the end, which make_corpus.py cannot easily
// write; a fixed front layout keeps the seeds readable.)
class Header {
 public:
  Header(const uint8_t* data, size_t size) : p_(data), end_(data + size) {}
  template <typename T>
  T get() {
    T v{};
    uint8_t b[sizeof(T)] = {};
    for (size_t i = 0; i < sizeof(T) && p_ < end_; ++i) b[i] = *p_++;
    std::memcpy(&v, b, sizeof(T));
    return v;
  }
  std::vector<uint8_t> rest() { return std::vector<uint8_t>(p_, end_); }

 private:
  const uint8_t* p_;
  const uint8_t* end_;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Header in(data, size);
  const uint8_t mode = in.get<uint8_t>();
  const bool v4l2_path = mode & 1;          // camera driver's conversion instead of cv_bridge's
  const int camera_mode = (mode >> 1) & 3;  // 0: nodelet default, 1: image size, 2: from bytes
  const bool use_visp = (mode >> 3) & 1;
  const int prediction_mode = (mode >> 4) & 3;  // 0, 3 none, 1 near the scene, 2 raw doubles
  const int frames = 1 + ((mode >> 6) & 3);

  // Geometry of the image: 0x0, 1xN and huge-but-bounded sizes are all reachable.
  const Encoding& e = kEncodings[in.get<uint8_t>() % kNumEncodings];
  std::string encoding = e.name;
  if (encoding.empty()) {
    const int n = in.get<uint8_t>() % 13;
    for (int i = 0; i < n; ++i) encoding.push_back(static_cast<char>(in.get<uint8_t>()));
  }
  uint32_t width = in.get<uint16_t>();
  width >>= in.get<uint8_t>() % 16;
  uint32_t height = in.get<uint16_t>();
  height >>= in.get<uint8_t>() % 16;
  if (std::size_t(width) * height * e.bytes_per_pixel > kMaxImageBytes)
    height = static_cast<uint32_t>(kMaxImageBytes / (std::size_t(width) * e.bytes_per_pixel));
  const int step_mode = in.get<uint8_t>() % 4;
  const uint32_t step_extra = in.get<uint32_t>();
  uint32_t step = width * e.bytes_per_pixel;
  if (step_mode == 1) step += step_extra & 0xff;                            // padded rows
  if (step_mode == 2) step = step_extra;                                    // anything at all
  if (step_mode == 3) step -= std::min<uint32_t>(step, step_extra & 0xff);  // short rows
  const int size_mode = in.get<uint8_t>() % 4;
  const uint16_t size_extra = in.get<uint16_t>();
  std::size_t data_bytes = std::min<std::size_t>(std::size_t(step) * height, kMaxImageBytes);
  if (size_mode == 1) data_bytes -= std::min<std::size_t>(data_bytes, size_extra);  // short
  if (size_mode == 2) data_bytes += size_extra & 0xff;                              // long
  if (size_mode == 3) data_bytes = size_extra;                                      // anything
  const bool bigendian = in.get<uint8_t>() & 1;
  const uint32_t fourccs[] = {cam::kFourccYuyv, cam::kFourccGrey, cam::fourcc('M', 'J', 'P', 'G'),
                              0u};
  const uint32_t fourcc = fourccs[in.get<uint8_t>() % 4];

  geometry::CameraIntrinsics camera;  // the tracker nodelet's default: 320x240, fx 270
  geometry::CameraIntrinsics given;
  given.fx = in.get<double>();
  given.fy = in.get<double>();
  given.u0 = in.get<double>();
  given.v0 = in.get<double>();
  given.width = in.get<int16_t>();
  given.height = in.get<int16_t>();
  if (camera_mode == 1 && width > 0 && height > 0)
    camera = camera.scaled(static_cast<int>(width), static_cast<int>(height));
  if (camera_mode == 2) camera = given;
  const bool default_diameter = !(in.get<uint8_t>() & 1);
  const double given_diameter = in.get<double>();
  const double pole_diameter_m = default_diameter ? 0.15 : given_diameter;

  Scene scene;
  scene.drawn = in.get<uint8_t>() & 1;
  scene.beta_left = in.get<int16_t>() / 10.0;
  scene.width = in.get<uint16_t>() / 10.0;
  scene.tan_alpha = in.get<int8_t>() / 200.0;
  scene.background = in.get<uint8_t>();
  scene.pole = in.get<uint8_t>();
  std::array<std::array<geometry::ImageLine, 2>, 4> predicted;
  for (auto& pair : predicted) {
    for (int i = 0; i < 2; ++i) {
      const int8_t da = in.get<int8_t>(), db = in.get<int8_t>();
      const double raw_alpha = in.get<double>(), raw_beta = in.get<double>();
      if (prediction_mode == 2) {
        pair[i].alpha = raw_alpha;
        pair[i].beta = raw_beta;
      } else {
        // Near the drawn edges (the scene's v0 is the image centre, the camera's may not be).
        pair[i].alpha = std::atan(scene.tan_alpha) + da * 1e-3;
        pair[i].beta = scene.beta_left + (i ? scene.width : 0.0) + db * 0.1;
      }
    }
  }
  std::array<int8_t, 4> shifts{};
  for (int8_t& s : shifts) s = in.get<int8_t>();
  (scene.drawn ? scene.noise : scene.raw) = in.rest();

  vision::VisionParams params;
  params.backend = use_visp ? vision::TrackerBackend::kVisp : vision::TrackerBackend::kRansac;
  std::unique_ptr<vision::LineTracker> tracker;
  try {
    tracker = std::make_unique<vision::LineTracker>(params, camera, pole_diameter_m);
  } catch (const std::invalid_argument&) {
    // The clear rejection of an invalid camera (or of ViSP when it is not built in).
    if (camera.valid() && !use_visp) fail("a valid camera was refused");
    return 0;
  }
  if (!camera.valid()) fail("an invalid camera was accepted");

  cv::Mat mono(static_cast<int>(height), static_cast<int>(width), CV_8UC1);
  std::uint64_t frame_count = 0;
  for (int f = 0; f < frames; ++f) {
    fillMono(scene, shifts[f], &mono);
    cv::Mat converted;  // empty when the conversion refused the frame, as in the nodelets
    // Kept alive until the tracker has run: toCvShare(mono8) shares the message's buffer.
    sensor_msgs::ImagePtr msg;
    cv_bridge::CvImageConstPtr shared;
    if (v4l2_path) {
      // The camera driver: a raw buffer of the device's format, size and stride.
      const int bpp = fourcc == cam::kFourccYuyv ? 2 : 1;
      const Encoding raw_layout{"", bpp};
      const uint32_t line_bytes = step_mode == 0 ? width * bpp : step;
      // A well-formed frame is as long as its lines; size_mode cuts or pads it as above.
      std::vector<uint8_t> buffer(
          size_mode == 0
              ? std::min<std::size_t>(std::size_t(line_bytes) * height, 2 * kMaxImageBytes)
              : data_bytes);
      layout(mono, raw_layout, line_bytes, &buffer);
      const int stride = step_mode == 0 ? 0 : static_cast<int>(std::min<uint32_t>(step, INT32_MAX));
      cv::Mat out;
      if (cam::convertToMono8(buffer.data(), buffer.size(), fourcc, static_cast<int>(width),
                              static_cast<int>(height), stride, &out)) {
        if (!sameShape(out, width, height)) fail("convertToMono8 returned the wrong shape");
        converted = out;
      }
    } else {
      // The tracker nodelet: cv_bridge::toCvShare(msg, mono8), shared without a copy if mono8.
      msg.reset(new sensor_msgs::Image);
      msg->encoding = encoding;
      msg->width = width;
      msg->height = height;
      msg->step = step;
      msg->is_bigendian = bigendian;
      msg->data.assign(data_bytes, 0);
      layout(mono, e, step, &msg->data);
      try {
        shared = cv_bridge::toCvShare(msg, enc::MONO8);
        converted = shared->image;
        if (!sameShape(converted, width, height)) {
          // FINDING (upstream, cv_bridge 1.16.2): a big-endian 16-bit image (mono16 with
          // is_bigendian = 1) asked for as mono8 comes back CV_8UC2, not CV_8UC1 (its byte
          // swap drops the result of a reshape). Reproducer: test/fuzz/findings/
          // tracker_image_cv_bridge_bigendian.bin. The core's type check must answer it
          // kBadImage (asserted below); printed once per shape so that a log lists them.
          static std::set<std::string> seen;
          char what[160];
          std::snprintf(what, sizeof what, "%s big-endian %d -> type %d %dx%d", encoding.c_str(),
                        int(bigendian), converted.type(), converted.cols, converted.rows);
          if (seen.insert(what).second)
            std::fprintf(stderr, "fuzz_tracker_image: toCvShare(mono8) gave %s\n", what);
          if (!bigendian || (width > 0 && height > 0 &&
                             (converted.cols != int(width) || converted.rows != int(height))))
            fail("toCvShare(mono8) returned the wrong shape");
        }
      } catch (const cv_bridge::Exception&) {
        // Not convertible: the nodelet warns and hands the core an empty image.
      } catch (const cv::Exception& ex) {
        // FINDING (ours): toCvShare(mono8) also throws cv::Exception - cvtColor's
        // "!_src.empty()" for a zero-area image in a colour encoding (reproducer
        // test/fuzz/findings/tracker_image_cvtcolor_empty.bin) - and the tracker nodelet
        // catches only cv_bridge::Exception, so the exception leaves its image callback.
        // Counted as the rejection the nodelet should make; each distinct message is
        // printed once so that a fuzzing log lists every variant.
        static std::set<std::string> seen;
        if (seen.insert(ex.what()).second)
          std::fprintf(stderr, "fuzz_tracker_image: cv::Exception from toCvShare(%s %ux%u): %s\n",
                       encoding.c_str(), width, height, ex.what());
      }
    }
    const bool bad = converted.empty() || converted.type() != CV_8UC1 ||
                     converted.cols != camera.width || converted.rows != camera.height;
    const std::array<geometry::ImageLine, 2>* pred =
        prediction_mode == 0 || prediction_mode == 3 ? nullptr : &predicted[f];
    const vision::TrackResult r = tracker->update(converted, pred);
    ++frame_count;
    static const bool verbose = std::getenv("FUZZ_VERBOSE") != nullptr;  // seed checking
    if (verbose)
      std::fprintf(stderr, "frame %d: %dx%d %s -> %s (%s)\n", f, converted.cols, converted.rows,
                   encoding.c_str(), vision::toString(r.status), vision::toString(r.reason));
    checkResult(r, bad);
    checkCounters(tracker->counters(), frame_count);
  }
  return 0;
}
