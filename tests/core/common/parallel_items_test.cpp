#include "common/parallel_items.h"

#include <algorithm>
#include <atomic>
#include <mutex>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace digihead {
namespace {

TEST(ParallelItems, RunsEveryItemOnceAndReportsEachCompletion) {
  const std::size_t n = 1000;
  std::vector<std::atomic<int>> runs(n);
  std::mutex m;
  std::vector<std::size_t> reports;
  JobControl job;
  job.progress = [&](std::size_t done, std::size_t total) {
    EXPECT_EQ(total, n);
    std::lock_guard lock(m);
    reports.push_back(done);
  };
  forEachItemInParallel(n, job, [&](std::size_t k) { ++runs[k]; }, 7);
  for (std::size_t k = 0; k < n; ++k) EXPECT_EQ(runs[k], 1) << k;
  ASSERT_EQ(reports.size(), n);
  std::sort(reports.begin(), reports.end());
  for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(reports[i], i + 1);
}

TEST(ParallelItems, FirstErrorIsRethrownAndStopsTheRest) {
  const std::size_t n = 100000;
  std::atomic<std::size_t> ran{0};
  JobControl job;
  try {
    forEachItemInParallel(n, job, [&](std::size_t k) {
      ++ran;
      if (k == 3) throw std::runtime_error("item 3 failed");
    });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "item 3 failed");
  }
  // Items not yet started when item 3 failed were skipped.
  EXPECT_LT(ran.load(), n);
}

TEST(ParallelItems, StopBeforeOrDuringThrowsJobCancelled) {
  std::stop_source stop;
  JobControl job;
  job.stop = stop.get_token();
  stop.request_stop();
  std::atomic<std::size_t> ran{0};
  EXPECT_THROW(forEachItemInParallel(50, job, [&](std::size_t) { ++ran; }), JobCancelled);
  EXPECT_EQ(ran.load(), 0u);

  std::stop_source stop2;
  job.stop = stop2.get_token();
  ran = 0;
  EXPECT_THROW(forEachItemInParallel(100000, job,
                                     [&](std::size_t) {
                                       ++ran;
                                       stop2.request_stop();
                                     }),
               JobCancelled);
  EXPECT_LT(ran.load(), 100000u);
}

TEST(ParallelItems, NothingToDoIsFine) {
  JobControl job;
  bool called = false;
  forEachItemInParallel(0, job, [&](std::size_t) { called = true; });
  EXPECT_FALSE(called);
}

}  // namespace
}  // namespace digihead
