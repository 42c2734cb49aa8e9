// libFuzzer target for the MikroKopter stream decoder and frame codec (make fuzz-mk). Feeds
// the input in chunks whose sizes come from the input itself, and checks the decoder's
// invariants: every byte is accounted for, every delivered frame re-encodes to a frame that
// decodes to the same content, nothing is read past the given bytes (ASan).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "pole_quad/mikrokopter/frame_codec.h"
#include "pole_quad/mikrokopter/messages.h"
#include "pole_quad/mikrokopter/stream_decoder.h"

namespace mk = pole_quad::mikrokopter;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  mk::StreamDecoderParams p;
  p.accepted_commands = size > 0 && (data[0] & 1) ? "" : "BDVA";
  p.max_frame_bytes = 32 + (size > 1 ? data[1] : 128);
  mk::StreamDecoder d(p);
  uint64_t delivered = 0;
  d.setFrameHandler([&](const mk::Frame& f, std::size_t n) {
    ++delivered;
    if (n > p.max_frame_bytes) std::abort();
    if (f.payload.size() % 3 != 0) std::abort();
    mk::Frame g;
    if (mk::decodeFrame(mk::encodeFrame(f.address, f.command, f.payload), g) !=
            mk::FrameError::kNone ||
        g.payload != f.payload || g.command != f.command || g.address != f.address) {
      std::abort();
    }
    mk::DebugOut dbg;
    mk::ExternControl ec;
    mk::AnalogLabel lbl;
    mk::DebugOut::unpack(f.payload, dbg);
    mk::ExternControl::unpack(f.payload, ec);
    mk::AnalogLabel::unpack(f.payload, lbl);
  });
  // Chunk sizes from the input: exercise frames split across feeds.
  std::size_t i = 0;
  while (i < size) {
    const std::size_t chunk = 1 + data[i] % 97;
    const std::size_t n = chunk < size - i ? chunk : size - i;
    std::vector<uint8_t> piece(data + i, data + i + n);  // exact-size heap copy for ASan
    d.feed(piece.data(), piece.size());
    i += n;
  }
  const mk::StreamDecoderStats& s = d.stats();
  if (s.frames != delivered || s.bytes != size) std::abort();
  if (s.frames + s.count(mk::Rejection::kGarbage) > size) std::abort();
  // One-shot decode of the whole input must never crash either.
  mk::Frame f;
  mk::decodeFrame(reinterpret_cast<const char*>(data), size, f);
  return 0;
}
