#include <gtest/gtest.h>

#include <QCoreApplication>
#include <QElapsedTimer>
#include <QProgressBar>
#include <QThread>
#include <QTimer>
#include <QToolButton>
#include <atomic>
#include <chrono>
#include <optional>
#include <thread>

#include "jobs/job_runner.h"
#include "jobs/job_status_widget.h"
#include "widget_test_support.h"

using namespace digihead;

TEST(JobRunner, LeavesTheGuiThreadACore) {
  JobRunner runner;
  EXPECT_EQ(runner.maxWorkers(), std::max(1, QThread::idealThreadCount() - 1));
  JobRunner two(nullptr, 2);
  EXPECT_EQ(two.maxWorkers(), 2);
}

TEST(JobRunner, DeliversTheResultOnTheGuiThread) {
  JobRunner runner;
  std::optional<JobResult> result;
  QThread* doneThread = nullptr;
  runner.start("sum", [](const JobControl& c) {
    long long s = 0;
    for (int i = 1; i <= 100; ++i) {
      s += i;
      c.report(static_cast<std::size_t>(i), 100);
    }
    return QVariant(s);
  }, [&](const JobResult& r) {
    result = r;
    doneThread = QThread::currentThread();
  });
  runner.waitForAll();
  ASSERT_TRUE(result);
  EXPECT_EQ(result->outcome, JobResult::Outcome::Finished);
  EXPECT_EQ(result->value.toLongLong(), 5050);
  EXPECT_EQ(doneThread, QThread::currentThread());
}

TEST(JobRunner, ReportsAFailureWithItsMessage) {
  JobRunner runner;
  std::optional<JobResult> result;
  runner.start("fail", [](const JobControl&) -> QVariant { throw std::runtime_error("accel.csv: line 3: bad"); },
               [&](const JobResult& r) { result = r; });
  runner.waitForAll();
  ASSERT_TRUE(result);
  EXPECT_EQ(result->outcome, JobResult::Outcome::Failed);
  EXPECT_EQ(result->error, "accel.csv: line 3: bad");
}

TEST(JobRunner, CancelButtonStopsAJobWhileTheUiStaysResponsive) {
  JobRunner runner;
  JobStatusWidget status(&runner);
  status.show();
  std::atomic<bool> started{false};
  std::optional<JobResult> result;
  // A job that would run forever: it only ends through its stop token, like core jobs.
  const int id = runner.start("endless", [&started](const JobControl& c) -> QVariant {
    started = true;
    for (std::size_t i = 0;; ++i) {
      if (c.stopRequested()) throw JobCancelled{};
      c.report(i % 1000, 1000);
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }, [&](const JobResult& r) { result = r; });
  EXPECT_TRUE(status.isVisible());
  EXPECT_EQ(status.shownJob(), id);

  // The event loop keeps turning while the job runs: count timer ticks and the longest gap.
  int ticks = 0;
  qint64 longestGapMs = 0;
  QElapsedTimer gap;
  gap.start();
  QTimer timer;
  QObject::connect(&timer, &QTimer::timeout, [&] {
    ++ticks;
    longestGapMs = std::max(longestGapMs, gap.restart());
  });
  timer.start(5);
  // However long the machine takes to start the job, the loop ticks while it runs and its progress shows.
  ASSERT_TRUE(QTest::qWaitFor([&] { return started && ticks > 5 && status.progressBar()->maximum() > 0; }, 10000))
      << "started " << started << ", ticks " << ticks;
  std::printf("[ figure ] event-loop ticks before the job showed progress: %d, longest gap %lld ms\n", ticks,
              static_cast<long long>(longestGapMs));

  QTest::mouseClick(status.cancelButton(), Qt::LeftButton);
  ASSERT_TRUE(QTest::qWaitFor([&] { return result.has_value(); }, 2000));
  EXPECT_EQ(result->outcome, JobResult::Outcome::Cancelled);
  EXPECT_EQ(runner.runningCount(), 0);
  EXPECT_FALSE(status.isVisible());
}

TEST(JobRunner, DestructorCancelsAndWaits) {
  std::atomic<bool> started{false}, ended{false};
  {
    JobRunner runner;
    runner.start("endless", [&](const JobControl& c) -> QVariant {
      started = true;
      while (!c.stopRequested()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      ended = true;
      throw JobCancelled{};
    });
    ASSERT_TRUE(QTest::qWaitFor([&] { return started.load(); }, 10000));  // running, not just queued
  }
  EXPECT_TRUE(ended);
}

namespace {

/// Runs until its stop token trips (or a generous bound, so a broken runner fails the test instead of hanging it).
void waitForStop(const JobControl& c, std::atomic<bool>& sawStop) {
  const auto giveUp = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (!c.stopRequested() && std::chrono::steady_clock::now() < giveUp)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  sawStop = c.stopRequested();
}

}  // namespace

TEST(JobRunnerLane, TheLatestRequestWinsTheOthersAreNeverDelivered) {
  JobRunner runner(nullptr, 1);
  const int lane = runner.addLane("test lane");
  std::atomic<bool> startedA{false}, stopSeenByA{false}, ranB{false};
  QStringList delivered;
  auto deliver = [&](const JobResult& r) { delivered << r.value.toString(); };
  runner.startLatest(lane, [&](const JobControl& c) {
    startedA = true;
    waitForStop(c, stopSeenByA);
    return QVariant("A");  // returns normally: its result must still be dropped
  }, deliver);
  ASSERT_TRUE(QTest::qWaitFor([&] { return startedA.load(); }, 10000));
  runner.startLatest(lane, [&](const JobControl&) {
    ranB = true;
    return QVariant("B");
  }, deliver);
  runner.startLatest(lane, [](const JobControl&) { return QVariant("C"); }, deliver);  // supersedes B, still queued
  ASSERT_TRUE(QTest::qWaitFor([&] { return runner.laneIdle(lane); }, 10000));
  EXPECT_TRUE(stopSeenByA);
  EXPECT_FALSE(ranB);
  EXPECT_EQ(delivered, QStringList{"C"});
  QCoreApplication::processEvents();
  EXPECT_EQ(delivered, QStringList{"C"});
}

TEST(JobRunnerLane, DroppingTheQueuedLetsTheRunningOneFinishAndDeliverInOrder) {
  JobRunner runner(nullptr, 1);
  const int lane = runner.addLane("test lane");
  std::atomic<bool> started{false}, release{false}, ranDropped{false};
  QStringList delivered;
  auto deliver = [&](const JobResult& r) { delivered << r.value.toString(); };
  runner.enqueue(lane, [&](const JobControl&) {
    started = true;
    const auto giveUp = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (!release && std::chrono::steady_clock::now() < giveUp) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    return QVariant("running");
  }, deliver);
  ASSERT_TRUE(QTest::qWaitFor([&] { return started.load(); }, 10000));
  for (int i = 0; i < 2; ++i)
    runner.enqueue(lane, [&](const JobControl&) {
      ranDropped = true;
      return QVariant("dropped");
    }, deliver);
  EXPECT_EQ(runner.dropQueued(lane), 2);
  runner.enqueue(lane, [](const JobControl&) { return QVariant("next"); }, deliver);
  runner.enqueue(lane, [](const JobControl&) { return QVariant("after"); }, deliver);
  release = true;
  ASSERT_TRUE(QTest::qWaitFor([&] { return runner.laneIdle(lane); }, 10000));
  EXPECT_FALSE(ranDropped);
  EXPECT_EQ(delivered, (QStringList{"running", "next", "after"}));
}

TEST(JobRunnerLane, AnInteractiveRequestRunsWhileALongJobOccupiesEveryWorker) {
  JobRunner runner(nullptr, 1);
  JobStatusWidget status(&runner);
  int started = 0;
  QObject::connect(&runner, &JobRunner::jobStarted, [&] { ++started; });
  std::atomic<bool> batchStarted{false}, batchStopped{false};
  std::optional<JobResult> batch;
  const int id = runner.start("endless sweep", [&](const JobControl& c) -> QVariant {
    batchStarted = true;
    waitForStop(c, batchStopped);
    throw JobCancelled{};
  }, [&](const JobResult& r) { batch = r; });
  ASSERT_TRUE(QTest::qWaitFor([&] { return batchStarted.load(); }, 10000));  // the only worker is taken

  const int lane = runner.addLane("frames");
  std::optional<JobResult> frame;
  runner.startLatest(lane, [](const JobControl&) { return QVariant(42); }, [&](const JobResult& r) { frame = r; });
  ASSERT_TRUE(QTest::qWaitFor([&] { return frame.has_value(); }, 10000));
  EXPECT_EQ(frame->outcome, JobResult::Outcome::Finished);
  EXPECT_EQ(frame->value.toInt(), 42);
  EXPECT_FALSE(batch.has_value());  // still running meanwhile
  // Hidden: not a user job, not in the status strip.
  EXPECT_EQ(started, 1);
  EXPECT_EQ(runner.runningCount(), 1);
  EXPECT_EQ(status.shownJob(), id);
  runner.cancelAll();
  runner.waitForAll();
  ASSERT_TRUE(batch.has_value());
  EXPECT_EQ(batch->outcome, JobResult::Outcome::Cancelled);
}

TEST(JobRunnerLane, RemovingALaneWaitsForItsRunningRequestAndDropsTheResult) {
  JobRunner runner;
  const int lane = runner.addLane("test lane");
  std::atomic<bool> started{false}, stopped{false}, ended{false};
  bool delivered = false;
  runner.startLatest(lane, [&](const JobControl& c) {
    started = true;
    waitForStop(c, stopped);
    ended = true;
    return QVariant(1);
  }, [&](const JobResult&) { delivered = true; });
  ASSERT_TRUE(QTest::qWaitFor([&] { return started.load(); }, 10000));
  runner.removeLane(lane);
  EXPECT_TRUE(ended);  // the work may use its owner: it has ended when removeLane() returns
  EXPECT_TRUE(stopped);
  QCoreApplication::processEvents();
  EXPECT_FALSE(delivered);
  EXPECT_TRUE(runner.laneIdle(lane));
}
