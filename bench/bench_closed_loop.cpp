// Speed of the offline closed loop (issue target: one simulated second, rendering
// included, in <= 20 ms on one core, i.e. >= 50x real time).
#include <benchmark/benchmark.h>

#include "pole_quad/sim/closed_loop_sim.h"

using namespace pole_quad;

namespace {

void BM_ClosedLoopOneSecond(benchmark::State& state, sim::VisionMode mode) {
  sim::ClosedLoopConfig c;
  c.vision = mode;
  c.duration_s = 1.0;
  c.metrics_start_s = 0.0;
  std::uint32_t seed = 1;
  for (auto _ : state) benchmark::DoNotOptimize(sim::runClosedLoop(c, seed++));
  state.counters["x_real_time"] =
      benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK_CAPTURE(BM_ClosedLoopOneSecond, rendered, sim::VisionMode::kRendered)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ClosedLoopOneSecond, perturbed_lines, sim::VisionMode::kPerturbedLines)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
