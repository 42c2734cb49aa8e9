// bag::checkBagBytes / checkBagFile (the guard in front of rosbag::Bag::open found by fuzzing):
// the committed seed bags (plain, bz2, lz4 chunks) pass; the fuzzer's reproducers, which make
// rosbag read past a record, and hand-made corruptions are refused with a message naming the
// byte offset.
#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "pole_quad/bag/bag_file_check.h"

namespace {

const std::string kFuzzDir = std::string(POLE_QUAD_SOURCE_DIR) + "/test/fuzz";

std::vector<std::uint8_t> readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in.good()) << path;
  return std::vector<std::uint8_t>((std::istreambuf_iterator<char>(in)),
                                   std::istreambuf_iterator<char>());
}

bool check(const std::vector<std::uint8_t>& b, std::string* error) {
  return pole_quad::bag::checkBagBytes(b.data(), b.size(), error);
}

TEST(BagFileCheck, SeedBagsPass) {
  pole_quad::bag::BagCheckParams compressed_ok;
  compressed_ok.allow_compressed_chunks = true;
  for (const char* name : {"flight_uncompressed.bag", "flight_bz2.bag", "flight_lz4.bag"}) {
    std::string error;
    EXPECT_TRUE(
        pole_quad::bag::checkBagFile(kFuzzDir + "/corpus/bag/" + name, &error, compressed_ok))
        << name << ": " << error;
  }
}

TEST(BagFileCheck, CompressedChunksRefusedByDefault) {
  // rosbag trusts index offsets into decompressed chunks (a SEGV on a corrupted lz4 chunk):
  // compressed bags are refused unless the caller accepts that.
  for (const char* name : {"flight_bz2.bag", "flight_lz4.bag"}) {
    std::string error;
    EXPECT_FALSE(pole_quad::bag::checkBagFile(kFuzzDir + "/corpus/bag/" + name, &error)) << name;
    EXPECT_NE(error.find("rosbag decompress"), std::string::npos) << error;
  }
  std::string error;
  EXPECT_TRUE(
      pole_quad::bag::checkBagFile(kFuzzDir + "/corpus/bag/flight_uncompressed.bag", &error))
      << error;
  EXPECT_FALSE(
      pole_quad::bag::checkBagFile(kFuzzDir + "/findings/bag_message_offset_segv.bag", &error));
}

TEST(BagFileCheck, FuzzReproducersAreRefused) {
  // Both make rosbag 1.15's ros::Header::parse read past a record (ASan heap overflow).
  for (const char* name : {"bag_header_field_overflow.bag", "bag_chunk_pos_overflow.bag"}) {
    std::string error;
    EXPECT_FALSE(pole_quad::bag::checkBagFile(kFuzzDir + "/findings/" + name, &error)) << name;
    EXPECT_NE(error.find("record at byte"), std::string::npos) << error;
  }
}

TEST(BagFileCheck, NotABagOrMissing) {
  std::string error;
  EXPECT_FALSE(check({}, &error));
  EXPECT_NE(error.find("not a version 2.0 bag"), std::string::npos);
  const std::string text = "#ROSBAG V1.2\n";
  EXPECT_FALSE(check(std::vector<std::uint8_t>(text.begin(), text.end()), &error));
  EXPECT_FALSE(pole_quad::bag::checkBagFile("/nonexistent/flight.bag", &error));
  EXPECT_NE(error.find("cannot open"), std::string::npos);
}

TEST(BagFileCheck, EveryTruncationIsRefused) {
  const std::vector<std::uint8_t> bag = readAll(kFuzzDir + "/corpus/bag/flight_uncompressed.bag");
  ASSERT_GT(bag.size(), 4096u);
  // Cut anywhere inside a record: the walk must notice (a cut exactly between two records
  // leaves a well-formed prefix whose index_pos or chunk_pos then points past the end).
  int refused = 0, tried = 0;
  for (std::size_t n = 14; n < bag.size(); n += 97) {
    std::string error;
    ++tried;
    if (!check(std::vector<std::uint8_t>(bag.begin(), bag.begin() + n), &error)) {
      ++refused;
      EXPECT_FALSE(error.empty());
    }
  }
  EXPECT_EQ(refused, tried);
}

TEST(BagFileCheck, CorruptedFieldLengthIsRefused) {
  std::vector<std::uint8_t> bag = readAll(kFuzzDir + "/corpus/bag/flight_uncompressed.bag");
  // The bag header record starts right after the 13-byte magic line: header length (4 bytes),
  // then its first field's length. Make that field claim more than the header holds.
  ASSERT_GT(bag.size(), 30u);
  bag[17] = 0xff;
  bag[18] = 0xff;
  std::string error;
  EXPECT_FALSE(check(bag, &error));
  EXPECT_NE(error.find("record at byte 13: header field length"), std::string::npos) << error;
}

}  // namespace
