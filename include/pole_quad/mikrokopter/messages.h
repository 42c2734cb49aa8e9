// Payloads of the MikroKopter commands the link uses, packed little-endian as the FlightCtrl
// firmware lays them out: 'b' ExternControl (the paper's attitude/thrust commands), 'd'/'D'
// debug request and debug frame (the 70 Hz IMU data of Sec. VI-A), 'v'/'V' version, 'a'/'A'
// analog labels, 'B' ExternControl confirm.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace pole_quad {
namespace mikrokopter {

// Command characters.
namespace cmd {
constexpr char kExternControl = 'b';         // PC -> FC, ExternControl
constexpr char kExternControlConfirm = 'B';  // FC -> PC, u8 frame number
constexpr char kDebugRequest = 'd';          // PC -> FC, u8 interval [10 ms], 0 stops
constexpr char kDebug = 'D';                 // FC -> PC, DebugOut
constexpr char kVersionRequest = 'v';        // PC -> FC, no payload
constexpr char kVersion = 'V';               // FC -> PC, VersionInfo
constexpr char kLabelRequest = 'a';          // PC -> FC, u8 index
constexpr char kLabel = 'A';                 // FC -> PC, u8 index + char[16]
}  // namespace cmd

// Commands a PC receives from a FlightCtrl, and those a FlightCtrl receives from a PC.
constexpr const char* kCommandsFromFlightCtrl = "BDVA";
constexpr const char* kCommandsToFlightCtrl = "bdva";

struct ExternControl {
  static constexpr std::size_t kSize = 11;
  static constexpr uint8_t kConfigValid = 0x01;
  uint8_t digital[2] = {0, 0};
  uint8_t remote_buttons = 0;
  int8_t nick = 0;  // pitch command [stick units / STICK_GAIN]
  int8_t roll = 0;
  int8_t yaw = 0;
  uint8_t gas = 0;
  int8_t height = 0;
  uint8_t free = 0;
  uint8_t frame = 0;   // non-zero asks the FC for a 'B' confirm carrying it
  uint8_t config = 0;  // bit 0: the FC uses these values (0 hands back to the RC pilot)

  bool valid() const { return (config & kConfigValid) != 0; }
  std::vector<uint8_t> pack() const;
  // False when fewer than kSize bytes; extra (pad) bytes are ignored.
  static bool unpack(const std::vector<uint8_t>& bytes, ExternControl& out);
};

struct DebugOut {
  static constexpr std::size_t kSize = 66;
  static constexpr std::size_t kAnalogCount = 32;
  uint8_t status[2] = {0, 0};
  std::array<int16_t, kAnalogCount> analog{};

  std::vector<uint8_t> pack() const;
  static bool unpack(const std::vector<uint8_t>& bytes, DebugOut& out);
};

// Version reply of FC 0.7x/0.8x: SW major/minor, protocol major/minor, SW patch and five
// reserved bytes (hardware error flags on later firmware).
struct VersionInfo {
  static constexpr std::size_t kSize = 10;
  uint8_t sw_major = 0;
  uint8_t sw_minor = 0;
  uint8_t proto_major = 0;
  uint8_t proto_minor = 0;
  uint8_t sw_patch = 0;
  uint8_t reserved[5] = {0, 0, 0, 0, 0};

  std::string toString() const;  // e.g. "0.84c (protocol 11.0)"
  std::vector<uint8_t> pack() const;
  static bool unpack(const std::vector<uint8_t>& bytes, VersionInfo& out);
};

struct AnalogLabel {
  static constexpr std::size_t kSize = 17;
  static constexpr std::size_t kLabelChars = 16;
  uint8_t index = 0;
  std::string label;  // trailing spaces and NULs stripped

  std::vector<uint8_t> pack() const;  // label padded with spaces to 16 chars
  static bool unpack(const std::vector<uint8_t>& bytes, AnalogLabel& out);
};

}  // namespace mikrokopter
}  // namespace pole_quad
