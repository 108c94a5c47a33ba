#include <gtest/gtest.h>

#include "drive/drive.h"
#include "drive/frame_cache.h"
#include "test_support.h"

using namespace digihead;

TEST(FrameCache, LongDriveStaysWithinCapacity) {
  digihead::test::TempDir tmp;
  digihead::test::writeImageDrive(tmp.path(), 0, 3000, cv::Size(16, 12));
  FrameCache cache(Drive::open(tmp.path()).openFrames(), 32);
  std::size_t sum = 0;
  for (int f = 0; f < 3000; ++f) sum += cache.get(f, FrameMode::Gray).at<uchar>(0, 0);
  EXPECT_GT(sum, 0u);
  const FrameCache::Stats s = cache.stats();
  EXPECT_EQ(s.misses, 3000u);
  EXPECT_EQ(s.hits, 0u);
  EXPECT_EQ(s.resident, 32u);
  EXPECT_EQ(s.peakResident, 32u);
  EXPECT_EQ(s.evictions, 3000u - 32u);
}

TEST(FrameCache, RecentFramesAreHitsAndLruIsEvicted) {
  digihead::test::TempDir tmp;
  digihead::test::writeImageDrive(tmp.path(), 0, 10, cv::Size(8, 8));
  FrameCache cache(Drive::open(tmp.path()).openFrames(), 3);
  cache.get(0, FrameMode::Color);
  cache.get(1, FrameMode::Color);
  cache.get(2, FrameMode::Color);
  cache.get(0, FrameMode::Color);  // hit; 1 is now least recent
  cache.get(3, FrameMode::Color);  // evicts 1
  cache.get(0, FrameMode::Color);  // hit
  cache.get(1, FrameMode::Color);  // miss again
  const auto s = cache.stats();
  EXPECT_EQ(s.hits, 2u);
  EXPECT_EQ(s.misses, 5u);
  EXPECT_EQ(s.evictions, 2u);
  EXPECT_EQ(s.peakResident, 3u);
}
