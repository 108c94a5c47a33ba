#pragma once

#include <memory>

#include "synth/camera_pose.h"
#include "synth/synth_world.h"
#include "synth/vehicle_trajectory.h"

namespace digihead::test {

/// A mountain-style world on a hand-made route (for geometric tests).
std::unique_ptr<SynthWorld> makeWorld(const std::vector<std::pair<double, double>>& pieces, std::uint64_t seed = 5);

/// A camera pose at (x, y, height) looking along `headingDeg` (CCW from +x),
/// pitched by `pitchDeg` (positive up), no roll.
CameraPose handPose(double x, double y, double height, double headingDeg, double pitchDeg);

/// A still vehicle frame with the given camera (speed 0, gain 1, short exposure).
VehicleFrame stillFrame(const CameraPose& camera, double s);

}  // namespace digihead::test
