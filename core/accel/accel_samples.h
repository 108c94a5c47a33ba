#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "accel/accel_feature_stream.h"
#include "drive/drive.h"
#include "movement/movement_evaluation.h"

namespace digihead {

/// Training / test rows of one drive: the feature row of every gold frame
/// that has one, and the gold shift there.
struct AccelSampleSet {
  std::string drive;
  int frameWidth = 0;            ///< full-resolution width of the drive's frames (class bands scale with it)
  std::vector<int> frames;       ///< ascending
  Eigen::MatrixXd features;      ///< one row per frame
  Eigen::VectorXd shiftPx;       ///< gold shift of each frame (dot_x − centre_x, px of frame t)
  int goldWithoutRow = 0;        ///< gold frames too early for a feature row (left out)
};

/// The drive's accel.csv resampled onto its frames (PerFrameAccel over the
/// FrameSource's first…last frame) as a feature stream.
/// @throws InputError for a missing or malformed accel.csv
AccelFeatureStream openAccelFeatureStream(const Drive& drive, const AccelFeatureOptions& options);

/// Rows for `gold` (goldFromDots of annotations/ or truth/).
AccelSampleSet buildAccelSamples(const std::string& driveName, int frameWidth, const AccelFeatureStream& stream,
                                 const std::vector<GoldMovement>& gold);

}  // namespace digihead
