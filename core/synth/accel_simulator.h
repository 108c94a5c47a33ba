#pragma once

#include <cstdint>
#include <vector>

#include "drive/accel_stream.h"
#include "synth/vehicle_trajectory.h"

namespace digihead {

/// The accelerometer of the digital head: a cheap dual-axis MEMS sensor
/// read over a serial link on its own clock, so that its samples do not line
/// up with frames (some frames get two samples, some none — thesis 3.1).
struct AccelSensorModel {
  double rateRatio = 1.0;         ///< nominal sample rate / frame rate
  double clockDrift = 0.04;       ///< the actual rate differs by up to ±this fraction (per drive)
  double jitterFrames = 0.3;      ///< timing jitter, standard deviation in frame periods
  double noise = 0.08;            ///< white noise, m/s² (MEMS noise density over the sensor bandwidth)
  double vibrationBase = 0.05;    ///< engine/road vibration at rest, m/s² standard deviation
  double vibrationPerSpeed = 0.012;  ///< extra vibration per m/s of speed
  double maxBias = 0.15;          ///< uncalibrated offset, uniform in ±this, m/s²
  double quantum = 0.01;          ///< output resolution, m/s²
};

/// Samples the true specific force on the sensor's own clock and adds the
/// sensor's imperfections. Columns: frame, lateral, longitudinal (extra).
AccelStream simulateAccelerometer(const std::vector<AccelTruth>& truth, const std::vector<VehicleFrame>& frames, double fps,
                                  std::uint64_t seed, const AccelSensorModel& model = {});

}  // namespace digihead
