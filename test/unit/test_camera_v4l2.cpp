// V4L2 capture against a fake device (no camera on the build machines): negotiation and its
// errors, mmap streaming, mono8 conversion, kernel stamps, drop counting, controls, unplug.
#include <linux/videodev2.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pole_quad/camera/camera_error.h"
#include "pole_quad/camera/v4l2_capture.h"
#include "test_camera_errors.h"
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
  const auto e = camera_test::startError(rig->cap.get(), "start() did not throw");
  if (!e.kind) return "";
  EXPECT_EQ(kind, *e.kind) << e.what;
  EXPECT_EQ(0, rig->dev->fds_open) << "descriptor leaked after a failed start";
  EXPECT_EQ(0u, rig->dev->mapped) << "buffers left mapped after a failed start";
  EXPECT_FALSE(rig->cap->running());
  return e.what;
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

// The suite's tests share a rig (fake device, parameters, capture) and the frame they grab into.
class CameraV4l2 : public ::testing::Test {
 protected:
  // The capture of the rig's parameters on its device, started.
  void start() {
    rig.make();
    rig.cap->start();
  }
  Rig rig;
  cv::Mat image;
  FrameInfo info;
};

TEST_F(CameraV4l2, DefaultModeIsThePapers320x240At100HzYuyv) {
  start();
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

// A start that must fail: what is wrong with the rig, the error's kind, and what its message
// names. name is the test's name (the cases were separate tests before).
struct StartFailure {
  const char* name;
  std::function<void(Rig*)> setup;
  CameraError::Kind kind;
  std::vector<std::string> named;
};

class CameraV4l2StartFailure : public ::testing::TestWithParam<StartFailure> {};

TEST_P(CameraV4l2StartFailure, IsAClearError) {
  Rig rig;
  GetParam().setup(&rig);
  const std::string msg = startError(&rig, GetParam().kind);
  for (const std::string& part : GetParam().named) {
    EXPECT_NE(std::string::npos, msg.find(part)) << msg;
  }
}

INSTANTIATE_TEST_SUITE_P(
    CameraV4l2, CameraV4l2StartFailure,
    ::testing::Values(
        StartFailure{"RefusedSizeNamesTheOfferedModes",
                     [](Rig* r) {
                       r->params.width = 800;
                       r->params.height = 600;
                     },
                     CameraError::Kind::kModeRefused,
                     {"800x600 @ 100 Hz", "Fake PS3 Eye", "YUYV 640x480 @ 60, 50, 40, 30, 15 Hz",
                      "YUYV 320x240 @ 187, 150, 137, 125, 100, 75"}},
        // 120 Hz lies between the offered 125 and 100 Hz.
        StartFailure{"RefusedRateIsAnErrorNotASilentFallback",
                     [](Rig* r) { r->params.rate_hz = 120.0; },
                     CameraError::Kind::kModeRefused,
                     {"320x240 @ 120 Hz", "offered:"}},
        // The PS3 Eye offers YUYV only.
        StartFailure{"RefusedPixelFormatNamesIt",
                     [](Rig* r) { r->params.pixel_format = PixelFormatPreference::kGrey; },
                     CameraError::Kind::kModeRefused,
                     {"in GREY", "YUYV 320x240"}},
        StartFailure{
            "UnconvertibleFormatsAreListedAsSuch",
            [](Rig* r) {
              r->dev->modes = {{pole_quad::camera::fourcc('M', 'J', 'P', 'G'), 320, 240, {100}}};
            },
            CameraError::Kind::kModeRefused,
            {"MJPG 320x240 @ 100 Hz (not convertible to mono8)"}},
        StartFailure{"DriverThatAdjustsTheFormatIsRefused",
                     [](Rig* r) { r->dev->adjust_to_width = 352; },
                     CameraError::Kind::kModeRefused,
                     {"driver answered YUYV 352x240"}},
        StartFailure{"DeviceAbsentIsAClearError",
                     [](Rig* r) { r->dev->present = false; },
                     CameraError::Kind::kDeviceAbsent,
                     {"/dev/video0", "plugged in"}},
        StartFailure{"WrongDevicePathIsAbsent",
                     [](Rig* r) { r->params.device = "/dev/video7"; },
                     CameraError::Kind::kDeviceAbsent,
                     {"/dev/video7"}},
        StartFailure{"DeviceBusyWhenAnotherProcessStreams",
                     [](Rig* r) { r->dev->busy = true; },
                     CameraError::Kind::kDeviceBusy,
                     {"VIDIOC_S_FMT", "another process"}},
        StartFailure{"DeviceBusyAtOpen",
                     [](Rig* r) { r->dev->busy_on_open = true; },
                     CameraError::Kind::kDeviceBusy,
                     {"open on /dev/video0"}},
        // E.g. the metadata node of a UVC camera.
        StartFailure{"NodeWithoutVideoCaptureIsNotACamera",
                     [](Rig* r) { r->dev->capture_capable = false; },
                     CameraError::Kind::kNotACamera,
                     {"streaming"}},
        StartFailure{"UsbBandwidthExhaustedAtStreamOn",
                     [](Rig* r) { r->dev->streamon_errno = ENOSPC; },
                     CameraError::Kind::kIo,
                     {"VIDIOC_STREAMON", "USB bandwidth"}},
        StartFailure{"SingleGrantedBufferIsRefused",
                     [](Rig* r) { r->dev->buffers_granted = 1; },
                     CameraError::Kind::kIo,
                     {"fewer than 2 buffers"}}),
    [](const ::testing::TestParamInfo<StartFailure>& info) {
      return std::string(info.param.name);
    });

TEST_F(CameraV4l2, StepwiseSizesAndContinuousRatesAreNegotiated) {
  rig.dev->stepwise = true;
  start();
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

TEST_F(CameraV4l2, FramesConvertInPlaceWithKernelStamps) {
  start();
  image = cv::Mat(240, 320, CV_8UC1, cv::Scalar(0));
  const uint8_t* storage = image.data;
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

TEST_F(CameraV4l2, GreyPreferredWhenOffered) {
  rig.dev->modes.push_back({kFourccGrey, 320, 240, {100}});
  start();
  EXPECT_EQ(kFourccGrey, rig.cap->pixelFormat());
  ASSERT_TRUE(rig.dev->produce(5.0, 3));
  ASSERT_EQ(GrabStatus::kFrame, rig.cap->grab(0.1, &image, &info).status);
  EXPECT_TRUE(matchesPattern(image, 3));
}

TEST_F(CameraV4l2, SequenceGapsAreCountedAsDrops) {
  start();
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

TEST_F(CameraV4l2, NoFrameIsATimeout) {
  start();
  const GrabResult r = rig.cap->grab(0.05, &image, &info);
  EXPECT_EQ(GrabStatus::kTimeout, r.status);
  EXPECT_NE(std::string::npos, r.message.find("50 ms")) << r.message;
}

TEST_F(CameraV4l2, DequeueErrorsAreTransientUntilTheyPersist) {
  start();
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

TEST_F(CameraV4l2, UnexpectedDequeueErrorFailsTheStream) {
  start();
  rig.dev->dqbuf_errnos = {EINVAL};
  const GrabResult r = rig.cap->grab(0.1, &image, &info);
  EXPECT_EQ(GrabStatus::kFailed, r.status);
  EXPECT_NE(std::string::npos, r.message.find("Invalid argument")) << r.message;
}

TEST_F(CameraV4l2, CorruptAndShortFramesAreCountedNotDelivered) {
  start();
  image = cv::Mat(240, 320, CV_8UC1, cv::Scalar(9));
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

TEST_F(CameraV4l2, StampsOnAnUnknownClockAreFlagged) {
  rig.dev->monotonic_stamps = false;
  start();
  ASSERT_TRUE(rig.dev->produce(3.0));
  ASSERT_EQ(GrabStatus::kFrame, rig.cap->grab(0.1, &image, &info).status);
  EXPECT_EQ(StampClock::kUnknown, info.clock);
}

TEST_F(CameraV4l2, DriverWithoutRateControlStillStreams) {
  rig.dev->rate_settable = false;
  start();
  EXPECT_NE(std::string::npos, rig.cap->description().find("rate not settable"));
}

TEST_F(CameraV4l2, UnplugIsReportedAndReplugResumes) {
  start();
  ASSERT_TRUE(rig.dev->produce(1.0));
  ASSERT_EQ(GrabStatus::kFrame, rig.cap->grab(0.1, &image, &info).status);
  rig.dev->present = false;  // cable pulled
  const GrabResult r = rig.cap->grab(0.1, &image, &info);
  EXPECT_EQ(GrabStatus::kFailed, r.status);
  EXPECT_NE(std::string::npos, r.message.find("device lost")) << r.message;
  rig.cap->stop();
  EXPECT_EQ(0, rig.dev->fds_open);
  EXPECT_EQ(
      CameraError::Kind::kDeviceAbsent,
      camera_test::startError(rig.cap.get(), "start() on an unplugged camera succeeded").kind);
  rig.dev->present = true;  // plugged back in
  rig.cap->start();
  ASSERT_TRUE(rig.dev->produce(9.0, 4));
  ASSERT_EQ(GrabStatus::kFrame, rig.cap->grab(0.1, &image, &info).status);
  EXPECT_TRUE(matchesPattern(image, 4));
  EXPECT_EQ(0u, info.dropped) << "the driver's new numbering is not a gap";
  EXPECT_EQ(2, rig.dev->open_count);
}

TEST_F(CameraV4l2, ControlsDefaultToFixedExposureAndClampToRange) {
  start();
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

TEST_F(CameraV4l2, UvcCameraGetsAbsoluteExposureAndKeepsItsFrameRate) {
  // A UVC camera: absolute exposure in 100 us, exposure priority on, manual/aperture menu.
  rig.dev->controls.erase(V4L2_CID_EXPOSURE);
  rig.dev->controls[V4L2_CID_EXPOSURE_ABSOLUTE] = {3, 2047, 250};
  rig.dev->controls[V4L2_CID_EXPOSURE_AUTO_PRIORITY] = {0, 1, 1};
  rig.dev->controls[V4L2_CID_EXPOSURE_AUTO] = {0, 3, 3};
  start();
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

TEST_F(CameraV4l2, AutoExposureFallsBackToTheMenuEntryTheDriverHas) {
  start();
  CameraControls c;
  c.auto_exposure = true;
  const auto report = rig.cap->applyControls(c);
  // The gspca menu has only AUTO (0) and MANUAL (1); aperture priority (3) is not tried blindly.
  EXPECT_EQ(V4L2_EXPOSURE_AUTO, rig.dev->controls[V4L2_CID_EXPOSURE_AUTO].value);
  EXPECT_EQ(0, report.failed) << report.text;
}

TEST_F(CameraV4l2, ControlsOnAClosedDeviceFailCleanly) {
  rig.make();
  const auto report = rig.cap->applyControls(CameraControls{});
  EXPECT_EQ(1, report.failed);
  EXPECT_NE(std::string::npos, report.text.find("not open"));
}

TEST_F(CameraV4l2, GrabBeforeStartFails) {
  rig.make();
  EXPECT_EQ(GrabStatus::kFailed, rig.cap->grab(0.0, &image, &info).status);
}

// The real system calls, on what every machine has: no such node, and a node that is not V4L2.
TEST(CameraV4l2SystemCalls, AbsentNodeAndNonCameraNodeAreClearErrors) {
  CaptureParams p;
  p.device = "/dev/video_pole_quad_absent";
  V4l2Capture absent(p);
  const auto e = camera_test::startError(&absent, "opened a device that does not exist");
  EXPECT_EQ(CameraError::Kind::kDeviceAbsent, e.kind) << e.what;
  EXPECT_NE(std::string::npos, e.what.find("No such file")) << e.what;
  p.device = "/dev/null";  // opens, but VIDIOC_QUERYCAP fails with ENOTTY
  V4l2Capture not_a_camera(p);
  const auto not_v4l2 = camera_test::startError(&not_a_camera, "/dev/null accepted as a camera");
  EXPECT_EQ(CameraError::Kind::kNotACamera, not_v4l2.kind) << not_v4l2.what;
  EXPECT_NE(std::string::npos, not_v4l2.what.find("/dev/null is not a V4L2 device"))
      << not_v4l2.what;
  EXPECT_FALSE(not_a_camera.running());
}
