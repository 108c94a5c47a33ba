#pragma once

#include <map>
#include <optional>
#include <vector>

#include <opencv2/core/mat.hpp>

namespace digihead {

/// How much the tool doubts its own annotation of each frame, and in which
/// order a person should look at them (the workbench's review queue).
struct ReviewOrderOptions {
  /// A pixel is unsure when |P(safe) − 0.5| < unsureBand (P from a confidence PNG, 255 = safe).
  double unsureBand = 0.25;
  /// Frames this far (or farther) from the nearest hand-painted frame count as fully far.
  int farFrames = 100;
  /// Weights of the three doubts in the score (they need not sum to 1).
  double regionWeight = 0.5;
  double movementWeight = 0.25;
  double distanceWeight = 0.25;
};

/// Share (0 … 1) of the pixels of a confidence image (CV_8UC1, round(255 · P(safe)))
/// whose P(safe) lies within `unsureBand` of 0.5; 0 for an empty image.
double regionDoubt(const cv::Mat& confidence, double unsureBand);

/// What is known of one auto-annotated frame.
struct FrameEvidence {
  int frame = 0;
  double regionDoubt = 0;                      ///< regionDoubt() of its confidence image
  std::optional<double> movementConfidence;    ///< MovementEstimate::confidence (0 … 1); none = no estimate
};

/// One frame of the queue with its doubts (each 0 … 1) and their weighted sum.
struct FrameDoubt {
  int frame = 0;
  double region = 0;    ///< share of unsure pixels
  double movement = 0;  ///< 1 − movement confidence; 1 without an estimate
  double distance = 0;  ///< min(1, frames to the nearest hand frame / farFrames); 1 without hand frames
  double score = 0;     ///< regionWeight · region + movementWeight · movement + distanceWeight · distance
};

/// The review order: every frame of `evidence` that is not in `handFrames`
/// (a hand mask is final), most doubtful first; equal scores in frame order.
std::vector<FrameDoubt> reviewOrder(const std::vector<FrameEvidence>& evidence, const std::vector<int>& handFrames,
                                    const ReviewOrderOptions& options = {});

}  // namespace digihead
