// V4L2 capture against a fake device (no camera on the build machines): negotiation and its
// errors, mmap streaming, mono8 conversion, kernel stamps, drop counting, controls, unplug.
#include <linux/videodev2.h>

#include <memory>

#include <gtest/gtest.h>

#include "pole_quad/camera/camera_error.h"
#include "pole_quad/camera/v4l2_capture.h"
#include "test_camera_fake_v4l2.h"

using pole_quad::camera::CameraControls;
using pole_quad::camera::CameraError;
using pole_quad::camera::CaptureParams;
using pole_quad::camera::FrameInfo;
using pole_quad::camera::GrabResult;
using pole_quad::camera::GrabStatus;
using pole_quad::camera::kFourccGrey;
using pole_quad::camera::kFourccYuyv;
using pole_quad::camera::PixelFormatPreference;
using pole_quad::camera::StampClock;
using pole_quad::camera::V4l2Capture;
using pole_quad::camera::testing::FakeV4l2Device;

namespace {

struct Rig {
  std::shared_ptr<FakeV4l2Device> dev = std::make_shared<FakeV4l2Device>();
  CaptureParams params;
  std::unique_ptr<V4l2Capture> cap;
  void make() { cap = std::make_unique<V4l2Capture>(params, dev); }
};

// Expects start() to throw a CameraError of `kind`; returns its message.
std::string startError(Rig* rig, CameraError::Kind kind) {
  rig->make();
  try {
    rig->cap->start();
  } catch (const CameraError& e) {
    EXPECT_EQ(kind, e.kind()) << e.what();
    EXPECT_EQ(0, rig->dev->fds_open) << "descriptor leaked after a failed start";
    EXPECT_EQ(0u, rig->dev->mapped) << "buffers left mapped after a failed start";
    EXPECT_FALSE(rig->cap->running());
    return e.what();
  }
  ADD_FAILURE() << "start() did not throw";
  return "";
}

bool matchesPattern(const cv::Mat& m, uint8_t seed) {
  for (int y = 0; y < m.rows; ++y) {
    for (int x = 0; x < m.cols; ++x) {
      if (m.at<uint8_t>(y, x) != static_cast<uint8_t>((x + y + seed) & 255)) return false;
    }
  }
  return true;
}

}  // namespace

TEST(CameraV4l2, DefaultModeIsThePapers320x240At100HzYuyv) {
  Rig rig;
  rig.make();
  rig.cap->start();
  EXPECT_TRUE(rig.cap->running());
  EXPECT_EQ(320, rig.cap->width());
  EXPECT_EQ(240, rig.cap->height());
  EXPECT_DOUBLE_EQ(100.0, rig.cap->rateHz());
  EXPECT_EQ(kFourccYuyv, rig.cap->pixelFormat());
  EXPECT_DOUBLE_EQ(100.0, rig.dev->rate_hz);
  EXPECT_TRUE(rig.dev->streaming);
  EXPECT_EQ(4u, rig.dev->mapped);
  EXPECT_EQ(2u, rig.cap->offeredModes().size());
  EXPECT_NE(std::string::npos, rig.cap->description().find("320x240 YUYV @ 100 Hz"));
  rig.cap->stop();
  EXPECT_FALSE(rig.dev->streaming);
  EXPECT_EQ(0u, rig.dev->mapped);
  EXPECT_EQ(0, rig.dev->fds_open);
  rig.cap->stop();  // twice is harmless
}

TEST(CameraV4l2, RefusedSizeNamesTheOfferedModes) {
  Rig rig;
  rig.params.width = 800;
  rig.params.height = 600;
  const std::string msg = startError(&rig, CameraError::Kind::kModeRefused);
  EXPECT_NE(std::string::npos, msg.find("800x600 @ 100 Hz")) << msg;
  EXPECT_NE(std::string::npos, msg.find("Fake PS3 Eye")) << msg;
  EXPECT_NE(std::string::npos, msg.find("YUYV 640x480 @ 60, 50, 40, 30, 15 Hz")) << msg;
  EXPECT_NE(std::string::npos, msg.find("YUYV 320x240 @ 187, 150, 137, 125, 100, 75")) << msg;
}

TEST(CameraV4l2, RefusedRateIsAnErrorNotASilentFallback) {
  Rig rig;
  rig.params.rate_hz = 120.0;  // between the offered 125 and 100 Hz
  const std::string msg = startError(&rig, CameraError::Kind::kModeRefused);
  EXPECT_NE(std::string::npos, msg.find("320x240 @ 120 Hz")) << msg;
  EXPECT_NE(std::string::npos, msg.find("offered:")) << msg;
}

TEST(CameraV4l2, RefusedPixelFormatNamesIt) {
  Rig rig;
  rig.params.pixel_format = PixelFormatPreference::kGrey;  // the PS3 Eye offers YUYV only
  const std::string msg = startError(&rig, CameraError::Kind::kModeRefused);
  EXPECT_NE(std::string::npos, msg.find("in GREY")) << msg;
  EXPECT_NE(std::string::npos, msg.find("YUYV 320x240")) << msg;
}

TEST(CameraV4l2, StepwiseSizesAndContinuousRatesAreNegotiated) {
  Rig rig;
  rig.dev->stepwise = true;
  rig.make();
  rig.cap->start();
  EXPECT_EQ(320, rig.cap->width());
  EXPECT_DOUBLE_EQ(100.0, rig.cap->rateHz());
  EXPECT_EQ("YUYV 320x240 @ 5-120 Hz", pole_quad::camera::describeModes(rig.cap->offeredModes()));
  // Out of the continuous range: refused, naming the range.
  Rig fast;
  fast.dev->stepwise = true;
  fast.params.rate_hz = 200.0;
  const std::string msg = startError(&fast, CameraError::Kind::kModeRefused);
  EXPECT_NE(std::string::npos, msg.find("5-120 Hz")) << msg;
  // Out of the stepwise size range: refused, naming the largest size.
  Rig big;
  big.dev->stepwise = true;
  big.params.width = 1280;
  big.params.height = 720;
  const std::string big_msg = startError(&big, CameraError::Kind::kModeRefused);
  EXPECT_NE(std::string::npos, big_msg.find("YUYV 640x480")) << big_msg;
}

TEST(CameraV4l2, UnconvertibleFormatsAreListedAsSuch) {
  Rig rig;
  rig.dev->modes = {{pole_quad::camera::fourcc('M', 'J', 'P', 'G'), 320, 240, {100}}};
  const std::string msg = startError(&rig, CameraError::Kind::kModeRefused);
  EXPECT_NE(std::string::npos, msg.find("MJPG 320x240 @ 100 Hz (not convertible to mono8)")) << msg;
}

TEST(CameraV4l2, DriverThatAdjustsTheFormatIsRefused) {
  Rig rig;
  rig.dev->adjust_to_width = 352;
  const std::string msg = startError(&rig, CameraError::Kind::kModeRefused);
  EXPECT_NE(std::string::npos, msg.find("driver answered YUYV 352x240")) << msg;
}

TEST(CameraV4l2, DeviceAbsentIsAClearError) {
  Rig rig;
  rig.dev->present = false;
  const std::string msg = startError(&rig, CameraError::Kind::kDeviceAbsent);
  EXPECT_NE(std::string::npos, msg.find("/dev/video0")) << msg;
  EXPECT_NE(std::string::npos, msg.find("plugged in")) << msg;
}

TEST(CameraV4l2, WrongDevicePathIsAbsent) {
  Rig rig;
  rig.params.device = "/dev/video7";
  const std::string msg = startError(&rig, CameraError::Kind::kDeviceAbsent);
  EXPECT_NE(std::string::npos, msg.find("/dev/video7")) << msg;
}

TEST(CameraV4l2, DeviceBusyWhenAnotherProcessStreams) {
  Rig rig;
  rig.dev->busy = true;
  const std::string msg = startError(&rig, CameraError::Kind::kDeviceBusy);
  EXPECT_NE(std::string::npos, msg.find("VIDIOC_S_FMT")) << msg;
  EXPECT_NE(std::string::npos, msg.find("another process")) << msg;
}

TEST(CameraV4l2, DeviceBusyAtOpen) {
  Rig rig;
  rig.dev->busy_on_open = true;
  const std::string msg = startError(&rig, CameraError::Kind::kDeviceBusy);
  EXPECT_NE(std::string::npos, msg.find("open on /dev/video0")) << msg;
}

TEST(CameraV4l2, NodeWithoutVideoCaptureIsNotACamera) {
  Rig rig;
  rig.dev->capture_capable = false;  // e.g. the metadata node of a UVC camera
  const std::string msg = startError(&rig, CameraError::Kind::kNotACamera);
  EXPECT_NE(std::string::npos, msg.find("streaming")) << msg;
}

TEST(CameraV4l2, UsbBandwidthExhaustedAtStreamOn) {
  Rig rig;
  rig.dev->streamon_errno = ENOSPC;
  const std::string msg = startError(&rig, CameraError::Kind::kIo);
  EXPECT_NE(std::string::npos, msg.find("VIDIOC_STREAMON")) << msg;
  EXPECT_NE(std::string::npos, msg.find("USB bandwidth")) << msg;
}

TEST(CameraV4l2, SingleGrantedBufferIsRefused) {
  Rig rig;
  rig.dev->buffers_granted = 1;
  const std::string msg = startError(&rig, CameraError::Kind::kIo);
  EXPECT_NE(std::string::npos, msg.find("fewer than 2 buffers")) << msg;
}

TEST(CameraV4l2, FramesConvertInPlaceWithKernelStamps) {
  Rig rig;
  rig.make();
  rig.cap->start();
  cv::Mat image(240, 320, CV_8UC1, cv::Scalar(0));
  const uint8_t* storage = image.data;
  FrameInfo info;
  for (int k = 0; k < 3; ++k) {
    const double stamp = 1234.5 + 0.01 * k;
    ASSERT_TRUE(rig.dev->produce(stamp, static_cast<uint8_t>(7 * k)));
    const GrabResult r = rig.cap->grab(0.1, &image, &info);
    ASSERT_EQ(GrabStatus::kFrame, r.status) << r.message;
    EXPECT_EQ(storage, image.data) << "the caller's buffer was reallocated";
    EXPECT_TRUE(matchesPattern(image, static_cast<uint8_t>(7 * k)));
    EXPECT_NEAR(stamp, info.stamp_s, 1e-6);  // microsecond resolution of timeval
    EXPECT_EQ(StampClock::kMonotonic, info.clock);
    EXPECT_EQ(static_cast<uint32_t>(k), info.sequence);
    EXPECT_EQ(0u, info.dropped);
    EXPECT_EQ(320, info.width);
  }
  EXPECT_EQ(3u, rig.cap->sequence().delivered());
}

TEST(CameraV4l2, GreyPreferredWhenOffered) {
  Rig rig;
  rig.dev->modes.push_back({kFourccGrey, 320, 240, {100}});
  rig.make();
  rig.cap->start();
  EXPECT_EQ(kFourccGrey, rig.cap->pixelFormat());
  cv::Mat image;
  FrameInfo info;
  ASSERT_TRUE(rig.dev->produce(5.0, 3));
  ASSERT_EQ(GrabStatus::kFrame, rig.cap->grab(0.1, &image, &info).status);
  EXPECT_TRUE(matchesPattern(image, 3));
}

TEST(CameraV4l2, SequenceGapsAreCountedAsDrops) {
  Rig rig;
  rig.make();
  rig.cap->start();
  cv::Mat image;
  FrameInfo info;
  ASSERT_TRUE(rig.dev->produce(1.00));
  ASSERT_EQ(GrabStatus::kFrame, rig.cap->grab(0.1, &image, &info).status);
  rig.dev->skipSequence(3);  // the driver lost three frames on the bus
  ASSERT_TRUE(rig.dev->produce(1.04));
  ASSERT_EQ(GrabStatus::kFrame, rig.cap->grab(0.1, &image, &info).status);
  EXPECT_EQ(3u, info.dropped);
  EXPECT_EQ(4u, info.sequence);
  // All four buffers filled and not dequeued: the fifth frame has nowhere to go.
  for (int k = 0; k < 4; ++k) ASSERT_TRUE(rig.dev->produce(1.05 + 0.01 * k));
  EXPECT_FALSE(rig.dev->produce(1.09));
  for (int k = 0; k < 4; ++k)
    ASSERT_EQ(GrabStatus::kFrame, rig.cap->grab(0.1, &image, &info).status);
  ASSERT_TRUE(rig.dev->produce(1.10));
  ASSERT_EQ(GrabStatus::kFrame, rig.cap->grab(0.1, &image, &info).status);
  EXPECT_EQ(1u, info.dropped);
  EXPECT_EQ(4u, rig.cap->sequence().dropped());
  EXPECT_EQ(7u, rig.cap->sequence().delivered());
}

TEST(CameraV4l2, NoFrameIsATimeout) {
  Rig rig;
  rig.make();
  rig.cap->start();
  cv::Mat image;
  FrameInfo info;
  const GrabResult r = rig.cap->grab(0.05, &image, &info);
  EXPECT_EQ(GrabStatus::kTimeout, r.status);
  EXPECT_NE(std::string::npos, r.message.find("50 ms")) << r.message;
}

TEST(CameraV4l2, DequeueErrorsAreTransientUntilTheyPersist) {
  Rig rig;
  rig.make();
  rig.cap->start();
  cv::Mat image;
  FrameInfo info;
  rig.dev->dqbuf_errnos = {EIO, EIO};
  EXPECT_EQ(GrabStatus::kTransientError, rig.cap->grab(0.1, &image, &info).status);
  EXPECT_EQ(GrabStatus::kTransientError, rig.cap->grab(0.1, &image, &info).status);
  ASSERT_TRUE(rig.dev->produce(2.0));
  EXPECT_EQ(GrabStatus::kFrame, rig.cap->grab(0.1, &image, &info).status);
  EXPECT_EQ(2u, rig.cap->dequeueErrors());
  // Ten in a row: the stream is declared failed so that the caller restarts it.
  for (int k = 0; k < V4l2Capture::kMaxConsecutiveDequeueErrors; ++k) {
    rig.dev->dqbuf_errnos.push_back(EIO);
  }
  GrabResult r;
  for (int k = 0; k < V4l2Capture::kMaxConsecutiveDequeueErrors; ++k) {
    r = rig.cap->grab(0.1, &image, &info);
  }
  EXPECT_EQ(GrabStatus::kFailed, r.status);
  EXPECT_NE(std::string::npos, r.message.find("VIDIOC_DQBUF")) << r.message;
}

TEST(CameraV4l2, UnexpectedDequeueErrorFailsTheStream) {
  Rig rig;
  rig.make();
  rig.cap->start();
  cv::Mat image;
  FrameInfo info;
  rig.dev->dqbuf_errnos = {EINVAL};
  const GrabResult r = rig.cap->grab(0.1, &image, &info);
  EXPECT_EQ(GrabStatus::kFailed, r.status);
  EXPECT_NE(std::string::npos, r.message.find("Invalid argument")) << r.message;
}

TEST(CameraV4l2, CorruptAndShortFramesAreCountedNotDelivered) {
  Rig rig;
  rig.make();
  rig.cap->start();
  cv::Mat image(240, 320, CV_8UC1, cv::Scalar(9));
  FrameInfo info;
  ASSERT_TRUE(rig.dev->produce(3.0, 0, /*error_flag=*/true));
  EXPECT_EQ(GrabStatus::kTransientError, rig.cap->grab(0.1, &image, &info).status);
  ASSERT_TRUE(rig.dev->produce(3.01, 0, false, /*bytes=*/1000));
  const GrabResult r = rig.cap->grab(0.1, &image, &info);
  EXPECT_EQ(GrabStatus::kTransientError, r.status);
  EXPECT_NE(std::string::npos, r.message.find("short frame")) << r.message;
  EXPECT_EQ(2u, rig.cap->corruptFrames());
  EXPECT_EQ(9, image.at<uint8_t>(100, 100)) << "a bad frame must not overwrite the image";
  // The buffers went back to the driver: streaming goes on.
  ASSERT_TRUE(rig.dev->produce(3.02, 1));
  EXPECT_EQ(GrabStatus::kFrame, rig.cap->grab(0.1, &image, &info).status);
}

TEST(CameraV4l2, StampsOnAnUnknownClockAreFlagged) {
  Rig rig;
  rig.dev->monotonic_stamps = false;
  rig.make();
  rig.cap->start();
  cv::Mat image;
  FrameInfo info;
  ASSERT_TRUE(rig.dev->produce(3.0));
  ASSERT_EQ(GrabStatus::kFrame, rig.cap->grab(0.1, &image, &info).status);
  EXPECT_EQ(StampClock::kUnknown, info.clock);
}

TEST(CameraV4l2, DriverWithoutRateControlStillStreams) {
  Rig rig;
  rig.dev->rate_settable = false;
  rig.make();
  rig.cap->start();
  EXPECT_NE(std::string::npos, rig.cap->description().find("rate not settable"));
}

TEST(CameraV4l2, UnplugIsReportedAndReplugResumes) {
  Rig rig;
  rig.make();
  rig.cap->start();
  cv::Mat image;
  FrameInfo info;
  ASSERT_TRUE(rig.dev->produce(1.0));
  ASSERT_EQ(GrabStatus::kFrame, rig.cap->grab(0.1, &image, &info).status);
  rig.dev->present = false;  // cable pulled
  const GrabResult r = rig.cap->grab(0.1, &image, &info);
  EXPECT_EQ(GrabStatus::kFailed, r.status);
  EXPECT_NE(std::string::npos, r.message.find("device lost")) << r.message;
  rig.cap->stop();
  EXPECT_EQ(0, rig.dev->fds_open);
  try {
    rig.cap->start();
    ADD_FAILURE() << "start() on an unplugged camera succeeded";
  } catch (const CameraError& e) {
    EXPECT_EQ(CameraError::Kind::kDeviceAbsent, e.kind());
  }
  rig.dev->present = true;  // plugged back in
  rig.cap->start();
  ASSERT_TRUE(rig.dev->produce(9.0, 4));
  ASSERT_EQ(GrabStatus::kFrame, rig.cap->grab(0.1, &image, &info).status);
  EXPECT_TRUE(matchesPattern(image, 4));
  EXPECT_EQ(0u, info.dropped) << "the driver's new numbering is not a gap";
  EXPECT_EQ(2, rig.dev->open_count);
}

TEST(CameraV4l2, ControlsDefaultToFixedExposureAndClampToRange) {
  Rig rig;
  rig.make();
  rig.cap->start();
  CameraControls c;
  c.gain = 100;  // the device's range is 0..63
  const auto report = rig.cap->applyControls(c);
  EXPECT_EQ(V4L2_EXPOSURE_MANUAL, rig.dev->controls[V4L2_CID_EXPOSURE_AUTO].value);
  EXPECT_EQ(80, rig.dev->controls[V4L2_CID_EXPOSURE].value);
  EXPECT_EQ(0, rig.dev->controls[V4L2_CID_AUTOGAIN].value);
  EXPECT_EQ(63, rig.dev->controls[V4L2_CID_GAIN].value);
  EXPECT_EQ(0, rig.dev->controls[V4L2_CID_AUTO_WHITE_BALANCE].value);
  EXPECT_EQ(5, report.applied);
  EXPECT_EQ(1, report.unsupported);  // no white balance temperature on the PS3 Eye
  EXPECT_EQ(0, report.failed);
  EXPECT_NE(std::string::npos, report.text.find("gain = 63 (clamped from 100)")) << report.text;
  EXPECT_NE(std::string::npos, report.text.find("white_balance_temperature: not supported"));
}

TEST(CameraV4l2, UvcCameraGetsAbsoluteExposureAndKeepsItsFrameRate) {
  Rig rig;
  // A UVC camera: absolute exposure in 100 us, exposure priority on, manual/aperture menu.
  rig.dev->controls.erase(V4L2_CID_EXPOSURE);
  rig.dev->controls[V4L2_CID_EXPOSURE_ABSOLUTE] = {3, 2047, 250};
  rig.dev->controls[V4L2_CID_EXPOSURE_AUTO_PRIORITY] = {0, 1, 1};
  rig.dev->controls[V4L2_CID_EXPOSURE_AUTO] = {0, 3, 3};
  rig.make();
  rig.cap->start();
  const auto report = rig.cap->applyControls(CameraControls{});
  EXPECT_EQ(V4L2_EXPOSURE_MANUAL, rig.dev->controls[V4L2_CID_EXPOSURE_AUTO].value);
  EXPECT_EQ(80, rig.dev->controls[V4L2_CID_EXPOSURE_ABSOLUTE].value);  // 8 ms < 10 ms
  EXPECT_EQ(0, rig.dev->controls[V4L2_CID_EXPOSURE_AUTO_PRIORITY].value);
  EXPECT_EQ(0, report.failed) << report.text;
  CameraControls autoexp;
  autoexp.auto_exposure = true;
  rig.cap->applyControls(autoexp);
  EXPECT_EQ(V4L2_EXPOSURE_APERTURE_PRIORITY, rig.dev->controls[V4L2_CID_EXPOSURE_AUTO].value);
}

TEST(CameraV4l2, AutoExposureFallsBackToTheMenuEntryTheDriverHas) {
  Rig rig;
  rig.make();
  rig.cap->start();
  CameraControls c;
  c.auto_exposure = true;
  const auto report = rig.cap->applyControls(c);
  // The gspca menu has only AUTO (0) and MANUAL (1); aperture priority (3) is not tried blindly.
  EXPECT_EQ(V4L2_EXPOSURE_AUTO, rig.dev->controls[V4L2_CID_EXPOSURE_AUTO].value);
  EXPECT_EQ(0, report.failed) << report.text;
}

TEST(CameraV4l2, ControlsOnAClosedDeviceFailCleanly) {
  Rig rig;
  rig.make();
  const auto report = rig.cap->applyControls(CameraControls{});
  EXPECT_EQ(1, report.failed);
  EXPECT_NE(std::string::npos, report.text.find("not open"));
}

TEST(CameraV4l2, GrabBeforeStartFails) {
  Rig rig;
  rig.make();
  cv::Mat image;
  FrameInfo info;
  EXPECT_EQ(GrabStatus::kFailed, rig.cap->grab(0.0, &image, &info).status);
}

// The real system calls, on what every machine has: no such node, and a node that is not V4L2.
TEST(CameraV4l2SystemCalls, AbsentNodeAndNonCameraNodeAreClearErrors) {
  CaptureParams p;
  p.device = "/dev/video_pole_quad_absent";
  V4l2Capture absent(p);
  try {
    absent.start();
    ADD_FAILURE() << "opened a device that does not exist";
  } catch (const CameraError& e) {
    EXPECT_EQ(CameraError::Kind::kDeviceAbsent, e.kind()) << e.what();
    EXPECT_NE(std::string::npos, std::string(e.what()).find("No such file")) << e.what();
  }
  p.device = "/dev/null";  // opens, but VIDIOC_QUERYCAP fails with ENOTTY
  V4l2Capture not_a_camera(p);
  try {
    not_a_camera.start();
    ADD_FAILURE() << "/dev/null accepted as a camera";
  } catch (const CameraError& e) {
    EXPECT_EQ(CameraError::Kind::kNotACamera, e.kind()) << e.what();
    EXPECT_NE(std::string::npos, std::string(e.what()).find("/dev/null is not a V4L2 device"))
        << e.what();
  }
  EXPECT_FALSE(not_a_camera.running());
}
