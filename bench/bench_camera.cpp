// Per-frame cost of the camera path: raw -> mono8 conversion (YUYV, GREY), one full V4L2
// dequeue/convert/requeue cycle against the fake device, the file source (PGM sequence and
// MJPEG video) and the clock offset update. At 100 Hz the frame budget is 10 ms.
#include <unistd.h>
#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <opencv2/videoio.hpp>

#include "../test/unit/test_camera_fake_v4l2.h"
#include "pole_quad/camera/clock_offset_estimator.h"
#include "pole_quad/camera/file_frame_source.h"
#include "pole_quad/camera/pixel_conversion.h"
#include "pole_quad/camera/v4l2_capture.h"

using namespace pole_quad::camera;

namespace {
// Bench targets get no source-dir definition: derive it from this file's path.
std::string sourceDir() {
  const std::string here = __FILE__;
  const std::string tail = "/bench/bench_camera.cpp";
  return here.size() > tail.size() ? here.substr(0, here.size() - tail.size()) : ".";
}
}  // namespace

static void BM_YuyvToMono8(benchmark::State& state) {
  const int w = static_cast<int>(state.range(0)), h = static_cast<int>(state.range(1));
  std::vector<uint8_t> raw(static_cast<size_t>(w) * h * 2);
  for (size_t i = 0; i < raw.size(); ++i) raw[i] = static_cast<uint8_t>(i * 7);
  cv::Mat out(h, w, CV_8UC1);
  for (auto _ : state) {
    convertToMono8(raw.data(), raw.size(), kFourccYuyv, w, h, 0, &out);
    benchmark::DoNotOptimize(out.data);
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * raw.size());
}
BENCHMARK(BM_YuyvToMono8)->Args({320, 240})->Args({640, 480});

static void BM_GreyToMono8(benchmark::State& state) {
  const int w = 320, h = 240;
  std::vector<uint8_t> raw(static_cast<size_t>(w) * h, 3);
  cv::Mat out(h, w, CV_8UC1);
  for (auto _ : state) {
    convertToMono8(raw.data(), raw.size(), kFourccGrey, w, h, 0, &out);
    benchmark::DoNotOptimize(out.data);
  }
}
BENCHMARK(BM_GreyToMono8);

// VIDIOC_DQBUF, YUYV->mono8 into the caller's buffer, VIDIOC_QBUF, drop accounting: the whole
// per-frame work of V4l2Capture::grab (the fake's ioctls cost next to nothing).
static void BM_V4l2GrabCycle(benchmark::State& state) {
  auto dev = std::make_shared<testing::FakeV4l2Device>();
  dev->fill_frames = false;
  V4l2Capture cap(CaptureParams{}, dev);
  cap.start();
  cv::Mat image(240, 320, CV_8UC1);
  FrameInfo info;
  double t = 100.0;
  for (auto _ : state) {
    dev->produce(t += 0.01);
    if (cap.grab(0.0, &image, &info).status != GrabStatus::kFrame) {
      state.SkipWithError("grab failed");
      break;
    }
    benchmark::DoNotOptimize(image.data);
  }
}
BENCHMARK(BM_V4l2GrabCycle);

// Grabs 320x240 frames of the footage at path, played in a loop, as fast as they decode.
static void grabLooping(benchmark::State& state, const std::string& path) {
  FileSourceParams p;
  p.path = path;
  p.loop = true;
  FileFrameSource src(p);
  src.start();
  cv::Mat image(240, 320, CV_8UC1);
  FrameInfo info;
  for (auto _ : state) {
    src.grab(0.0, &image, &info);
    benchmark::DoNotOptimize(image.data);
  }
  src.stop();
}

static void BM_FileSourcePgmSequence(benchmark::State& state) {
  grabLooping(state, sourceDir() + "/test/data/camera/image.%04d.pgm");
}
BENCHMARK(BM_FileSourcePgmSequence);

static void BM_FileSourceMjpegVideo(benchmark::State& state) {
  const std::string path = "/tmp/pole_quad_bench_camera_" + std::to_string(::getpid()) + ".avi";
  {
    cv::VideoWriter w(path, cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'),
                      100.0, cv::Size(320, 240), true);
    for (int k = 0; k < 50; ++k) {
      cv::Mat bgr(240, 320, CV_8UC3, cv::Scalar(150, 150, 150));
      bgr.colRange(140 + k, 174 + k).setTo(cv::Scalar(40, 40, 40));
      w.write(bgr);
    }
  }
  grabLooping(state, path);
  ::unlink(path.c_str());
}
BENCHMARK(BM_FileSourceMjpegVideo);

static void BM_ClockOffsetAddSample(benchmark::State& state) {
  ClockOffsetEstimator est(64);
  double mono = 1000.0;
  for (auto _ : state) {
    mono += 0.01;
    est.addSample(mono, mono + 1.7e9, mono + 1e-5 * ((static_cast<int>(mono * 100) % 7) + 1));
    benchmark::DoNotOptimize(est.offsetS());
  }
}
BENCHMARK(BM_ClockOffsetAddSample);

BENCHMARK_MAIN();
