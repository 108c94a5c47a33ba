#include <gtest/gtest.h>

#include "record/accel_line.h"

using namespace digihead;

TEST(AccelLine, ParsesLateralOnlyAndLateralVertical) {
  AccelLine a;
  ASSERT_EQ(parseAccelLine("0.25", a), AccelLineKind::Sample);
  EXPECT_EQ(a.lateral, 0.25);
  EXPECT_FALSE(a.vertical);
  EXPECT_FALSE(a.deviceMs);
  ASSERT_EQ(parseAccelLine("-1.5,9.75\r", a), AccelLineKind::Sample);
  EXPECT_EQ(a.lateral, -1.5);
  EXPECT_EQ(a.vertical.value(), 9.75);
  ASSERT_EQ(parseAccelLine("  +2 ; -3 ", a), AccelLineKind::Sample);
  EXPECT_EQ(a.lateral, 2);
  EXPECT_EQ(a.vertical.value(), -3);
  ASSERT_EQ(parseAccelLine("1.5\t2.5", a), AccelLineKind::Sample);
  EXPECT_EQ(a.vertical.value(), 2.5);
  ASSERT_EQ(parseAccelLine("1.5   2.5", a), AccelLineKind::Sample);
  EXPECT_EQ(a.vertical.value(), 2.5);
}

TEST(AccelLine, ParsesDeviceTimestampedForm) {
  AccelLine a;
  ASSERT_EQ(parseAccelLine("@1234.5,0.5", a), AccelLineKind::Sample);
  EXPECT_EQ(a.deviceMs.value(), 1234.5);
  EXPECT_EQ(a.lateral, 0.5);
  EXPECT_FALSE(a.vertical);
  ASSERT_EQ(parseAccelLine("@10 -0.5 9.8", a), AccelLineKind::Sample);
  EXPECT_EQ(a.deviceMs.value(), 10);
  EXPECT_EQ(a.lateral, -0.5);
  EXPECT_EQ(a.vertical.value(), 9.8);
}

TEST(AccelLine, IgnoresBlankAndCommentLines) {
  AccelLine a;
  EXPECT_EQ(parseAccelLine("", a), AccelLineKind::Ignored);
  EXPECT_EQ(parseAccelLine("   \r", a), AccelLineKind::Ignored);
  EXPECT_EQ(parseAccelLine("# javelin accelerometer v2", a), AccelLineKind::Ignored);
}

TEST(AccelLine, RejectsEverythingElse) {
  AccelLine a;
  for (const char* bad : {"abc", "1,2,3", "1,,2", "1,", ",1", "nan", "inf,1", "1e999", "@5", "@x,1", "@1,2,3,4", "1.2.3", "0.5x"})
    EXPECT_EQ(parseAccelLine(bad, a), AccelLineKind::Malformed) << bad;
}
