// Conversion of the camera's raw pixel formats to the mono8 image the line tracker reads
// (Sec. III works on intensity only). One pass from the driver's buffer into the caller's
// buffer: YUYV keeps its luma bytes, GREY is copied row by row (stride-aware).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

namespace pole_quad {
namespace camera {

// Builds a V4L2 four-character code, e.g. fourcc('Y','U','Y','V').
constexpr uint32_t fourcc(char a, char b, char c, char d) {
  return static_cast<uint32_t>(static_cast<uint8_t>(a)) |
         (static_cast<uint32_t>(static_cast<uint8_t>(b)) << 8) |
         (static_cast<uint32_t>(static_cast<uint8_t>(c)) << 16) |
         (static_cast<uint32_t>(static_cast<uint8_t>(d)) << 24);
}
constexpr uint32_t kFourccYuyv = fourcc('Y', 'U', 'Y', 'V');
constexpr uint32_t kFourccGrey = fourcc('G', 'R', 'E', 'Y');

// "YUYV" for kFourccYuyv; non-printable bytes become '?'.
std::string fourccToString(uint32_t code);

// True for the formats convertToMono8 accepts.
bool isConvertibleToMono8(uint32_t code);

// Bytes per pixel of a convertible format (YUYV 2, GREY 1), 0 for the others.
int bytesPerPixel(uint32_t code);

// Converts one frame to mono8 into *out (reallocated only when its size or type differs).
// bytes_per_line is the source stride (0: packed). Returns false, leaving *out untouched, when
// the format is not convertible or `size` is smaller than the frame needs (a short frame).
bool convertToMono8(const uint8_t* data, size_t size, uint32_t code, int width, int height,
                    int bytes_per_line, cv::Mat* out);

}  // namespace camera
}  // namespace pole_quad
