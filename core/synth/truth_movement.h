#pragma once

#include <opencv2/core/types.hpp>

#include "synth/camera_pose.h"
#include "synth/synth_world.h"

namespace digihead {

/// The exact movement dot between two camera poses.
struct TruthDot {
  bool valid = false;       ///< false if the point is behind the later camera
  cv::Point2d dot;          ///< pixels of the later frame (may lie outside it)
  RayHit hit;               ///< what the earlier centre ray hit
  double yawChangeDeg = 0;  ///< later yaw − earlier yaw, positive = left
};

/// Where the static scene point seen at the image centre of `earlier` is
/// seen by `later` (parallax included). A centre ray that meets no surface
/// within SynthWorld::kGroundRange (sky, far landscape) is the point at
/// infinity along it, so its dot follows the rotation alone.
TruthDot computeTruthDot(const SynthWorld& world, const CameraIntrinsics& k, const CameraPose& earlier, const CameraPose& later);

}  // namespace digihead
