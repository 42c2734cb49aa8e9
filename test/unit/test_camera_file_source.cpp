// The file source: printf-style image sequences and video files played through the same
// FrameSource interface as the camera, with stamps n / rate_hz, looping and clear errors.
#include <sys/stat.h>
#include <unistd.h>
#include <cstdio>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "pole_quad/camera/camera_error.h"
#include "pole_quad/camera/file_frame_source.h"
#include "test_camera_errors.h"

using namespace pole_quad::camera;

namespace {

// A fresh directory under /tmp, removed with its files at the end of the test.
class TempDir {
 public:
  TempDir() {
    char tmpl[] = "/tmp/pole_quad_camera_XXXXXX";
    path_ = ::mkdtemp(tmpl);
  }
  ~TempDir() { std::system(("rm -rf '" + path_ + "'").c_str()); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// Frame k: a 64x48 image whose pixel (0, 0) is 10 k and the rest 100.
cv::Mat numbered(int k, int w = 64, int h = 48) {
  cv::Mat m(h, w, CV_8UC1, cv::Scalar(100));
  m.at<uint8_t>(0, 0) = static_cast<uint8_t>(10 * k);
  return m;
}

void writeSequence(const std::string& dir, int first, int count) {
  for (int k = first; k < first + count; ++k) {
    char name[64];
    std::snprintf(name, sizeof(name), "/img_%03d.pgm", k);
    ASSERT_TRUE(cv::imwrite(dir + name, numbered(k)));
  }
}

// Frames first .. first + count - 1 as img_%03d.pgm in a fresh directory, and the parameters
// that play them (the defaults otherwise).
struct Sequence {
  Sequence(int first, int count) {
    writeSequence(dir.path(), first, count);
    params.path = dir.path() + "/img_%03d.pgm";
  }
  TempDir dir;
  FileSourceParams params;
};

void expectSize(const FileFrameSource& src, int width, int height) {
  EXPECT_EQ(width, src.width());
  EXPECT_EQ(height, src.height());
}

GrabResult grab(FileFrameSource* s, cv::Mat* m, FrameInfo* info) { return s->grab(0.0, m, info); }

}  // namespace

TEST(CameraFileSource, PatternFormatting) {
  EXPECT_EQ("d/image.0042.pgm", formatSequencePath("d/image.%04d.pgm", 42));
  EXPECT_EQ("100%_7.png", formatSequencePath("100%%_%d.png", 7));
  EXPECT_TRUE(isSequencePattern("a/%d.png"));
  EXPECT_FALSE(isSequencePattern("a/flight.avi"));
  // Anything printf would misread is refused before it reaches printf.
  EXPECT_THROW(formatSequencePath("d/%s.pgm", 1), CameraError);
  EXPECT_THROW(formatSequencePath("d/%04d_%04d.pgm", 1), CameraError);
  EXPECT_THROW(formatSequencePath("d/%n.pgm", 1), CameraError);
  EXPECT_THROW(formatSequencePath("d/image.pgm%", 1), CameraError);
  EXPECT_THROW(formatSequencePath("d/%99999d.pgm", 1), CameraError);
  try {
    formatSequencePath("d/%s.pgm", 1);
  } catch (const CameraError& e) {
    EXPECT_EQ(CameraError::Kind::kFileSource, e.kind());
    EXPECT_NE(std::string::npos, std::string(e.what()).find("%04d"));
  }
}

TEST(CameraFileSource, SequencePlaysOnceWithStampsAtTheRate) {
  Sequence seq(3, 5);
  FileSourceParams& p = seq.params;
  p.rate_hz = 100.0;
  p.start_index = 3;
  FileFrameSource src(p);
  src.start();
  expectSize(src, 64, 48);
  cv::Mat image(48, 64, CV_8UC1);
  FrameInfo info;
  for (int n = 0; n < 5; ++n) {
    const GrabResult r = grab(&src, &image, &info);
    ASSERT_EQ(GrabStatus::kFrame, r.status) << r.message;
    EXPECT_EQ(10 * (n + 3), image.at<uint8_t>(0, 0));
    EXPECT_EQ(100, image.at<uint8_t>(47, 63));
    EXPECT_DOUBLE_EQ(n / 100.0, info.stamp_s);
    EXPECT_EQ(StampClock::kSourceTime, info.clock);
    EXPECT_EQ(static_cast<uint32_t>(n), info.sequence);
  }
  const GrabResult end = grab(&src, &image, &info);
  EXPECT_EQ(GrabStatus::kEndOfStream, end.status);
  EXPECT_NE(std::string::npos, end.message.find("after 5 frames")) << end.message;
  EXPECT_EQ(GrabStatus::kEndOfStream, grab(&src, &image, &info).status);
  EXPECT_EQ(5, src.framesPerPass());
}

TEST(CameraFileSource, LoopingKeepsStampsAndSequenceIncreasing) {
  Sequence seq(0, 3);
  FileSourceParams& p = seq.params;
  p.rate_hz = 50.0;
  p.loop = true;
  FileFrameSource src(p);
  src.start();
  cv::Mat image;
  FrameInfo info;
  for (int n = 0; n < 10; ++n) {
    ASSERT_EQ(GrabStatus::kFrame, grab(&src, &image, &info).status);
    EXPECT_EQ(10 * (n % 3), image.at<uint8_t>(0, 0));
    EXPECT_DOUBLE_EQ(n / 50.0, info.stamp_s);  // no jump back at the loop
  }
  EXPECT_EQ(3, src.loops());
  EXPECT_EQ(10u, src.delivered());
}

TEST(CameraFileSource, TheCommittedFootageIs320x240) {
  FileSourceParams p;
  p.path = std::string(POLE_QUAD_SOURCE_DIR) + "/test/data/camera/image.%04d.pgm";
  FileFrameSource src(p);
  src.start();
  expectSize(src, 320, 240);
  cv::Mat image;
  FrameInfo info;
  int frames = 0;
  while (grab(&src, &image, &info).status == GrabStatus::kFrame) {
    EXPECT_EQ(frames, image.at<uint8_t>(0, 0));               // the frame index marker
    EXPECT_EQ(40, image.at<uint8_t>(120, 150 + 2 * frames));  // the pole
    ++frames;
  }
  EXPECT_EQ(8, frames);
}

TEST(CameraFileSource, MissingFootageIsAClearError) {
  FileSourceParams p;
  p.path = "/nonexistent/image.%04d.pgm";
  FileFrameSource seq(p);
  const auto missing = camera_test::startError(&seq, "started on a missing sequence");
  EXPECT_EQ(CameraError::Kind::kFileSource, missing.kind);
  EXPECT_NE(std::string::npos, missing.what.find("/nonexistent/image.0000.pgm"));
  p.path = "/nonexistent/flight.avi";
  FileFrameSource video(p);
  EXPECT_NE(std::string::npos, camera_test::startError(&video, "started on a missing video")
                                   .what.find("no video file /nonexistent"));
  p.path = "";
  FileFrameSource empty(p);
  EXPECT_THROW(empty.start(), CameraError);
  p.path = "/tmp/%d.pgm";
  p.rate_hz = 0.0;
  FileFrameSource zero_rate(p);
  EXPECT_THROW(zero_rate.start(), CameraError);
  cv::Mat image;
  FrameInfo info;
  EXPECT_EQ(GrabStatus::kFailed, zero_rate.grab(0.0, &image, &info).status);
}

TEST(CameraFileSource, BadFramesInTheMiddleAreSkippedWithAReason) {
  Sequence seq(0, 4);
  {  // frame 1: not an image at all
    std::ofstream f(seq.dir.path() + "/img_001.pgm", std::ios::trunc);
    f << "this is not a PGM";
  }
  ASSERT_TRUE(cv::imwrite(seq.dir.path() + "/img_002.pgm", numbered(2, 32, 24)));  // resized
  FileFrameSource src(seq.params);
  src.start();
  cv::Mat image;
  FrameInfo info;
  ASSERT_EQ(GrabStatus::kFrame, grab(&src, &image, &info).status);
  GrabResult r = grab(&src, &image, &info);
  EXPECT_EQ(GrabStatus::kTransientError, r.status);
  EXPECT_NE(std::string::npos, r.message.find("cannot decode")) << r.message;
  r = grab(&src, &image, &info);
  EXPECT_EQ(GrabStatus::kTransientError, r.status);
  EXPECT_NE(std::string::npos, r.message.find("32x24")) << r.message;
  ASSERT_EQ(GrabStatus::kFrame, grab(&src, &image, &info).status);
  EXPECT_EQ(30, image.at<uint8_t>(0, 0));
  EXPECT_DOUBLE_EQ(1.0 / 100.0, info.stamp_s) << "skipped files take no slot on the time line";
}

TEST(CameraFileSource, VideoFilePlaysAndLoops) {
  TempDir dir;
  const std::string path = dir.path() + "/clip.avi";
  {
    // OpenCV's own MJPEG writer: present in every OpenCV build, no codec library needed.
    cv::VideoWriter w(path, cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 30.0,
                      cv::Size(64, 48), true);
    ASSERT_TRUE(w.isOpened());
    for (int k = 0; k < 6; ++k) {
      cv::Mat bgr(48, 64, CV_8UC3, cv::Scalar(20 * k + 40, 20 * k + 40, 20 * k + 40));
      w.write(bgr);
    }
  }
  FileSourceParams p;
  p.path = path;
  p.rate_hz = 100.0;
  p.loop = true;
  FileFrameSource src(p);
  src.start();
  expectSize(src, 64, 48);
  cv::Mat image;
  FrameInfo info;
  for (int n = 0; n < 9; ++n) {
    const GrabResult r = grab(&src, &image, &info);
    ASSERT_EQ(GrabStatus::kFrame, r.status) << r.message;
    ASSERT_EQ(CV_8UC1, image.type());
    // JPEG is lossy: grey levels within a few counts.
    EXPECT_NEAR(20 * (n % 6) + 40, image.at<uint8_t>(24, 32), 4) << "frame " << n;
    EXPECT_DOUBLE_EQ(n / 100.0, info.stamp_s);
  }
  EXPECT_EQ(1, src.loops());
  EXPECT_NE(std::string::npos, src.description().find("video"));
}
