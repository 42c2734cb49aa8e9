// Speed of the MikroKopter codec: encoding a debug frame and an ExternControl frame, and
// decoding a stream of debug frames (the bridge's per-byte work at 61 frames/s).
#include <benchmark/benchmark.h>

#include <string>

#include "pole_quad/mikrokopter/frame_codec.h"
#include "pole_quad/mikrokopter/messages.h"
#include "pole_quad/mikrokopter/stream_decoder.h"

namespace mk = pole_quad::mikrokopter;

static void BM_EncodeDebugFrame(benchmark::State& state) {
  mk::DebugOut d;
  for (std::size_t i = 0; i < d.analog.size(); ++i) d.analog[i] = static_cast<int16_t>(i * 77);
  for (auto _ : state) {
    std::string f = mk::encodeFrame(mk::kFlightCtrl, mk::cmd::kDebug, d.pack());
    benchmark::DoNotOptimize(f);
  }
  state.SetBytesProcessed(state.iterations() * 94);
}
BENCHMARK(BM_EncodeDebugFrame);

static void BM_EncodeExternControl(benchmark::State& state) {
  mk::ExternControl e;
  e.nick = 12;
  e.config = 1;
  for (auto _ : state) {
    std::string f = mk::encodeFrame(mk::kFlightCtrl, mk::cmd::kExternControl, e.pack());
    benchmark::DoNotOptimize(f);
  }
}
BENCHMARK(BM_EncodeExternControl);

static void BM_DecodeDebugStream(benchmark::State& state) {
  mk::DebugOut d;
  std::string stream;
  for (int i = 0; i < 100; ++i) {
    d.analog[0] = static_cast<int16_t>(i);
    stream += mk::encodeFrame(mk::kFlightCtrl, mk::cmd::kDebug, d.pack());
  }
  mk::StreamDecoder dec;
  int64_t sum = 0;
  dec.setFrameHandler([&](const mk::Frame& f, std::size_t) {
    mk::DebugOut o;
    mk::DebugOut::unpack(f.payload, o);
    sum += o.analog[0];
  });
  for (auto _ : state) {
    dec.feed(stream);
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * 100);  // frames
  state.SetBytesProcessed(state.iterations() * static_cast<int64_t>(stream.size()));
}
BENCHMARK(BM_DecodeDebugStream);

BENCHMARK_MAIN();
