#include <gtest/gtest.h>

#include <cmath>

#include "movement/movement_classifier.h"

using namespace digihead;

TEST(MovementClassifier, Figure12BoundariesAt640) {
  const MovementClassifier c;
  EXPECT_EQ(c.classify(-19, 640), -1);  // Figure 12: 19 px to the left is Left1
  EXPECT_EQ(c.name(c.classify(-19, 640)), "Left1");
  EXPECT_EQ(c.classify(0, 640), 0);
  EXPECT_EQ(c.classify(9.99, 640), 0);
  EXPECT_EQ(c.classify(-9.99, 640), 0);
  EXPECT_EQ(c.classify(10, 640), 1);
  EXPECT_EQ(c.classify(-10, 640), -1);
  EXPECT_EQ(c.classify(19.99, 640), 1);
  EXPECT_EQ(c.classify(20, 640), 2);
  EXPECT_EQ(c.classify(59.9, 640), 5);
  EXPECT_EQ(c.classify(60, 640), 6);
  EXPECT_EQ(c.classify(-500, 640), -6);  // outermost band is open-ended
  EXPECT_EQ(c.name(6), "Right6");
  EXPECT_EQ(c.name(-6), "Left6");
}

TEST(MovementClassifier, BandsScaleWithFrameWidth) {
  const MovementClassifier c;
  EXPECT_EQ(c.classify(19, 1280), 0);   // the centre band is 40 px wide at 1280
  EXPECT_EQ(c.classify(20, 1280), 1);
  EXPECT_EQ(c.classify(-5, 320), -1);   // and 10 px wide at 320
}

TEST(MovementClassifier, NamesIndicesAndAdjacency) {
  const MovementClassifier c({20, 10, 3, 640});
  EXPECT_EQ(c.classCount(), 7);
  EXPECT_EQ(c.index(-3), 0);
  EXPECT_EQ(c.fromIndex(6), 3);
  EXPECT_EQ(c.fromName("Left2"), -2);
  EXPECT_EQ(c.fromName("Center"), 0);
  EXPECT_THROW(c.fromName("Left4"), std::invalid_argument);
  EXPECT_TRUE(MovementClassifier::adjacent(0, 1));
  EXPECT_TRUE(MovementClassifier::adjacent(-2, -1));
  EXPECT_TRUE(MovementClassifier::adjacent(3, 3));
  EXPECT_FALSE(MovementClassifier::adjacent(-1, 1));
  EXPECT_THROW(MovementClassifier({0, 10, 6, 640}), std::invalid_argument);
}

TEST(MovementClassifier, BoundsAndClassProbability) {
  const MovementClassifier c;
  EXPECT_EQ(c.bounds(0, 640), std::make_pair(-10.0, 10.0));
  EXPECT_EQ(c.bounds(1, 640), std::make_pair(10.0, 20.0));
  EXPECT_EQ(c.bounds(-2, 640), std::make_pair(-30.0, -20.0));
  EXPECT_EQ(c.bounds(1, 1280), std::make_pair(20.0, 40.0));
  EXPECT_EQ(c.bounds(6, 640).first, 60.0);
  EXPECT_TRUE(std::isinf(c.bounds(6, 640).second));
  EXPECT_TRUE(std::isinf(c.bounds(-6, 640).first));
  // Mid-band (15 px, Right1 = [10, 20)) with σ = 5 px: Φ(1) − Φ(−1).
  EXPECT_NEAR(c.classProbability(15, 5, 640), 0.6826894921370859, 1e-12);
  // At a band edge half the mass lies in the next band.
  EXPECT_NEAR(c.classProbability(10, 1e-3, 640), 0.5, 1e-9);
  // Deep in the open outer band nothing is in doubt.
  EXPECT_DOUBLE_EQ(c.classProbability(-300, 2, 640), 1.0);
  // Twice the frame width, twice the band: the same yaw, the same chance.
  EXPECT_NEAR(c.classProbability(30, 10, 1280), c.classProbability(15, 5, 640), 1e-12);
}
