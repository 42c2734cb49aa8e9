#include <array>

#include "pole_quad/mikrokopter/frame_codec.h"
#include "pole_quad/util/enum_name.h"

namespace pole_quad {
namespace mikrokopter {

// The codec is hand-written: it is a few lines of bit shuffling, and MikroKopter's base64
// variant ('=' offset, no alphabet, always full groups) is not what base64 libraries speak.

const char* frameErrorName(FrameError e) {
  static constexpr std::array kNames = {"none",       "too_short",     "no_start",   "bad_crc",
                                        "bad_length", "bad_character", "bad_address"};
  static_assert(kNames.size() == util::enumCount(FrameError::kBadAddress), "a name per enumerator");
  return util::enumName(e, kNames);
}

void encodePayload(const uint8_t* data, std::size_t n, std::string& out) {
  out.reserve(out.size() + encodedPayloadChars(n));
  for (std::size_t i = 0; i < n; i += 3) {
    const uint8_t a = data[i];
    const uint8_t b = i + 1 < n ? data[i + 1] : 0;
    const uint8_t c = i + 2 < n ? data[i + 2] : 0;
    out.push_back(static_cast<char>(kCharBase + (a >> 2)));
    out.push_back(static_cast<char>(kCharBase + (((a & 0x03) << 4) | (b >> 4))));
    out.push_back(static_cast<char>(kCharBase + (((b & 0x0f) << 2) | (c >> 6))));
    out.push_back(static_cast<char>(kCharBase + (c & 0x3f)));
  }
}

namespace {
inline bool sixBits(char ch, uint8_t& v) {
  const int x = static_cast<unsigned char>(ch) - kCharBase;
  if (x < 0 || x > 63) return false;
  v = static_cast<uint8_t>(x);
  return true;
}
}  // namespace

FrameError decodePayload(const char* chars, std::size_t n, std::vector<uint8_t>& out) {
  out.clear();
  if (n % 4 != 0) return FrameError::kBadLength;
  out.reserve(3 * (n / 4));
  for (std::size_t i = 0; i < n; i += 4) {
    uint8_t s[4];
    for (int k = 0; k < 4; ++k) {
      if (!sixBits(chars[i + k], s[k])) {
        out.clear();
        return FrameError::kBadCharacter;
      }
    }
    out.push_back(static_cast<uint8_t>((s[0] << 2) | (s[1] >> 4)));
    out.push_back(static_cast<uint8_t>(((s[1] & 0x0f) << 4) | (s[2] >> 2)));
    out.push_back(static_cast<uint8_t>(((s[2] & 0x03) << 6) | s[3]));
  }
  return FrameError::kNone;
}

uint16_t frameCrc(const char* data, std::size_t n) {
  unsigned sum = 0;
  for (std::size_t i = 0; i < n; ++i) sum += static_cast<unsigned char>(data[i]);
  return static_cast<uint16_t>(sum % 4096u);
}

std::string encodeFrame(uint8_t address, char command, const uint8_t* data, std::size_t n) {
  std::string f;
  f.reserve(frameBytes(n));
  f.push_back(kFrameStart);
  f.push_back(static_cast<char>('a' + address));
  f.push_back(command);
  encodePayload(data, n, f);
  const uint16_t crc = frameCrc(f.data(), f.size());
  f.push_back(static_cast<char>(kCharBase + crc / 64));
  f.push_back(static_cast<char>(kCharBase + crc % 64));
  f.push_back(kFrameEnd);
  return f;
}

std::string encodeFrame(uint8_t address, char command, const std::vector<uint8_t>& payload) {
  return encodeFrame(address, command, payload.data(), payload.size());
}

FrameError decodeFrame(const char* text, std::size_t n, Frame& out) {
  if (n > 0 && text[n - 1] == kFrameEnd) --n;
  if (n < 5) return FrameError::kTooShort;
  if (text[0] != kFrameStart) return FrameError::kNoStart;
  uint8_t hi = 0, lo = 0;
  if (!sixBits(text[n - 2], hi) || !sixBits(text[n - 1], lo)) return FrameError::kBadCrc;
  if (static_cast<uint16_t>(hi * 64 + lo) != frameCrc(text, n - 2)) return FrameError::kBadCrc;
  const char addr = text[1];
  if (addr < 'a' || addr > 'a' + kMaxAddress) return FrameError::kBadAddress;
  const FrameError e = decodePayload(text + 3, n - 5, out.payload);
  if (e != FrameError::kNone) return e;
  out.address = static_cast<uint8_t>(addr - 'a');
  out.command = text[2];
  return FrameError::kNone;
}

FrameError decodeFrame(const std::string& text, Frame& out) {
  return decodeFrame(text.data(), text.size(), out);
}

}  // namespace mikrokopter
}  // namespace pole_quad
