#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <vector>

#include "common/progress.h"
#include "eval/region_evaluation.h"
#include "pgrid/frame_classes.h"
#include "pgrid/pgrid_set.h"

namespace digihead {

/// A drive whose hand-annotated frames build grids.
struct GridTrainingDrive {
  std::filesystem::path drive;
  std::filesystem::path store;  ///< annotation folder whose regions/ train (normally DRIVE/annotations)
  FrameShifts classShifts;      ///< a frame's class: from here (the gold dots) …
  FrameShifts fallbackShifts;   ///< … else from here (a detector, or truth)
};

struct GridTrainingOptions {
  double subsample = 1.0;  ///< per-class rate (thesis 5.3.2), seeded
  std::uint64_t seed = 1;
  GridMode mode = GridMode::Shrink;
  /// Shrink mode's cross-validation measures at this cell size and region.
  int cell = 5;
  RegionOfInterest roi;
  GridWeights weights;
  MovementClassifier::Options classes;
};

struct GridTrainingResult {
  PGridSet set;
  std::size_t framesUsed = 0;
  std::size_t framesWithoutClass = 0;  ///< annotated frames left out: no dot and no detection
  std::map<MovementClass, std::size_t> framesPerClass;
};

/// Builds a PGridSet from the hand-annotated frames of several drives (masks
/// read in parallel); in Shrink mode k is chosen by cross-validation on those frames.
/// @throws InputError for bad masks, std::invalid_argument for mismatched sizes, JobCancelled
GridTrainingResult trainPGridSet(const std::vector<GridTrainingDrive>& drives, const GridTrainingOptions& options,
                                 const JobControl& job = {});

}  // namespace digihead
