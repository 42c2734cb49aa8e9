// mk_tool: MikroKopter frames on the command line, and a serial monitor for checking the
// cable on the vehicle.
//   mk_tool encode ADDRESS COMMAND [HEXPAYLOAD]   -> the frame, final CR written as "\r"
//   mk_tool decode FRAME                          -> address=N command=C payload=HEX
//   mk_tool monitor --device DEV [--baud B] [--request-debug N] [--duration S]
//       prints every decoded frame and every rejection (with its reason) as it arrives;
//       --request-debug N asks the FlightCtrl for D frames every N x 10 ms (renewed every 2 s).
// Exit status: 0 success, 1 a frame that does not decode, 2 usage error, 3 device error.
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <boost/asio.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "pole_quad/mikrokopter/flight_ctrl_sample.h"
#include "pole_quad/mikrokopter/frame_codec.h"
#include "pole_quad/mikrokopter/messages.h"
#include "pole_quad/mikrokopter/stream_decoder.h"

namespace mk = pole_quad::mikrokopter;

namespace {

void printUsage(std::FILE* f) {
  std::fprintf(f,
               "usage: mk_tool encode ADDRESS COMMAND [HEXPAYLOAD]\n"
               "       mk_tool decode FRAME\n"
               "       mk_tool monitor --device DEV [--baud B] [--request-debug N] "
               "[--duration S]\n");
}

// A usage error: the usage on stderr, exit status 2.
int usage() {
  printUsage(stderr);
  return 2;
}

bool parseHex(const std::string& s, std::vector<uint8_t>& out) {
  if (s.size() % 2 != 0) return false;
  for (std::size_t i = 0; i < s.size(); i += 2) {
    char* end = nullptr;
    const std::string byte = s.substr(i, 2);
    const long v = std::strtol(byte.c_str(), &end, 16);
    if (end != byte.c_str() + 2) return false;
    out.push_back(static_cast<uint8_t>(v));
  }
  return true;
}

std::string hex(const std::vector<uint8_t>& b) {
  std::string s;
  char buf[3];
  for (uint8_t x : b) {
    std::snprintf(buf, sizeof(buf), "%02x", x);
    s += buf;
  }
  return s;
}

// Printable form of frame text: CR as "\r", other control bytes as \xNN.
std::string printable(const std::string& s) {
  std::string o;
  char buf[8];
  for (unsigned char c : s) {
    if (c == '\r') {
      o += "\\r";
    } else if (c < 0x20 || c >= 0x7f || c == '\\') {
      std::snprintf(buf, sizeof(buf), "\\x%02x", c);
      o += buf;
    } else {
      o.push_back(static_cast<char>(c));
    }
  }
  return o;
}

int encode(int argc, char** argv) {
  if (argc < 4 || argc > 5) return usage();
  char* end = nullptr;
  const long address = std::strtol(argv[2], &end, 10);
  if (*end != '\0' || address < 0 || address > mk::kMaxAddress) {
    std::fprintf(stderr, "mk_tool: ADDRESS must be 0..%d\n", mk::kMaxAddress);
    return 2;
  }
  if (std::strlen(argv[3]) != 1 || argv[3][0] == '#' || argv[3][0] == '\r') {
    std::fprintf(stderr, "mk_tool: COMMAND must be one character (not '#' or CR)\n");
    return 2;
  }
  std::vector<uint8_t> payload;
  if (argc == 5 && !parseHex(argv[4], payload)) {
    std::fprintf(stderr, "mk_tool: HEXPAYLOAD must be an even number of hex digits\n");
    return 2;
  }
  const std::string f = mk::encodeFrame(static_cast<uint8_t>(address), argv[3][0], payload);
  std::printf("%s\n", printable(f).c_str());
  return 0;
}

int decode(int argc, char** argv) {
  if (argc != 3) return usage();
  std::string f = argv[2];
  // Accept the frame as encode prints it (literal "\r"), with a real CR, or without either.
  if (f.size() >= 2 && f.compare(f.size() - 2, 2, "\\r") == 0) f.resize(f.size() - 2);
  mk::Frame out;
  const mk::FrameError e = mk::decodeFrame(f, out);
  if (e != mk::FrameError::kNone) {
    std::fprintf(stderr, "mk_tool: not a valid frame: %s\n", mk::frameErrorName(e));
    return 1;
  }
  std::printf("address=%u command=%c payload=%s\n", out.address, out.command,
              hex(out.payload).c_str());
  return 0;
}

void printFrame(double t, const mk::Frame& f) {
  std::printf("%10.3f frame address=%u command=%c payload=%s", t, f.address, f.command,
              hex(f.payload).c_str());
  mk::DebugOut d;
  mk::VersionInfo v;
  mk::AnalogLabel l;
  if (f.command == mk::cmd::kDebug && mk::DebugOut::unpack(f.payload, d)) {
    const mk::FlightCtrlSample s = mk::sampleFromDebug(d, mk::AnalogMap());
    std::printf("  [FC 0.8x map: roll %.1f deg pitch %.1f deg acc_z %.2f m/s2 voltage %.1f V]",
                s.roll_rad * 57.29578, s.pitch_rad * 57.29578, s.acc_z_mps2, s.voltage_v);
  } else if (f.command == mk::cmd::kVersion && mk::VersionInfo::unpack(f.payload, v)) {
    std::printf("  [version %s]", v.toString().c_str());
  } else if (f.command == mk::cmd::kLabel && mk::AnalogLabel::unpack(f.payload, l)) {
    std::printf("  [label %u '%s']", l.index, l.label.c_str());
  }
  std::printf("\n");
}

int monitor(int argc, char** argv) {
  std::string device;
  int baud = 57600, request_debug = 0;
  double duration = -1.0;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) return usage();
    if (a == "--device") {
      device = argv[++i];
    } else if (a == "--baud") {
      baud = std::atoi(argv[++i]);
    } else if (a == "--request-debug") {
      request_debug = std::atoi(argv[++i]);
    } else if (a == "--duration") {
      duration = std::atof(argv[++i]);
    } else {
      return usage();
    }
  }
  if (device.empty() || baud <= 0 || request_debug < 0 || request_debug > 255) return usage();
  boost::asio::io_context io;
  boost::asio::serial_port port(io);
  boost::system::error_code ec;
  port.open(device, ec);
  if (!ec) port.set_option(boost::asio::serial_port_base::baud_rate(baud), ec);
  if (ec) {
    std::fprintf(stderr, "mk_tool: %s: %s\n", device.c_str(), ec.message().c_str());
    return 3;
  }
  // Raw mode: a cooked tty would turn the frames' CR into LF.
  termios tio;
  if (::tcgetattr(port.native_handle(), &tio) == 0) {
    const speed_t is = cfgetispeed(&tio), os = cfgetospeed(&tio);
    ::cfmakeraw(&tio);
    cfsetispeed(&tio, is);
    cfsetospeed(&tio, os);
    ::tcsetattr(port.native_handle(), TCSANOW, &tio);
  }
  mk::StreamDecoderParams dp;
  dp.accepted_commands = "";  // a monitor shows every well-formed frame, whatever its command
  mk::StreamDecoder decoder(dp);
  const auto t0 = std::chrono::steady_clock::now();
  auto now = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  decoder.setFrameHandler([&](const mk::Frame& f, std::size_t) { printFrame(now(), f); });
  std::size_t garbage_run = 0;
  decoder.setRejectionHandler([&](mk::Rejection r, const std::string& text) {
    if (r == mk::Rejection::kGarbage) {
      ++garbage_run;  // reported as one line per run, not per byte
      return;
    }
    std::printf("%10.3f rejected %s: %s\n", now(), mk::rejectionName(r), printable(text).c_str());
  });
  double next_request = 0.0;
  uint8_t buf[512];
  while (duration < 0 || now() < duration) {
    if (request_debug > 0 && now() >= next_request) {
      const std::string f =
          mk::encodeFrame(mk::kFlightCtrl, mk::cmd::kDebugRequest,
                          std::vector<uint8_t>{static_cast<uint8_t>(request_debug)});
      boost::asio::write(port, boost::asio::buffer(f), ec);
      next_request = now() + 2.0;
    }
    pollfd p{port.native_handle(), POLLIN, 0};
    if (::poll(&p, 1, 100) <= 0) continue;
    const std::size_t n = port.read_some(boost::asio::buffer(buf), ec);
    if (ec) {
      std::fprintf(stderr, "mk_tool: %s: %s\n", device.c_str(), ec.message().c_str());
      return 3;
    }
    garbage_run = 0;
    decoder.feed(buf, n);
    if (garbage_run > 0) {
      std::printf("%10.3f rejected garbage: %zu bytes\n", now(), garbage_run);
    }
    std::fflush(stdout);
  }
  const mk::StreamDecoderStats& s = decoder.stats();
  std::printf("frames %llu, bytes %llu", static_cast<unsigned long long>(s.frames),
              static_cast<unsigned long long>(s.bytes));
  for (int i = 0; i < mk::kRejectionCount; ++i) {
    std::printf(", %s %llu", mk::rejectionName(static_cast<mk::Rejection>(i)),
                static_cast<unsigned long long>(s.rejected[i]));
  }
  std::printf("\n");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // Help is not an error, wherever it is asked for (no frame or option value is "-h").
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "-h") == 0 || std::strcmp(argv[i], "--help") == 0) {
      printUsage(stdout);
      return 0;
    }
  }
  if (argc < 2) return usage();
  const std::string cmd = argv[1];
  if (cmd == "encode") return encode(argc, argv);
  if (cmd == "decode") return decode(argc, argv);
  if (cmd == "monitor") return monitor(argc, argv);
  return usage();
}
