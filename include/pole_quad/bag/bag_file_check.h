// Structural check of a ROS bag file (format 2.0) before rosbag::Bag::open reads it. Not an
// equation of the paper: a guard found by fuzzing (test/fuzz/fuzz_bag.cpp). rosbag 1.15 parses
// record headers with ros::Header::parse, which trusts each field's length and reads past the
// record for a corrupted one (a heap overflow, test/fuzz/findings/bag_header_field_overflow.bag);
// this walk refuses such a file with a message instead. It checks every record's header and
// data lengths against the file, every header field's length and '=' against its header, the
// op code, the records inside uncompressed chunks, and the positions rosbag seeks to. Inside a
// compressed chunk rosbag trusts the index's offsets as well (a SEGV on a corrupted lz4 chunk,
// findings/bag_message_offset_segv.bag) and those are only checkable after decompressing, so
// compressed chunks are refused unless allowed: decompress recordings (rosbag decompress).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace pole_quad {
namespace bag {

struct BagCheckParams {
  // Accept bz2/lz4 chunks, checking only their outer record (rosbag may still crash on a
  // corrupted one) [-]. Default false: a compressed chunk is refused with a message.
  bool allow_compressed_chunks = false;
};

// True when the bytes look like a well-formed bag; otherwise false with *error naming the
// offset and what is wrong ("record at byte 4109: header field length 983027 exceeds ...").
bool checkBagBytes(const std::uint8_t* data, std::size_t size, std::string* error,
                   const BagCheckParams& params = BagCheckParams());

// The same on a file (read whole; bags meant for this check are recordings of minutes, not
// hours). False with *error also when the file cannot be read.
bool checkBagFile(const std::string& path, std::string* error,
                  const BagCheckParams& params = BagCheckParams());

}  // namespace bag
}  // namespace pole_quad
