// Vision benchmarks: tracker update for both lines (ours and ViSP's vpMeLine on the same
// frames), the Hough bootstrap on a full frame, and rendering one frame. Frames are the
// paper's sinusoidal motion in the cluttered scene with sigma = 3 grey noise.
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "pole_quad/sim/fast_motion.h"
#include "pole_quad/sim/pole_renderer.h"
#include "pole_quad/sim/render_motion.h"
#include "pole_quad/vision/line_tracker.h"
#include "pole_quad/vision/pole_bootstrap.h"

using namespace pole_quad;

namespace {
const std::vector<cv::Mat>& frames() {
  static std::vector<cv::Mat> f = [] {
    const geometry::CameraIntrinsics cam;
    sim::PoleRenderer r(cam, geometry::PoleParams(), sim::RenderParams(), 1);
    const sim::SinusoidalMotion m;
    std::mt19937 rng(7);
    std::vector<cv::Mat> out;
    for (int k = 0; k < 500; ++k) {
      const auto q = m.at(0.01 * k);
      sim::RenderedFrame fr;
      r.render(sim::PoleRenderer::cameraPoseFromVehicle(q.x_m, q.y_m, q.z_m, q.roll_rad,
                                                        q.pitch_rad, q.yaw_rad),
               rng, &fr);
      out.push_back(fr.image);
    }
    return out;
  }();
  return f;
}

void trackerUpdate(benchmark::State& state, vision::TrackerBackend backend) {
  vision::VisionParams vp;
  vp.backend = backend;
  vision::LineTracker t(vp, geometry::CameraIntrinsics(), 0.15);
  const auto& f = frames();
  t.update(f[0]);  // bootstrap outside the timed loop
  size_t k = 1;
  std::int64_t lost = 0;
  for (auto _ : state) {
    const auto r = t.update(f[k]);
    lost += !r.valid();
    // At the end of the sequence, restart it with a new bootstrap (outside the norm).
    k = (k + 1) % f.size();
    if (k == 0) {
      t.reset();
      t.update(f[0]);
      k = 1;
    }
  }
  state.counters["lost"] = static_cast<double>(lost);
}
}  // namespace

static void BM_TrackerUpdateBothLines_Ransac(benchmark::State& s) {
  trackerUpdate(s, vision::TrackerBackend::kRansac);
}
BENCHMARK(BM_TrackerUpdateBothLines_Ransac)->Unit(benchmark::kMicrosecond);

#ifdef POLE_QUAD_HAVE_VISP
static void BM_TrackerUpdateBothLines_Visp(benchmark::State& s) {
  trackerUpdate(s, vision::TrackerBackend::kVisp);
}
BENCHMARK(BM_TrackerUpdateBothLines_Visp)->Unit(benchmark::kMicrosecond);
#endif

// The fast-motion footage (sim/fast_motion.h), 400 frames a scenario at 320x240: the mean
// over all frames, the first frame's bootstrap and every in-frame recovery included.
namespace {
const std::vector<cv::Mat>& fastFrames(sim::FastScenario s) {
  static std::vector<std::vector<cv::Mat>> all(sim::kFastScenarioCount);
  std::vector<cv::Mat>& f = all[static_cast<int>(s)];
  if (f.empty()) {
    const sim::FastMotionSequence seq(s, 1);
    std::mt19937 rng(7);
    for (int k = 0; k < 400; ++k) {
      sim::RenderedFrame fr;
      seq.frame(k, rng, &fr);
      f.push_back(fr.image);
    }
  }
  return f;
}

void fastMotion(benchmark::State& state, sim::FastScenario s) {
  const auto& f = fastFrames(s);
  auto t = std::make_unique<vision::LineTracker>(vision::VisionParams(),
                                                 geometry::CameraIntrinsics(), 0.15);
  size_t k = 0;
  std::int64_t lost = 0, frames = 0;
  double wide = 0, band = 0, full = 0;
  for (auto _ : state) {
    lost += !t->update(f[k]).valid();
    ++frames;
    if (++k == f.size()) {
      // Restart the sequence: the next frame is a bootstrap, timed like the rest.
      k = 0;
      state.PauseTiming();
      const auto c = t->counters();
      wide += static_cast<double>(c.recovered_wide_search);
      band += static_cast<double>(c.recovered_band_bootstrap);
      full += static_cast<double>(c.recovered_full_bootstrap);
      t = std::make_unique<vision::LineTracker>(vision::VisionParams(),
                                                geometry::CameraIntrinsics(), 0.15);
      state.ResumeTiming();
    }
  }
  state.counters["lost"] = static_cast<double>(lost);
  state.counters["frames"] = static_cast<double>(frames);
  // Recoveries of the completed passes over the sequence.
  state.counters["wide"] = wide;
  state.counters["band"] = band;
  state.counters["full"] = full;
}
}  // namespace

BENCHMARK_CAPTURE(fastMotion, pan, sim::FastScenario::kPan)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(fastMotion, roll, sim::FastScenario::kRoll)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(fastMotion, blur, sim::FastScenario::kBlur)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(fastMotion, low_contrast, sim::FastScenario::kLowContrast)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(fastMotion, occluded_edge, sim::FastScenario::kOccludedEdge)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(fastMotion, start_stop, sim::FastScenario::kStartStop)
    ->Unit(benchmark::kMicrosecond);

static void BM_BootstrapFullFrame(benchmark::State& state) {
  vision::PoleBootstrap b(vision::BootstrapParams(), geometry::CameraIntrinsics(), 0.15);
  const auto& f = frames();
  size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(b.detect(f[k]));
    k = (k + 7) % f.size();
  }
}
BENCHMARK(BM_BootstrapFullFrame)->Unit(benchmark::kMicrosecond);

static void BM_RenderOneFrame(benchmark::State& state, bool fast_background) {
  const geometry::CameraIntrinsics cam;
  sim::RenderParams params;
  params.fast_background = fast_background;
  sim::PoleRenderer r(cam, geometry::PoleParams(), params, 1);
  const sim::SinusoidalMotion m;
  std::mt19937 rng(1);
  sim::RenderedFrame f;
  int k = 0;
  for (auto _ : state) {
    const auto q = m.at(0.01 * (k++ % 1000));
    r.render(sim::PoleRenderer::cameraPoseFromVehicle(q.x_m, q.y_m, q.z_m, q.roll_rad, q.pitch_rad,
                                                      q.yaw_rad),
             rng, &f);
    benchmark::DoNotOptimize(f.image.data);
  }
}
BENCHMARK_CAPTURE(BM_RenderOneFrame, bilinear_background, false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_RenderOneFrame, fast_background, true)->Unit(benchmark::kMicrosecond);

// A tracking frame of the closed-loop simulator: fast background, drawn only in the columns
// the tracker will search (LineTracker::nextSearchColumns on the pole's own lines, +-12 px).
static void BM_RenderSearchBand(benchmark::State& state) {
  const geometry::CameraIntrinsics cam;
  sim::RenderParams params;
  params.fast_background = true;
  sim::PoleRenderer r(cam, geometry::PoleParams(), params, 1);
  const sim::SinusoidalMotion m;
  std::mt19937 rng(1);
  sim::RenderedFrame f;
  vision::LineTracker tracker(vision::VisionParams(), cam, 0.15);
  int k = 0;
  for (auto _ : state) {
    const auto q = m.at(0.01 * (k++ % 1000));
    const auto pose = sim::PoleRenderer::cameraPoseFromVehicle(q.x_m, q.y_m, q.z_m, q.roll_rad,
                                                               q.pitch_rad, q.yaw_rad);
    r.render(pose, pose, rng, &f, tracker.nextSearchColumns());
    state.PauseTiming();
    r.render(pose, rng, &f);  // the whole frame keeps the tracker on the pole
    tracker.update(f.image);
    state.ResumeTiming();
    benchmark::DoNotOptimize(f.image.data);
  }
}
BENCHMARK(BM_RenderSearchBand)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
