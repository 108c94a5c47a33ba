#include "accel/movement_fusion.h"

#include <gtest/gtest.h>

namespace digihead {
namespace {

MovementEstimate est(int frame, double shift, unsigned flags = kMovementOk, double confidence = 0.9) {
  MovementEstimate e;
  e.frame = frame;
  e.shiftX = shift;
  e.shiftY = 0;
  e.flags = flags;
  e.confidence = confidence;
  if (flags & kNoEstimate) e.shiftX = e.shiftY = NAN;
  return e;
}

TEST(MovementFusion, TakesTheAccelerometerExactlyWhereVisionIsFlagged) {
  const std::vector<MovementEstimate> visual = {
      est(10, 5), est(20, 0, kTooFewPoints | kNoEstimate), est(30, -3, kGlare), est(40, 44, kUniformTexture),
      est(50, 8, kMovementOk, 0.1), est(60, 0, kNoEstimate)};
  const std::vector<MovementEstimate> accel = {est(60, 1, kNoEstimate), est(10, 99), est(20, 31), est(30, -25),
                                               est(40, 41), est(50, 70)};
  const FusionResult r = fuseMovement(visual, accel);
  ASSERT_EQ(r.fused.size(), 6u);
  EXPECT_EQ(r.flaggedFrames, (std::vector<int>{20, 30, 40, 60}));
  EXPECT_EQ(r.fromAccelerometer, 3u);  // frame 60: the accelerometer has nothing either
  EXPECT_EQ(r.fused[0].shiftX, 5);
  EXPECT_EQ(r.fused[1].shiftX, 31);
  EXPECT_TRUE(r.fused[1].valid());
  EXPECT_EQ(r.fused[1].flags, kTooFewPoints | kFromAccelerometer);
  EXPECT_EQ(r.fused[2].shiftX, -25);
  EXPECT_EQ(r.fused[2].shiftY, 0);  // the visual vertical shift is kept where there is one
  EXPECT_EQ(r.fused[4].shiftX, 8);  // confidence threshold off by default
  EXPECT_FALSE(r.fused[5].valid());

  FusionOptions o;
  o.minConfidence = 0.5;
  const FusionResult low = fuseMovement(visual, accel, o);
  EXPECT_EQ(low.fromAccelerometer, 4u);
  EXPECT_EQ(low.fused[4].shiftX, 70);
}

// The innovation gate: a flagged visual estimate within gateSigmas·σ of the
// accelerometer's is kept (the two agree, and vision is the more precise);
// one the accelerometer contradicts is replaced. Exactly 3σ away is kept.
TEST(MovementFusion, KeepsAFlaggedVisualEstimateTheAccelerometerAgreesWith) {
  const std::vector<MovementEstimate> visual = {est(1, 58, kFromSteps), est(2, -71, kFromSteps),
                                                est(3, 45, kFromSteps), est(4, 0, kTooFewPoints | kNoEstimate)};
  const std::vector<MovementEstimate> accel = {est(1, 40), est(2, 32), est(3, 30), est(4, 12)};
  FusionOptions o;
  o.gateSigmas = 3;
  o.accelSigmaPx = 5;  // gate: 15 px
  const FusionResult r = fuseMovement(visual, accel, o);
  EXPECT_EQ(r.flaggedFrames, (std::vector<int>{1, 2, 3, 4}));
  EXPECT_EQ(r.keptByGate, 1u);
  EXPECT_EQ(r.fromAccelerometer, 3u);
  EXPECT_EQ(r.fused[0].shiftX, 40);   // 18 px apart: replaced
  EXPECT_EQ(r.fused[1].shiftX, 32);   // contradicted: replaced
  EXPECT_EQ(r.fused[2].shiftX, 45);   // 15 px apart: kept
  EXPECT_EQ(r.fused[2].flags, kFromSteps);
  EXPECT_EQ(r.fused[3].shiftX, 12);   // no visual estimate: nothing to keep
  // Without a known σ (or with the gate off) every flagged frame is replaced.
  o.accelSigmaPx = 0;
  EXPECT_EQ(fuseMovement(visual, accel, o).fromAccelerometer, 4u);
  o.accelSigmaPx = 5;
  o.gateSigmas = 0;
  EXPECT_EQ(fuseMovement(visual, accel, o).fromAccelerometer, 4u);
}

// klt answers a pair without a pose, or with few agreeing tracks, from its
// one-frame steps; such an estimate is not flagged by default (on the
// full-length drives the accelerometer made those frames worse).
TEST(MovementFusion, NoPoseAndFewAgreeingTracksAloneAreNotFlagged) {
  EXPECT_FALSE(visionFlagged(est(1, 20, kNoPose)));
  EXPECT_FALSE(visionFlagged(est(1, 20, kTooFewPoints)));
  EXPECT_TRUE(visionFlagged(est(1, 20, kFromSteps | kTooFewPoints)));
  FusionOptions o;
  o.flagMask |= kNoPose;
  EXPECT_TRUE(visionFlagged(est(1, 20, kNoPose), o));
}

TEST(MovementFusion, ScoresTheFlaggedFramesBeforeAndAfter) {
  const std::vector<MovementEstimate> visual = {est(10, 5), est(20, 0, kNoEstimate), est(30, -3, kGlare)};
  const std::vector<MovementEstimate> accel = {est(20, 31), est(30, -25)};
  const std::vector<GoldMovement> gold = {{10, 4}, {20, 30}, {30, -60}};
  const FusionResult r = fuseMovement(visual, accel);
  const FlaggedFramesScore s = scoreFlaggedFrames(gold, r, visual, 640);
  EXPECT_EQ(s.visual.frames, 2);
  EXPECT_EQ(s.visual.missesAdjacent, 2);  // no estimate; Center vs Left6
  EXPECT_EQ(s.fused.frames, 2);
  EXPECT_EQ(s.fused.missesAdjacent, 1);   // Right3 = gold; Left2 vs Left6 still a miss
}

}  // namespace
}  // namespace digihead
