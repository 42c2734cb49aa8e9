// Resynchronising decoder of a MikroKopter byte stream (frame format in frame_codec.h): finds
// frames between '#' and '\r' in arbitrarily chunked input, and counts every rejection by
// reason so that a link's health is visible. Never reads past the bytes it is given and never
// buffers more than max_frame_bytes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>

#include "pole_quad/mikrokopter/frame_codec.h"

namespace pole_quad {
namespace mikrokopter {

enum class Rejection {
  kGarbage = 0,     // a byte outside any frame (counted per byte)
  kTruncated,       // a frame cut short by the next '#' before its '\r'
  kOversize,        // more than max_frame_bytes without '\r' (the rest up to '#'/'\r' dropped)
  kBadCrc,          // CRC characters do not match
  kMalformed,       // too short, payload length not a multiple of 4, bad character or address
  kUnknownCommand,  // well-formed frame with a command this receiver does not accept
};
constexpr int kRejectionCount = 6;
const char* rejectionName(Rejection r);

struct StreamDecoderStats {
  uint64_t frames = 0;  // valid frames delivered
  uint64_t bytes = 0;   // bytes fed
  uint64_t rejected[kRejectionCount] = {0, 0, 0, 0, 0, 0};
  uint64_t count(Rejection r) const { return rejected[static_cast<int>(r)]; }
  uint64_t totalRejectedFrames() const;  // everything but garbage bytes
};

struct StreamDecoderParams {
  // Largest frame accepted, '#' and '\r' included [bytes]. A debug frame is 94 bytes; the
  // FlightCtrl's own receive buffer is 150 bytes.
  std::size_t max_frame_bytes = 160;
  // Commands accepted (others are counted as kUnknownCommand); empty accepts every command.
  std::string accepted_commands = "BDVA";
};

class StreamDecoder {
 public:
  using FrameHandler = std::function<void(const Frame& frame, std::size_t frame_bytes)>;
  // text: the rejected bytes of the frame (empty for garbage).
  using RejectionHandler = std::function<void(Rejection why, const std::string& text)>;

  explicit StreamDecoder(const StreamDecoderParams& params = StreamDecoderParams());

  void setFrameHandler(FrameHandler h) { on_frame_ = std::move(h); }
  void setRejectionHandler(RejectionHandler h) { on_reject_ = std::move(h); }

  // Consumes data[0..n); calls the frame handler for each complete valid frame.
  void feed(const uint8_t* data, std::size_t n);
  void feed(const std::string& s) { feed(reinterpret_cast<const uint8_t*>(s.data()), s.size()); }
  // Forgets a partial frame (e.g. after the port was reopened); it is counted as truncated.
  void reset();

  // Inside a handler: bytes of the current feed() after the frame's final '\r'. They arrived
  // after the frame, which lets a receiver date a frame within a chunk read at once.
  std::size_t bytesAfterCurrent() const { return feed_remaining_; }

  const StreamDecoderStats& stats() const { return stats_; }
  bool inFrame() const { return state_ == State::kInFrame; }

 private:
  enum class State { kIdle, kInFrame, kDiscarding };
  void reject(Rejection why, const std::string& text);
  void finishFrame();

  StreamDecoderParams params_;
  bool accepted_[256];
  State state_ = State::kIdle;
  std::string buf_;
  Frame frame_;
  StreamDecoderStats stats_;
  std::size_t feed_remaining_ = 0;
  FrameHandler on_frame_;
  RejectionHandler on_reject_;
};

}  // namespace mikrokopter
}  // namespace pole_quad
