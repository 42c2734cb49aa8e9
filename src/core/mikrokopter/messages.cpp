#include "pole_quad/mikrokopter/messages.h"

#include <cstdio>

namespace pole_quad {
namespace mikrokopter {

std::vector<uint8_t> ExternControl::pack() const {
  return {digital[0],
          digital[1],
          remote_buttons,
          static_cast<uint8_t>(nick),
          static_cast<uint8_t>(roll),
          static_cast<uint8_t>(yaw),
          gas,
          static_cast<uint8_t>(height),
          free,
          frame,
          config};
}

bool ExternControl::unpack(const std::vector<uint8_t>& b, ExternControl& out) {
  if (b.size() < kSize) return false;
  out.digital[0] = b[0];
  out.digital[1] = b[1];
  out.remote_buttons = b[2];
  out.nick = static_cast<int8_t>(b[3]);
  out.roll = static_cast<int8_t>(b[4]);
  out.yaw = static_cast<int8_t>(b[5]);
  out.gas = b[6];
  out.height = static_cast<int8_t>(b[7]);
  out.free = b[8];
  out.frame = b[9];
  out.config = b[10];
  return true;
}

std::vector<uint8_t> DebugOut::pack() const {
  std::vector<uint8_t> b(kSize);
  b[0] = status[0];
  b[1] = status[1];
  for (std::size_t i = 0; i < kAnalogCount; ++i) {
    const uint16_t v = static_cast<uint16_t>(analog[i]);
    b[2 + 2 * i] = static_cast<uint8_t>(v & 0xff);
    b[3 + 2 * i] = static_cast<uint8_t>(v >> 8);
  }
  return b;
}

bool DebugOut::unpack(const std::vector<uint8_t>& b, DebugOut& out) {
  if (b.size() < kSize) return false;
  out.status[0] = b[0];
  out.status[1] = b[1];
  for (std::size_t i = 0; i < kAnalogCount; ++i) {
    out.analog[i] = static_cast<int16_t>(static_cast<uint16_t>(b[2 + 2 * i]) |
                                         (static_cast<uint16_t>(b[3 + 2 * i]) << 8));
  }
  return true;
}

std::string VersionInfo::toString() const {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%u.%02u%c (protocol %u.%u)", sw_major, sw_minor,
                static_cast<char>('a' + (sw_patch % 26)), proto_major, proto_minor);
  return buf;
}

std::vector<uint8_t> VersionInfo::pack() const {
  return {sw_major,    sw_minor,    proto_major, proto_minor, sw_patch,
          reserved[0], reserved[1], reserved[2], reserved[3], reserved[4]};
}

bool VersionInfo::unpack(const std::vector<uint8_t>& b, VersionInfo& out) {
  if (b.size() < kSize) return false;
  out.sw_major = b[0];
  out.sw_minor = b[1];
  out.proto_major = b[2];
  out.proto_minor = b[3];
  out.sw_patch = b[4];
  for (int i = 0; i < 5; ++i) out.reserved[i] = b[5 + i];
  return true;
}

std::vector<uint8_t> AnalogLabel::pack() const {
  std::vector<uint8_t> b(kSize, ' ');
  b[0] = index;
  for (std::size_t i = 0; i < kLabelChars && i < label.size(); ++i) {
    b[1 + i] = static_cast<uint8_t>(label[i]);
  }
  return b;
}

bool AnalogLabel::unpack(const std::vector<uint8_t>& b, AnalogLabel& out) {
  if (b.size() < kSize) return false;
  out.index = b[0];
  out.label.clear();
  for (std::size_t i = 0; i < kLabelChars; ++i) {
    const char c = static_cast<char>(b[1 + i]);
    if (c == '\0') break;
    // Non-printable characters would garble a log line; show them as '?'.
    out.label.push_back((c >= 0x20 && c < 0x7f) ? c : '?');
  }
  while (!out.label.empty() && out.label.back() == ' ') out.label.pop_back();
  return true;
}

}  // namespace mikrokopter
}  // namespace pole_quad
