#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "movement/calibrated_drive_movement.h"

namespace digihead {
namespace {

MovementEstimate estimate(int frame, double shift, double rotation, unsigned flags = 0) {
  MovementEstimate e;
  e.frame = frame;
  e.shiftX = shift;
  e.rotationShiftX = rotation;
  e.flags = flags;
  return e;
}

// klt-yaw keeps the rotation part where klt found a pose, klt's answer where
// it did not, and leaves a frame without an estimate as it is.
TEST(YawMethod, TheRotationPartReplacesTheShiftWhereThereIsOne) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<MovementEstimate> yaw =
      yawOnly({estimate(3, 14.5, 12.0), estimate(4, -7.25, nan, kNoPose), estimate(5, nan, nan, kNoEstimate)});
  ASSERT_EQ(yaw.size(), 3u);
  EXPECT_EQ(yaw[0].shiftX, 12.0);
  EXPECT_EQ(yaw[0].rotationShiftX, 12.0);
  EXPECT_EQ(yaw[1].shiftX, -7.25);
  EXPECT_EQ(yaw[1].flags, kNoPose);
  EXPECT_TRUE(std::isnan(yaw[2].shiftX));
  EXPECT_FALSE(yaw[2].valid());
  EXPECT_EQ(detectorOfVisualMethod(kYawMethod), "klt");
  EXPECT_FALSE(isCalibratedMethod(kYawMethod));
}

}  // namespace
}  // namespace digihead
