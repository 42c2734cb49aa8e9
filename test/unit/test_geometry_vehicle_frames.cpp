// The vehicle's fixed frames from config/vehicle_frames.yaml (geometry/vehicle_frames.h): the
// shipped file agrees with eq. 2 and the messages' frame_ids, and each malformed file is refused
// with a message that names what is wrong.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "pole_quad/camera/camera_params.h"
#include "pole_quad/geometry/frame_conventions.h"
#include "pole_quad/geometry/rotations.h"
#include "pole_quad/geometry/vehicle_frames.h"
#include "pole_quad/params/node_settings.h"

using namespace pole_quad::geometry;

namespace {

const MountedFrame* find(const VehicleFramesResult& r, const std::string& name) {
  for (const MountedFrame& f : r.frames)
    if (f.name == name) return &f;
  return nullptr;
}

bool mentions(const VehicleFramesResult& r, const std::string& text) {
  for (const std::string& e : r.errors)
    if (e.find(text) != std::string::npos) return true;
  return false;
}

}  // namespace

TEST(VehicleFrames, ShippedFileConnectsEveryStampedFrameToBaseLinkAsEq2Says) {
  const VehicleFramesResult r = loadVehicleFrames("config/vehicle_frames.yaml");
  ASSERT_TRUE(r.ok()) << r.errors.front();
  // The frame_ids the bridge and the camera stamp by default reach base_link.
  const pole_quad::params::BridgeNodeSettings bridge;
  const pole_quad::camera::CameraDriverParams camera;
  for (const std::string& name : {bridge.frame_id, bridge.sonar_frame_id, camera.frame_id}) {
    const std::vector<std::string> chain = chainToRoot(r.frames, name);
    ASSERT_FALSE(chain.empty()) << name << " is not in the file";
    EXPECT_EQ(chain.back(), "base_link") << name;
  }
  // base_link is FLU, the paper's B is FRD (S = Rx(pi)); eq. 2 gives B R C, so
  // base_link R camera_optical = S BRC.
  const MountedFrame* cam = find(r, camera.frame_id);
  ASSERT_NE(cam, nullptr);
  const Eigen::Matrix3d expected = paperToRep() * bodyFromCamera();
  EXPECT_LT((cam->rotation().toRotationMatrix() - expected).norm(), 1e-12);
  const MountedFrame* frd = find(r, bridge.frame_id);
  ASSERT_NE(frd, nullptr);
  EXPECT_LT((frd->rotation().toRotationMatrix() - paperToRep()).norm(), 1e-12);
  // The sonar's beam (Range's x axis) points down in base_link.
  const MountedFrame* sonar = find(r, bridge.sonar_frame_id);
  ASSERT_NE(sonar, nullptr);
  EXPECT_LT((sonar->rotation() * Eigen::Vector3d::UnitX() - Eigen::Vector3d(0, 0, -1)).norm(),
            1e-12);
  // The estimate's z-down frame hangs under the pole frame.
  const pole_quad::params::HorizontalEkfNodeSettings ekf;
  ASSERT_NE(find(r, ekf.paper_frame), nullptr);
  EXPECT_EQ(find(r, ekf.paper_frame)->parent, ekf.pole_frame);
}

TEST(VehicleFrames, EachMalformedFileIsRefusedNamingTheProblem) {
  // Not YAML at all.
  EXPECT_TRUE(mentions(parseVehicleFrames("frames: [ {"), "not YAML"));
  // No list.
  EXPECT_TRUE(mentions(parseVehicleFrames("other: 1"), "no `frames:` list"));
  // A frame without a parent.
  EXPECT_TRUE(mentions(parseVehicleFrames("frames:\n  - name: cam\n"), "parent is missing"));
  // Its own parent.
  EXPECT_TRUE(mentions(parseVehicleFrames("frames:\n  - {name: a, parent: a}\n"), "own parent"));
  // Defined twice.
  EXPECT_TRUE(mentions(
      parseVehicleFrames("frames:\n  - {name: a, parent: base_link}\n  - {name: a, parent: b}\n"),
      "defined twice"));
  // A cycle through two frames.
  EXPECT_TRUE(
      mentions(parseVehicleFrames("frames:\n  - {name: a, parent: b}\n  - {name: b, parent: a}\n"),
               "cycle"));
  // Two numbers where three are needed, a word, a non-finite value.
  EXPECT_TRUE(mentions(parseVehicleFrames("frames:\n  - {name: a, parent: b, xyz: [1, 2]}\n"),
                       "three numbers"));
  EXPECT_TRUE(
      mentions(parseVehicleFrames("frames:\n  - {name: a, parent: b, rpy_deg: [0, x, 0]}\n"),
               "not a number"));
  EXPECT_TRUE(mentions(parseVehicleFrames("frames:\n  - {name: a, parent: b, xyz: [.nan, 0, 0]}\n"),
                       "not finite"));
  // Millimetres typed as metres.
  EXPECT_TRUE(mentions(parseVehicleFrames("frames:\n  - {name: a, parent: b, xyz: [100, 0, 0]}\n"),
                       "metres, not millimetres"));
  // A refused file yields no frames at all (nothing half-published).
  EXPECT_TRUE(
      parseVehicleFrames("frames:\n  - {name: a, parent: b}\n  - {name: c}\n").frames.empty());
  // Missing file.
  EXPECT_TRUE(mentions(loadVehicleFrames("/nonexistent/frames.yaml"), "cannot read"));
}
