#include <array>

#include "pole_quad/mikrokopter/stream_decoder.h"
#include "pole_quad/util/enum_name.h"

namespace pole_quad {
namespace mikrokopter {

const char* rejectionName(Rejection r) {
  static constexpr std::array kNames = {"garbage", "truncated", "oversize",
                                        "bad_crc", "malformed", "unknown_command"};
  static_assert(kNames.size() == util::enumCount(Rejection::kUnknownCommand),
                "a name per enumerator");
  return util::enumName(r, kNames);
}

uint64_t StreamDecoderStats::totalRejectedFrames() const {
  uint64_t n = 0;
  for (int i = 1; i < kRejectionCount; ++i) n += rejected[i];
  return n;
}

StreamDecoder::StreamDecoder(const StreamDecoderParams& params) : params_(params) {
  if (params_.max_frame_bytes < kFrameOverheadBytes) params_.max_frame_bytes = kFrameOverheadBytes;
  for (bool& a : accepted_) a = params_.accepted_commands.empty();
  for (char c : params_.accepted_commands) accepted_[static_cast<unsigned char>(c)] = true;
  buf_.reserve(params_.max_frame_bytes);
}

void StreamDecoder::reject(Rejection why, const std::string& text) {
  ++stats_.rejected[static_cast<int>(why)];
  if (on_reject_) on_reject_(why, text);
}

void StreamDecoder::reset() {
  if (state_ == State::kInFrame) reject(Rejection::kTruncated, buf_);
  state_ = State::kIdle;
  buf_.clear();
}

void StreamDecoder::finishFrame() {
  const FrameError e = decodeFrame(buf_.data(), buf_.size(), frame_);
  if (e == FrameError::kBadCrc) {
    reject(Rejection::kBadCrc, buf_);
  } else if (e != FrameError::kNone) {
    reject(Rejection::kMalformed, buf_);
  } else if (!accepted_[static_cast<unsigned char>(frame_.command)]) {
    reject(Rejection::kUnknownCommand, buf_);
  } else {
    ++stats_.frames;
    if (on_frame_) on_frame_(frame_, buf_.size() + 1);
  }
  buf_.clear();
  state_ = State::kIdle;
}

void StreamDecoder::feed(const uint8_t* data, std::size_t n) {
  stats_.bytes += n;
  for (std::size_t i = 0; i < n; ++i) {
    const char c = static_cast<char>(data[i]);
    feed_remaining_ = n - i - 1;
    switch (state_) {
      case State::kIdle:
        if (c == kFrameStart) {
          buf_.assign(1, c);
          state_ = State::kInFrame;
        } else {
          reject(Rejection::kGarbage, std::string());
        }
        break;
      case State::kInFrame:
        if (c == kFrameEnd) {
          finishFrame();
        } else if (c == kFrameStart) {
          reject(Rejection::kTruncated, buf_);
          buf_.assign(1, c);
        } else if (buf_.size() + 1 >= params_.max_frame_bytes) {
          // +1: the '\r' still to come must fit too.
          reject(Rejection::kOversize, buf_);
          buf_.clear();
          state_ = State::kDiscarding;
        } else {
          buf_.push_back(c);
        }
        break;
      case State::kDiscarding:
        if (c == kFrameStart) {
          buf_.assign(1, c);
          state_ = State::kInFrame;
        } else if (c == kFrameEnd) {
          state_ = State::kIdle;
        }
        break;
    }
  }
  feed_remaining_ = 0;
}

}  // namespace mikrokopter
}  // namespace pole_quad
