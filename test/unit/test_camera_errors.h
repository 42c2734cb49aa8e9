// For the camera tests: the CameraError a source's start() must throw, as a value to check.
#pragma once

#include <gtest/gtest.h>

#include <optional>
#include <string>

#include "pole_quad/camera/camera_error.h"

namespace camera_test {

struct StartError {
  std::optional<pole_quad::camera::CameraError::Kind> kind;  // empty: start() did not throw
  std::string what;
};

// Runs start() of a V4L2 capture or a file source, which must throw a CameraError; a failure
// that says if_started when it does not.
template <typename Source>
StartError startError(Source* source, const std::string& if_started) {
  try {
    source->start();
  } catch (const pole_quad::camera::CameraError& e) {
    return {e.kind(), e.what()};
  }
  ADD_FAILURE() << if_started;
  return {};
}

}  // namespace camera_test
