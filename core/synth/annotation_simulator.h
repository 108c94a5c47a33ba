#pragma once

#include <cstdint>
#include <optional>

#include <opencv2/core/mat.hpp>

#include "drive/annotation_store.h"

namespace digihead {

/// How the simulated person annotates. Pixel sizes are for a 640-px-wide
/// frame and scale with the frame width. See docs/synthetic_drives.md for
/// the reasoning behind each number.
struct HumanAnnotatorModel {
  double dotSigmaPx = 1.3;      ///< click error per axis (≈ ±2 px at 1.5 σ)
  double blunderRate = 0.03;    ///< share of dots placed on a wrong but similar feature
  double blunderSigmaPx = 8;    ///< size of such a blunder
  double brushRadiusPx = 9;     ///< crayon radius
  double borderMarginPx = 2;    ///< how far the brush stays from a border
  double gapFraction = 0.03;    ///< area inside regions left unpainted (missed patches)
  double mistakeRate = 0.2;     ///< frames with one small spill over a border
  int everyFrames = 100;        ///< thesis: every hundredth frame …
  int turningEveryFrames = 10;  ///< … and every tenth while turning
};

/// Whether the thesis's sampling annotates frame t (only frames t ≥ lag have
/// a movement, so only those are annotated).
bool isAnnotatedFrame(int frame, bool turning, int lag, const HumanAnnotatorModel& m = {});

/// A hand-placed dot: the true dot plus human error, on whole pixels, kept in the frame.
MovementDot simulateHandDot(const MovementDot& truth, cv::Size frameSize, std::uint64_t seed, const HumanAnnotatorModel& m = {});

/// A hand-painted region mask from the truth mask (0/1/2): a coarse brush
/// that keeps off borders (thin structures vanish), a few missed patches and,
/// sometimes, one spill of the wrong label across a border. Only 0/1/2.
cv::Mat simulateHandRegions(const cv::Mat& truth, std::uint64_t seed, const HumanAnnotatorModel& m = {});

}  // namespace digihead
