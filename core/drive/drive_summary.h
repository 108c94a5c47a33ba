#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "drive/drive.h"

namespace digihead {

/// What `digihead-cli info` reports about a drive.
struct DriveSummary {
  std::string name;
  std::string storage;  ///< "images" or "video"
  double fps = 0;
  int movementLag = 0;
  int width = 0, height = 0;
  bool color = true;
  std::size_t frames = 0;  ///< frames present
  int firstFrame = 0, lastFrame = -1;
  std::vector<int> missingFrames;
  std::size_t accelSamples = 0;
  std::size_t accelFramesCovered = 0;   ///< frames with a value after gap filling
  std::size_t accelFramesOwnSample = 0; ///< frames with a sample of their own
  std::size_t movementAnnotations = 0;
  std::size_t regionAnnotations = 0;
  bool hasTruth = false;
  std::size_t truthMovement = 0, truthRegions = 0;

  nlohmann::json toJson() const;
  std::string toText() const;
};

/// Opens everything the drive has (without decoding more than one frame) and
/// summarises it. @throws InputError for any malformed file.
DriveSummary summariseDrive(const Drive& drive);

}  // namespace digihead
