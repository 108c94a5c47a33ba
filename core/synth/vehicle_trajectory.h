#pragma once

#include <vector>

#include "synth/camera_pose.h"
#include "synth/synth_options.h"
#include "synth/synth_world.h"

namespace digihead {

/// The vehicle and camera at one frame (computed sequentially before any
/// frame is rendered; cheap).
struct VehicleFrame {
  int frame = 0;
  double time = 0;      ///< seconds since the first frame
  double s = 0;         ///< route position of the vehicle (m)
  double travelled = 0; ///< distance driven since the first frame (m)
  double speed = 0;     ///< m/s
  double accel = 0;     ///< longitudinal, m/s², positive = speeding up
  double yawRate = 0;   ///< rad/s of the vehicle, positive = turning left
  double lateralAccel = 0;  ///< true kinematic v·ψ̇ towards the vehicle's RIGHT, m/s²
  double heading = 0;   ///< vehicle heading, rad CCW from +x
  double x = 0, y = 0;  ///< vehicle ground position (m)
  double roll = 0, pitch = 0;  ///< total body+road attitude used for the camera (rad; roll > 0 right side down, pitch > 0 nose up)
  CameraPose camera;
  double cameraYawRate = 0, cameraPitchRate = 0;  ///< rad/s (image motion blur)
  double exposureGain = 1;   ///< auto-exposure gain applied to scene radiance
  double exposureTime = 0.005;  ///< seconds (motion blur length)
  double shade = 0;          ///< 0 open … 1 tunnel of trees
  double whiteBalance[3] = {1, 1, 1};  ///< camera's per-channel gain, BGR (suburb: drifts; else 1)
  bool stopped = false;
};

/// True (noise-free) accelerometer input at a fine time step.
struct AccelTruth {
  double time = 0;
  double lateral = 0;       ///< specific force on the sensor's right axis (m/s²): v²κ plus gravity from tilt
  double longitudinal = 0;  ///< on its forward axis
};

/// Vehicle motion along the route: a speed profile (curvature-limited speed,
/// acceleration and braking limits, stops at city intersections), small
/// steering corrections, body roll/pitch, road bumps and mount vibration,
/// and the camera's auto-exposure.
class VehicleTrajectory {
 public:
  /// @param sStart route position of the first frame; `options.reverse` drives towards s = 0
  VehicleTrajectory(const SynthWorld& world, const SynthOptions& options, const CameraIntrinsics& k, double sStart);

  /// Distance a drive of `frames` frames covers from sStart (for sizing the route).
  static double distanceCovered(const Route& route, SynthStyle style, const SynthOptions& o, double sStart);

  const std::vector<VehicleFrame>& frames() const { return m_frames; }
  const std::vector<AccelTruth>& accelTruth() const { return m_accel; }
  static constexpr int kSubsteps = 10;

 private:
  std::vector<VehicleFrame> m_frames;
  std::vector<AccelTruth> m_accel;
};

}  // namespace digihead
