// MikroKopter serial frame codec: '#', address 'a'+addr, command char, payload in MikroKopter's
// base64 variant ('=' + 6-bit value, 3 bytes -> 4 chars), two CRC chars (sum of all bytes from
// '#' to the last payload char, mod 4096), '\r'. Not an equation of the paper: the link of
// Sec. VI-A over which the 70 Hz IMU data and the commands travel.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace pole_quad {
namespace mikrokopter {

constexpr char kFrameStart = '#';
constexpr char kFrameEnd = '\r';
constexpr char kCharBase = '=';
// '#', address, command, 2 CRC characters, '\r'.
constexpr std::size_t kFrameOverheadBytes = 6;

// Device addresses (the address character is 'a' + address).
enum Address : uint8_t { kAnyAddress = 0, kFlightCtrl = 1, kNaviCtrl = 2, kMk3Mag = 3 };
constexpr uint8_t kMaxAddress = 25;  // 'a' + 25 = 'z'

struct Frame {
  uint8_t address = 0;
  char command = 0;
  std::vector<uint8_t> payload;  // decoded; 3 * (chars / 4) bytes, pad bytes included
};

enum class FrameError {
  kNone = 0,
  kTooShort,      // fewer characters than '#', address, command and two CRC characters
  kNoStart,       // first character is not '#'
  kBadCrc,        // the two CRC characters do not match the sum
  kBadLength,     // payload characters not a multiple of 4
  kBadCharacter,  // a payload or CRC character outside '=' .. '=' + 63
  kBadAddress,    // address character outside 'a' .. 'z'
};
const char* frameErrorName(FrameError e);

// Number of characters of the encoded payload for n bytes (always full groups of 4).
inline std::size_t encodedPayloadChars(std::size_t n_bytes) { return 4 * ((n_bytes + 2) / 3); }
// Total frame length in bytes, '\r' included, for a payload of n bytes.
inline std::size_t frameBytes(std::size_t n_bytes) {
  return kFrameOverheadBytes + encodedPayloadChars(n_bytes);
}
// Time the frame occupies the wire at 8N1 (10 bits per byte) [s].
inline double wireTimeS(std::size_t n_frame_bytes, int baud) {
  return baud > 0 ? 10.0 * static_cast<double>(n_frame_bytes) / baud : 0.0;
}

// Appends the base64-variant encoding of data[0..n) to out (missing bytes of the last group
// are taken as 0).
void encodePayload(const uint8_t* data, std::size_t n, std::string& out);
// Decodes chars[0..n) (n a multiple of 4, every char in '=' .. '=' + 63) into out (replaced).
// Returns kNone, kBadLength or kBadCharacter; out is empty on error.
FrameError decodePayload(const char* chars, std::size_t n, std::vector<uint8_t>& out);

// Sum of bytes mod 4096 over data[0..n).
uint16_t frameCrc(const char* data, std::size_t n);

// A complete frame, '\r' included.
std::string encodeFrame(uint8_t address, char command, const uint8_t* data, std::size_t n);
std::string encodeFrame(uint8_t address, char command, const std::vector<uint8_t>& payload);

// Decodes one frame: text from '#' to the last CRC character, with or without the final '\r'.
FrameError decodeFrame(const char* text, std::size_t n, Frame& out);
FrameError decodeFrame(const std::string& text, Frame& out);

}  // namespace mikrokopter
}  // namespace pole_quad
