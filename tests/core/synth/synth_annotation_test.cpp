#include <gtest/gtest.h>

#include "synth/annotation_simulator.h"

using namespace digihead;

TEST(SynthAnnotation, FollowsTheThesisSampling) {
  EXPECT_FALSE(isAnnotatedFrame(0, false, 10));   // no movement before the lag
  EXPECT_FALSE(isAnnotatedFrame(0, true, 10));
  EXPECT_TRUE(isAnnotatedFrame(100, false, 10));  // every hundredth frame
  EXPECT_TRUE(isAnnotatedFrame(200, true, 10));
  EXPECT_FALSE(isAnnotatedFrame(110, false, 10));
  EXPECT_TRUE(isAnnotatedFrame(110, true, 10));   // every tenth while turning
  EXPECT_FALSE(isAnnotatedFrame(115, true, 10));
  EXPECT_TRUE(isAnnotatedFrame(10, true, 10));
}

TEST(SynthAnnotation, PaintsLikeACoarseBrush) {
  // Lower half safe, upper half unsafe, a 3-px pole of unsafe through the safe part.
  cv::Mat truth(240, 320, CV_8UC1, cv::Scalar(kUnsafe));
  truth.rowRange(120, 240).setTo(kSafe);
  truth(cv::Rect(160, 120, 3, 120)).setTo(kUnsafe);
  HumanAnnotatorModel m;
  m.gapFraction = 0;
  m.mistakeRate = 0;
  const cv::Mat hand = simulateHandRegions(truth, 3, m);
  EXPECT_NO_THROW(validateRegionMask(hand, "hand"));
  EXPECT_EQ(hand.at<unsigned char>(200, 40), kSafe);
  EXPECT_EQ(hand.at<unsigned char>(40, 40), kUnsafe);
  // Thin structures and borders are left unannotated.
  for (int y = 130; y < 230; ++y) EXPECT_EQ(hand.at<unsigned char>(y, 161), kUnannotated) << y;
  EXPECT_EQ(hand.at<unsigned char>(120, 40), kUnannotated);
  EXPECT_EQ(hand.at<unsigned char>(119, 40), kUnannotated);
  // Never paints a label the truth does not have there.
  for (int y = 0; y < truth.rows; ++y)
    for (int x = 0; x < truth.cols; ++x) {
      const unsigned char h = hand.at<unsigned char>(y, x);
      if (h != kUnannotated) {
        ASSERT_EQ(h, truth.at<unsigned char>(y, x));
      }
    }
}

TEST(SynthAnnotation, MistakesAndGapsStayRareAndSmall) {
  cv::Mat truth(240, 320, CV_8UC1, cv::Scalar(kUnsafe));
  truth.rowRange(120, 240).setTo(kSafe);
  int wrong = 0, painted = 0, frames = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed, ++frames) {
    const cv::Mat hand = simulateHandRegions(truth, seed);
    for (int y = 0; y < truth.rows; ++y)
      for (int x = 0; x < truth.cols; ++x) {
        const unsigned char h = hand.at<unsigned char>(y, x);
        if (h == kUnannotated) continue;
        ++painted;
        if (h != truth.at<unsigned char>(y, x)) ++wrong;
      }
  }
  EXPECT_GT(wrong, 0);                                // some slips happen …
  EXPECT_LT(static_cast<double>(wrong) / painted, 0.005);  // … but they are small
  EXPECT_GT(static_cast<double>(painted) / (frames * 320.0 * 240.0), 0.85);
}

TEST(SynthAnnotation, HandDotsAreOnWholePixelsNearTheTruth) {
  MovementDot truth{50, 331.3, 240.6, {}};
  double sum = 0;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    const MovementDot d = simulateHandDot(truth, cv::Size(640, 480), seed);
    EXPECT_EQ(d.frame, 50);
    EXPECT_EQ(d.x, std::round(d.x));
    EXPECT_EQ(d.y, std::round(d.y));
    sum += std::abs(d.x - truth.x);
  }
  EXPECT_LT(sum / 200, 2.5);
  EXPECT_GT(sum / 200, 0.5);
}
