// Structural check of a ROS bag file (format 2.0) before rosbag::Bag::open reads it. Not an
// equation of the paper: a guard found by fuzzing (test/fuzz/fuzz_bag.cpp). rosbag 1.15 parses
// record headers with ros::Header::parse, which trusts each field's length and reads past the
// record for a corrupted one (a heap overflow, test/fuzz/findings/bag_header_field_overflow.bag);
// this walk refuses such a file with a message instead. It checks every record's header and
// data lengths against the file, every header field's length and '=' against its header, the
// op code, and the records inside uncompressed chunks; compressed chunks are checked as opaque
// (their inner records are only reachable by decompressing, which rosbag does).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace pole_quad {
namespace bag {

// True when the bytes look like a well-formed bag; otherwise false with *error naming the
// offset and what is wrong ("record at byte 4109: header field length 983027 exceeds ...").
bool checkBagBytes(const std::uint8_t* data, std::size_t size, std::string* error);

// The same on a file (read whole; bags meant for this check are recordings of minutes, not
// hours). False with *error also when the file cannot be read.
bool checkBagFile(const std::string& path, std::string* error);

}  // namespace bag
}  // namespace pole_quad
