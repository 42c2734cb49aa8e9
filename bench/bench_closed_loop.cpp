// Speed of the offline closed loop (issue target: >= 50x real time on one core, a 60 s
// flight in <= 1.2 s, rendering included). A 10 s flight per iteration amortises the
// start-up (background panorama, bootstrap) the way a real run does.
#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>

#include "pole_quad/sim/closed_loop_sim.h"

using namespace pole_quad;

namespace {

void BM_ClosedLoopTenSeconds(benchmark::State& state, sim::VisionMode mode) {
  sim::ClosedLoopConfig c;
  c.vision = mode;
  c.duration_s = 10.0;
  c.metrics_start_s = 0.0;
  // One core, as the target says: OpenCV's own worker threads would add overhead here.
  cv::setNumThreads(1);
  std::uint32_t seed = 1;
  for (auto _ : state) benchmark::DoNotOptimize(sim::runClosedLoop(c, seed++));
  state.counters["x_real_time"] =
      benchmark::Counter(c.duration_s, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK_CAPTURE(BM_ClosedLoopTenSeconds, rendered, sim::VisionMode::kRendered)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ClosedLoopTenSeconds, perturbed_lines, sim::VisionMode::kPerturbedLines)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
