#pragma once

#include <filesystem>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "appearance/appearance_model.h"
#include "common/progress.h"
#include "movement/movement_classifier.h"

namespace digihead {

/// A painted frame held in memory (the workbench's case).
struct AppearanceTrainingFrame {
  cv::Mat bgr;   ///< CV_8UC3 frame
  cv::Mat mask;  ///< CV_8UC1 RegionLabel mask of the same size (0 = unpainted)
  MovementClass cls = 0;
};

/// A frame of a drive to train from: its mask is read from `store`'s regions/.
struct AppearanceDriveFrame {
  int frame = 0;
  MovementClass cls = 0;
};
struct AppearanceTrainingDrive {
  std::filesystem::path drive;
  std::filesystem::path store;  ///< annotation folder whose regions/ hold the painted masks
  std::vector<AppearanceDriveFrame> frames;
};

struct AppearanceTrainingStats {
  std::size_t frames = 0;
  std::size_t safeOffered = 0, unsafeOffered = 0;  ///< labelled blocks seen
  std::size_t safeKept = 0, unsafeKept = 0;        ///< after the cap
  double featureSeconds = 0, forestSeconds = 0;
};

/// Trains a model from painted frames: the class priors from all masks, then
/// each frame's labelled blocks (blockTrainingLabels: painted pixels only)
/// with features that see the leave-one-out prior, reservoir-capped per label
/// (AppearanceSamples, seeded with options.forest.seed), then the forest.
/// This is what the workbench calls in the background: cancellable through
/// `job` (JobCancelled), progress reported per forest tree.
/// @throws std::invalid_argument for mismatched sizes or no safe/unsafe labels
AppearanceModel trainAppearance(const std::vector<AppearanceTrainingFrame>& frames, const AppearanceOptions& options,
                                const JobControl& job = {}, AppearanceTrainingStats* stats = nullptr,
                                const MovementClassifier::Options& classes = {});

/// Same from drives, streaming: masks are read in parallel for the prior,
/// then frames are decoded and featurised in parallel in ordered chunks (one
/// frame per worker), so memory stays bounded by the cap, not the drive.
/// @throws InputError for a missing or bad frame or mask; JobCancelled
AppearanceModel trainAppearance(const std::vector<AppearanceTrainingDrive>& drives, const AppearanceOptions& options,
                                const JobControl& job = {}, AppearanceTrainingStats* stats = nullptr,
                                const MovementClassifier::Options& classes = {});

}  // namespace digihead
