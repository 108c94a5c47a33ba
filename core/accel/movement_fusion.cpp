#include "accel/movement_fusion.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace digihead {

bool visionFlagged(const MovementEstimate& visual, const FusionOptions& o) {
  if (!visual.valid() || (visual.flags & o.flagMask) != 0) return true;
  return o.minConfidence > 0 && visual.confidence < o.minConfidence;
}

FusionResult fuseMovement(const std::vector<MovementEstimate>& visual, const std::vector<MovementEstimate>& accel,
                          const FusionOptions& o) {
  std::unordered_map<int, const MovementEstimate*> byFrame;
  for (const auto& a : accel) byFrame[a.frame] = &a;
  FusionResult r;
  r.fused.reserve(visual.size());
  for (const auto& v : visual) {
    MovementEstimate f = v;
    if (visionFlagged(v, o)) {
      r.flaggedFrames.push_back(v.frame);
      const auto it = byFrame.find(v.frame);
      const bool agrees = it != byFrame.end() && it->second->valid() && v.valid() && o.gateSigmas > 0 &&
                          o.accelSigmaPx > 0 && std::abs(v.shiftX - it->second->shiftX) <= o.gateSigmas * o.accelSigmaPx;
      if (agrees) {
        ++r.keptByGate;
      } else if (it != byFrame.end() && it->second->valid()) {
        f.shiftX = it->second->shiftX;
        f.shiftY = v.valid() ? v.shiftY : it->second->shiftY;
        f.confidence = it->second->confidence;
        f.flags = (v.flags & ~static_cast<unsigned>(kNoEstimate)) | kFromAccelerometer;
        ++r.fromAccelerometer;
      }
    }
    r.fused.push_back(f);
  }
  std::sort(r.flaggedFrames.begin(), r.flaggedFrames.end());
  return r;
}

FlaggedFramesScore scoreFlaggedFrames(const std::vector<GoldMovement>& gold, const FusionResult& fusion,
                                      const std::vector<MovementEstimate>& visual, int frameWidth,
                                      const MovementClassifier& classifier) {
  std::vector<GoldMovement> flaggedGold;
  for (const auto& g : gold)
    if (std::binary_search(fusion.flaggedFrames.begin(), fusion.flaggedFrames.end(), g.frame)) flaggedGold.push_back(g);
  FlaggedFramesScore s;
  s.visual = scoreMovement(flaggedGold, visual, frameWidth, classifier);
  s.fused = scoreMovement(flaggedGold, fusion.fused, frameWidth, classifier);
  return s;
}

}  // namespace digihead
