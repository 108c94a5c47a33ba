#include <gtest/gtest.h>

#include <QElapsedTimer>
#include <QProgressBar>
#include <QThread>
#include <QTimer>
#include <QToolButton>
#include <atomic>
#include <chrono>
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
