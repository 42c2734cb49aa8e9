#include "pole_quad/camera/pixel_conversion.h"

#include <opencv2/imgproc.hpp>

namespace pole_quad {
namespace camera {

std::string fourccToString(uint32_t code) {
  std::string s(4, '?');
  for (int i = 0; i < 4; ++i) {
    const char c = static_cast<char>((code >> (8 * i)) & 0xff);
    if (c >= 32 && c < 127) s[i] = c;
  }
  return s;
}

bool isConvertibleToMono8(uint32_t code) { return bytesPerPixel(code) > 0; }

int bytesPerPixel(uint32_t code) {
  if (code == kFourccYuyv) return 2;
  if (code == kFourccGrey) return 1;
  return 0;
}

bool convertToMono8(const uint8_t* data, size_t size, uint32_t code, int width, int height,
                    int bytes_per_line, cv::Mat* out) {
  const int bpp = bytesPerPixel(code);
  if (bpp == 0 || data == nullptr || out == nullptr || width <= 0 || height <= 0) return false;
  const size_t stride =
      bytes_per_line > 0 ? static_cast<size_t>(bytes_per_line) : static_cast<size_t>(width) * bpp;
  if (stride < static_cast<size_t>(width) * bpp) return false;
  // The last row needs only its pixels, not the full stride.
  const size_t needed = stride * (height - 1) + static_cast<size_t>(width) * bpp;
  if (size < needed) return false;
  out->create(height, width, CV_8UC1);  // no-op when the caller's buffer already fits
  // The source is wrapped, not copied; OpenCV's kernels then write straight into *out.
  const cv::Mat src(height, width, bpp == 2 ? CV_8UC2 : CV_8UC1, const_cast<uint8_t*>(data),
                    stride);
  if (bpp == 2) {
    cv::cvtColor(src, *out, cv::COLOR_YUV2GRAY_YUY2);
  } else {
    src.copyTo(*out);
  }
  return true;
}

}  // namespace camera
}  // namespace pole_quad
