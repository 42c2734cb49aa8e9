// Stream decoder: a stream of valid frames mixed with garbage, truncated frames, bad CRCs,
// oversize and unknown frames decodes every valid frame and counts each rejection exactly,
// however the bytes are chunked; the fuzz seed corpus replays without a crash.
#include <gtest/gtest.h>

#include <dirent.h>

#include <fstream>
#include <iterator>
#include <random>
#include <sstream>

#include "pole_quad/mikrokopter/messages.h"
#include "pole_quad/mikrokopter/stream_decoder.h"

using namespace pole_quad::mikrokopter;

namespace {
std::string debugFrame(int16_t tag) {
  DebugOut d;
  d.analog[0] = tag;
  return encodeFrame(kFlightCtrl, 'D', d.pack());
}

struct Mixed {
  std::string bytes;
  std::vector<int16_t> valid_tags;
  uint64_t garbage = 0, truncated = 0, bad_crc = 0, oversize = 0, malformed = 0, unknown = 0;
};

// Builds a stream of 200 valid D frames with faults between them, counting each fault.
Mixed buildMixed(unsigned seed) {
  Mixed m;
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> kind(0, 9), len(1, 40), byte(0, 255);
  for (int16_t i = 0; i < 200; ++i) {
    switch (kind(rng)) {
      case 0: {  // garbage without '#' and '\r'
        const int n = len(rng);
        for (int k = 0; k < n; ++k) {
          char c;
          do c = static_cast<char>(byte(rng));
          while (c == '#' || c == '\r');
          m.bytes.push_back(c);
        }
        m.garbage += n;
        break;
      }
      case 1: {  // truncated: a frame cut before its '\r', followed by the next '#'
        const std::string f = debugFrame(-1);
        m.bytes += f.substr(0, 1 + len(rng));
        ++m.truncated;
        break;
      }
      case 2: {  // bad CRC
        std::string f = debugFrame(-2);
        f[f.size() - 2] = f[f.size() - 2] == '=' ? '>' : '=';
        m.bytes += f;
        ++m.bad_crc;
        break;
      }
      case 3: {  // oversize: 300 payload characters; the rest up to '\r' is dropped silently
        m.bytes += "#bD" + std::string(300, '=') + "==\r";
        ++m.oversize;
        break;
      }
      case 4: {  // unknown command (valid frame otherwise)
        m.bytes += encodeFrame(kFlightCtrl, 'Q', {1, 2, 3});
        ++m.unknown;
        break;
      }
      case 5: {  // malformed: payload of 5 characters with a correct CRC
        std::string body = "#bD=====";
        const uint16_t crc = frameCrc(body.data(), body.size());
        body.push_back(static_cast<char>('=' + crc / 64));
        body.push_back(static_cast<char>('=' + crc % 64));
        m.bytes += body + "\r";
        ++m.malformed;
        break;
      }
      case 6:  // "\r\n" line endings from a cooked tty: the '\n' is garbage
        m.bytes += debugFrame(i) + "\n";
        m.valid_tags.push_back(i);
        ++m.garbage;
        continue;
      default:
        break;
    }
    m.bytes += debugFrame(i);
    m.valid_tags.push_back(i);
  }
  return m;
}

void expectCounts(const StreamDecoder& d, const Mixed& m) {
  EXPECT_EQ(d.stats().frames, m.valid_tags.size());
  EXPECT_EQ(d.stats().count(Rejection::kGarbage), m.garbage);
  EXPECT_EQ(d.stats().count(Rejection::kTruncated), m.truncated);
  EXPECT_EQ(d.stats().count(Rejection::kBadCrc), m.bad_crc);
  EXPECT_EQ(d.stats().count(Rejection::kOversize), m.oversize);
  EXPECT_EQ(d.stats().count(Rejection::kMalformed), m.malformed);
  EXPECT_EQ(d.stats().count(Rejection::kUnknownCommand), m.unknown);
  EXPECT_EQ(d.stats().bytes, m.bytes.size());
}
}  // namespace

TEST(MikroKopterStreamDecoder, MixedStreamExactCountsInOneChunk) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const Mixed m = buildMixed(seed);
    ASSERT_GT(m.garbage + m.truncated + m.bad_crc + m.oversize + m.malformed + m.unknown, 50u);
    StreamDecoder d;
    std::vector<int16_t> tags;
    d.setFrameHandler([&](const Frame& f, std::size_t n) {
      DebugOut o;
      ASSERT_TRUE(DebugOut::unpack(f.payload, o));
      EXPECT_EQ(n, 94u);
      tags.push_back(o.analog[0]);
    });
    d.feed(m.bytes);
    EXPECT_EQ(tags, m.valid_tags) << "seed " << seed;
    expectCounts(d, m);
  }
}

TEST(MikroKopterStreamDecoder, ChunkingDoesNotMatter) {
  const Mixed m = buildMixed(11);
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> chunk(1, 64);
  StreamDecoder d;
  std::size_t frames = 0;
  d.setFrameHandler([&](const Frame&, std::size_t) { ++frames; });
  for (std::size_t i = 0; i < m.bytes.size();) {
    const std::size_t n = std::min<std::size_t>(chunk(rng), m.bytes.size() - i);
    // Feed from a heap copy of exactly n bytes so that a read past it would be caught by ASan.
    std::vector<uint8_t> piece(m.bytes.begin() + i, m.bytes.begin() + i + n);
    d.feed(piece.data(), piece.size());
    i += n;
  }
  EXPECT_EQ(frames, m.valid_tags.size());
  expectCounts(d, m);
}

TEST(MikroKopterStreamDecoder, BytesAfterCurrentDatesFramesWithinAChunk) {
  StreamDecoder d;
  std::vector<std::size_t> after;
  d.setFrameHandler([&](const Frame&, std::size_t) { after.push_back(d.bytesAfterCurrent()); });
  d.feed(debugFrame(1) + debugFrame(2) + "xy");
  ASSERT_EQ(after.size(), 2u);
  EXPECT_EQ(after[0], 94u + 2u);
  EXPECT_EQ(after[1], 2u);
}

TEST(MikroKopterStreamDecoder, ResetCountsAPartialFrameAsTruncated) {
  StreamDecoder d;
  const std::string f = debugFrame(1);
  d.feed(f.substr(0, 40));
  EXPECT_TRUE(d.inFrame());
  d.reset();
  d.feed(f);
  EXPECT_EQ(d.stats().frames, 1u);
  EXPECT_EQ(d.stats().count(Rejection::kTruncated), 1u);
}

TEST(MikroKopterStreamDecoder, RejectionHandlerSeesTheReasonAndText) {
  StreamDecoder d;
  std::vector<std::pair<Rejection, std::string>> seen;
  d.setRejectionHandler([&](Rejection r, const std::string& t) { seen.emplace_back(r, t); });
  d.feed(std::string("x#bv@y\r"));
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[0].first, Rejection::kGarbage);
  EXPECT_EQ(seen[1].first, Rejection::kBadCrc);
  EXPECT_EQ(seen[1].second, "#bv@y");
  EXPECT_STREQ(rejectionName(Rejection::kBadCrc), "bad_crc");
}

TEST(MikroKopterStreamDecoder, AFrameOfExactlyMaxBytesIsAcceptedOneMoreIsOversize) {
  StreamDecoderParams p;
  p.max_frame_bytes = frameBytes(66);  // 94
  p.accepted_commands = "";            // all
  StreamDecoder d(p);
  d.feed(encodeFrame(1, 'D', std::vector<uint8_t>(66)));
  EXPECT_EQ(d.stats().frames, 1u);
  d.feed(encodeFrame(1, 'D', std::vector<uint8_t>(67)));
  EXPECT_EQ(d.stats().frames, 1u);
  EXPECT_EQ(d.stats().count(Rejection::kOversize), 1u);
  d.feed(encodeFrame(1, 'X', std::vector<uint8_t>(3)));
  EXPECT_EQ(d.stats().frames, 2u);  // empty accepted_commands accepts every command
}

TEST(MikroKopterStreamDecoder, SeedCorpusReplaysWithoutCrash) {
  const std::string dir = std::string(POLE_QUAD_SOURCE_DIR) + "/test/fuzz/corpus_mikrokopter";
  DIR* dp = opendir(dir.c_str());
  ASSERT_NE(dp, nullptr) << dir;
  int files = 0;
  uint64_t frames = 0;
  while (dirent* e = readdir(dp)) {
    if (e->d_name[0] == '.') continue;
    std::ifstream in(dir + "/" + e->d_name, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    StreamDecoder d;
    d.feed(bytes);
    // Every byte ends up in a frame, a rejection or a frame still open.
    EXPECT_LE(d.stats().frames + d.stats().count(Rejection::kGarbage), bytes.size());
    frames += d.stats().frames;
    ++files;
  }
  closedir(dp);
  EXPECT_GE(files, 5);
  EXPECT_GE(frames, 5u);  // the corpus holds valid frames too
}
