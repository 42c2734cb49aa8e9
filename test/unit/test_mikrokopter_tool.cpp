// mk_tool: encode/decode on the command line (hand-computed frames, errors), and monitor on a
// real pseudo-terminal: frames with CRs survive (raw mode), each rejection printed with its
// reason, and the final counts.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "pole_quad/mikrokopter/frame_codec.h"
#include "pole_quad/mikrokopter/messages.h"

namespace {
const std::string kTool = std::string(POLE_QUAD_TOOL_DIR) + "/mk_tool";

// Runs a command; returns its stdout and sets rc to its exit status.
std::string run(const std::string& cmd, int& rc) {
  std::string out;
  FILE* p = ::popen((cmd + " 2>/dev/null").c_str(), "r");
  if (!p) return out;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof(buf), p)) > 0) out.append(buf, n);
  const int status = ::pclose(p);
  rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}
}  // namespace

TEST(MikroKopterTool, EncodeAndDecode) {
  int rc = -1;
  EXPECT_EQ(run(kTool + " encode 1 v", rc), "#bv@x\\r\n");
  EXPECT_EQ(rc, 0);
  EXPECT_EQ(run(kTool + " encode 1 d 01", rc), "#bd=M==Dj\\r\n");
  EXPECT_EQ(run(kTool + " decode '#bd=M==Dj\\r'", rc), "address=1 command=d payload=010000\n");
  EXPECT_EQ(rc, 0);
  // Round trip through both commands.
  const std::string f = run(kTool + " encode 2 b 0102030405060708090a0b", rc);
  EXPECT_EQ(run(kTool + " decode '" + f.substr(0, f.size() - 1) + "'", rc),
            "address=2 command=b payload=0102030405060708090a0b00\n");
}

TEST(MikroKopterTool, BadInputsGiveTheirExitStatus) {
  int rc = -1;
  run(kTool + " decode '#bd=M==Dk\\r'", rc);  // bad CRC
  EXPECT_EQ(rc, 1);
  run(kTool + " encode 1 d 0", rc);  // odd number of hex digits
  EXPECT_EQ(rc, 2);
  run(kTool + " encode 99 d 01", rc);  // address out of range
  EXPECT_EQ(rc, 2);
  run(kTool + " frobnicate", rc);
  EXPECT_EQ(rc, 2);
  run(kTool + " monitor --device /dev/pole_quad_no_such_tty --duration 0.1", rc);
  EXPECT_EQ(rc, 3);
}

TEST(MikroKopterTool, MonitorOnAPseudoTerminal) {
  namespace mk = pole_quad::mikrokopter;
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY);
  ASSERT_GE(master, 0);
  ASSERT_EQ(::grantpt(master), 0);
  ASSERT_EQ(::unlockpt(master), 0);
  const std::string slave = ::ptsname(master);
  std::thread writer([&] {
    // Give the monitor time to open the slave and set raw mode.
    std::this_thread::sleep_for(std::chrono::milliseconds(700));
    mk::DebugOut d;
    d.analog[9] = 118;  // 11.8 V
    std::string s = mk::encodeFrame(1, 'D', d.pack());
    std::string bad = s;
    bad[bad.size() - 2] = bad[bad.size() - 2] == '=' ? '>' : '=';
    s += "xyz" + bad + mk::encodeFrame(1, 'V', mk::VersionInfo{0, 84, 11, 0, 2, {}}.pack());
    ssize_t w = ::write(master, s.data(), s.size());
    (void)w;
  });
  int rc = -1;
  const std::string out = run(kTool + " monitor --device " + slave + " --duration 1.5", rc);
  writer.join();
  ::close(master);
  EXPECT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("command=D"), std::string::npos) << out;
  EXPECT_NE(out.find("voltage 11.8 V"), std::string::npos) << out;
  EXPECT_NE(out.find("rejected garbage: 3 bytes"), std::string::npos) << out;
  EXPECT_NE(out.find("rejected bad_crc: #bD"), std::string::npos) << out;
  EXPECT_NE(out.find("[version 0.84c (protocol 11.0)]"), std::string::npos) << out;
  EXPECT_NE(out.find("frames 2, bytes "), std::string::npos) << out;
}
