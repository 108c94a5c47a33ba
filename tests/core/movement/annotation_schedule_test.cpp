#include <gtest/gtest.h>

#include "movement/annotation_schedule.h"

using namespace digihead;

TEST(AnnotationSchedule, EveryHundredthFrameAndEveryTenthWhileTurning) {
  std::vector<int> present;
  for (int f = 5; f < 260; ++f)
    if (f != 105) present.push_back(f);  // a gap where a frame would be due
  std::map<int, MovementClass> detected;
  for (int f = 30; f <= 50; ++f) detected[f] = 2;  // turning (counted from the first frame 5: 35, 45 are due)
  detected[125] = 0;                               // Center: not turning
  const AnnotationSchedule schedule;
  EXPECT_EQ(schedule.dueFrames(present, 5, detected), (std::vector<int>{5, 35, 45, 205}));
  const std::vector<int> left = AnnotationSchedule::remaining({5, 35, 45, 105, 205}, {5, 45, 300});
  EXPECT_EQ(left, (std::vector<int>{35, 105, 205}));
  EXPECT_EQ(AnnotationSchedule::next(left, 35), 105);
  EXPECT_EQ(AnnotationSchedule::next(left, 0), 35);
  EXPECT_EQ(AnnotationSchedule::next(left, 205), 35);  // wraps
  EXPECT_FALSE(AnnotationSchedule::next({}, 10).has_value());
}

TEST(AnnotationSchedule, StepsAreConfigurable) {
  AnnotationSchedule s;
  s.every = 4;
  s.everyTurning = 2;
  EXPECT_EQ(s.dueFrames({0, 1, 2, 3, 4, 5, 6, 7, 8}, 0, {{2, -1}, {6, 0}, {7, 3}}), (std::vector<int>{0, 2, 4, 8}));
}
