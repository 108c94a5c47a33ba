#include <gtest/gtest.h>

#include <utility>
#include <vector>

#include "record/sample_frame_assigner.h"

using namespace digihead;

namespace {
struct Collected {
  std::vector<std::pair<int, double>> rows;  // (frame, lateral)
};
TimedSample at(double t, double lateral) { return TimedSample{t, lateral, std::nullopt}; }
}  // namespace

TEST(SampleFrameAssigner, GivesEachSampleTheFrameAtOrBeforeIt) {
  Collected c;
  SampleFrameAssigner a([&](int f, const TimedSample& s) { c.rows.emplace_back(f, s.lateral); });
  a.onSample(at(5, -1));  // before frame 0: no frame
  a.onFrame(0, 10);
  a.onSample(at(10, 1));  // exactly at frame 0
  a.onSample(at(20, 2));
  a.onSample(at(30, 3));
  EXPECT_TRUE(c.rows.empty()) << "samples wait until the next frame's time is known";
  a.onFrame(1, 43.3);
  a.onFrame(2, 76.6);  // frame 1 gets no sample of its own
  a.onSample(at(80, 4));
  a.onSample(at(100, 5));
  a.onFrame(3, 110);
  a.onSample(at(120, 6));
  a.finish();  // waiting samples go to the last frame
  const std::vector<std::pair<int, double>> expect{{0, 1}, {0, 2}, {0, 3}, {2, 4}, {2, 5}, {3, 6}};
  EXPECT_EQ(c.rows, expect);
  EXPECT_EQ(a.beforeFirstFrame(), 1u);
  EXPECT_EQ(a.assigned(), 6u);
}

TEST(SampleFrameAssigner, SampleStampedBeforeANewlyPublishedFrameKeepsItsFrame) {
  Collected c;
  SampleFrameAssigner a([&](int f, const TimedSample& s) { c.rows.emplace_back(f, s.lateral); });
  a.onFrame(0, 0);
  a.onFrame(1, 33);
  a.onFrame(2, 66);
  // Stamped at 40 ms (frame 1) but handed over after frame 2 was published.
  a.onSample(at(40, 7));
  // Older still, but frame 1 already has a row: it joins frame 1, keeping order.
  a.onSample(at(10, 8));
  a.onSample(at(70, 9));
  a.finish();
  const std::vector<std::pair<int, double>> expect{{1, 7}, {1, 8}, {2, 9}};
  EXPECT_EQ(c.rows, expect);
}

TEST(SampleFrameAssigner, NoFrameAtAllKeepsNoSample) {
  Collected c;
  SampleFrameAssigner a([&](int f, const TimedSample& s) { c.rows.emplace_back(f, s.lateral); });
  a.onSample(at(1, 1));
  a.onSample(at(2, 2));
  a.finish();
  EXPECT_TRUE(c.rows.empty());
  EXPECT_EQ(a.beforeFirstFrame(), 2u);
}
