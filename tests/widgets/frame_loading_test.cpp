#include <gtest/gtest.h>

#include <unistd.h>

#include <QElapsedTimer>
#include <QEventLoop>
#include <QTimer>
#include <algorithm>
#include <cstdlib>
#include <ctime>
#include <iostream>

#include <opencv2/imgcodecs.hpp>

#include "actions/workbench_settings.h"
#include "eval/grid_training.h"
#include "eval/sweep_drives.h"
#include "jobs/frame_loader.h"
#include "jobs/job_runner.h"
#include "jobs/suggestion_loader.h"
#include "main_window.h"
#include "panes/crayon_pane.h"
#include "panes/evaluate_pane.h"
#include "panes/grids_pane.h"
#include "session/review_queue.h"
#include "test_support.h"
#include "views/crayon_canvas.h"
#include "views/frame_view.h"
#include "views/timeline_widget.h"
#include "widget_test_support.h"

using namespace digihead;
using digihead::test::qpath;

namespace {

using Fixture = digihead::test::WorkbenchFixture;

int shownNumber(const MainWindow& w) {
  const QImage img = w.frameView()->image();
  return img.isNull() ? -1 : qGreen(img.pixel(3, 3));  // numberedFrame(): green = frame & 255
}

/// Records the longest gap between consecutive runs of the GUI thread's event
/// loop (a 0-ms timer fires whenever the loop is free), and how much CPU the
/// GUI thread itself used in that gap: a long gap with little CPU is the
/// thread waiting for a core (other processes), not work it did.
class StallMeter : public QObject {
 public:
  /// `intervalMs` 0: a tick whenever the loop is idle (it spins); 1: a precise
  /// 1 ms tick, so a loop left to sleep in exec() costs next to nothing.
  explicit StallMeter(int intervalMs = 0) {
    m_timer.setTimerType(Qt::PreciseTimer);
    m_timer.setInterval(intervalMs);
    connect(&m_timer, &QTimer::timeout, this, [this] {
      const qint64 now = m_clock.nsecsElapsed(), cpu = threadCpuNs();
      if (m_last >= 0 && now - m_last > m_longest) {
        m_longest = now - m_last;
        m_longestCpu = cpu - m_lastCpu;
      }
      m_last = now;
      m_lastCpu = cpu;
    });
  }
  void start() {
    m_clock.start();
    m_last = -1;
    m_longest = m_longestCpu = 0;
    m_timer.start();
  }
  double stop() {
    m_timer.stop();
    return static_cast<double>(m_longest) / 1e6;
  }
  /// GUI-thread CPU during the longest stall of the last run (ms).
  double longestCpuMs() const { return static_cast<double>(m_longestCpu) / 1e6; }

 private:
  static qint64 threadCpuNs() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<qint64>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
  }
  QTimer m_timer;
  QElapsedTimer m_clock;
  qint64 m_last = -1, m_lastCpu = 0;
  qint64 m_longest = 0, m_longestCpu = 0;
};

}  // namespace

TEST(FrameLoading, ShowsThePreviousFrameUntilTheNewOneIsDecoded) {
  Fixture f;
  digihead::test::writeImageDrive(f.drive, 0, 120, cv::Size(320, 240));
  MainWindow w(&f.settings);
  ASSERT_TRUE(digihead::test::openAndWait(w, f.drive));
  EXPECT_EQ(shownNumber(w), 0);
  // Frame 110 was never asked for: the request returns at once, the panes keep frame 0.
  w.showFrame(110);
  EXPECT_EQ(w.currentFrame(), 110);
  EXPECT_TRUE(w.framePending());
  EXPECT_EQ(w.shownFrame(), 0);
  EXPECT_EQ(shownNumber(w), 0);
  EXPECT_EQ(w.timeline()->current(), 110);  // the scrubber and status follow at once
  EXPECT_TRUE(w.statusText().contains("Frame 110"));
  ASSERT_TRUE(w.waitForFrame());
  EXPECT_EQ(w.shownFrame(), 110);
  EXPECT_EQ(shownNumber(w), 110);
}

TEST(FrameLoading, PrefetchesNeighboursSoTheNextStepIsImmediate) {
  Fixture f;
  digihead::test::writeImageDrive(f.drive, 0, 60, cv::Size(160, 120));
  MainWindow w(&f.settings);
  ASSERT_TRUE(digihead::test::openAndWait(w, f.drive));
  // Let the prefetch of the neighbours finish.
  ASSERT_TRUE(QTest::qWaitFor([&] { return w.frameLoader()->idle() && w.frameLoader()->isCached(1); }, 5000));
  QCoreApplication::processEvents();
  w.showFrame(1);
  EXPECT_FALSE(w.framePending());  // cached: shown synchronously
  EXPECT_EQ(shownNumber(w), 1);
  w.showFrame(11);
  ASSERT_TRUE(w.waitForFrame());
  EXPECT_EQ(shownNumber(w), 11);
}

TEST(FrameLoading, DropsStaleRequestsWhenTheUserMovesOn) {
  Fixture f;
  digihead::test::writeImageDrive(f.drive, 90, 115, cv::Size(640, 480));  // frames 90–204
  MainWindow w(&f.settings);
  ASSERT_TRUE(digihead::test::openAndWait(w, f.drive));
  // Three jumps without the event loop running in between: the first two are stale.
  w.showFrame(100);
  w.showFrame(150);
  w.showFrame(200);
  ASSERT_TRUE(w.waitForFrame());
  EXPECT_EQ(w.shownFrame(), 200);
  EXPECT_EQ(shownNumber(w), 200);
  EXPECT_GT(w.frameLoader()->droppedCount(), 0);
}

TEST(FrameLoading, AnUndecodableFrameIsReportedAndShownBlank) {
  Fixture f;
  digihead::test::writeImageDrive(f.drive, 0, 30, cv::Size(64, 48));
  digihead::test::writeText(f.drive / "frames" / "000020.png", "not a png");
  MainWindow w(&f.settings);
  ASSERT_TRUE(digihead::test::openAndWait(w, f.drive));
  w.showFrame(20);
  ASSERT_TRUE(w.waitForFrame());
  EXPECT_EQ(w.shownFrame(), 20);
  EXPECT_TRUE(w.frameView()->image().isNull());
  EXPECT_FALSE(w.frameLoader()->error(20).isEmpty());
  w.showFrame(21);
  ASSERT_TRUE(w.waitForFrame());
  EXPECT_EQ(shownNumber(w), 21);
}

// A measurement, not a timed assertion: prints the longest event-loop stall
// while stepping through uncached frames and while a detection job runs.
// DIGIHEAD_STALL_DRIVE=path measures on a real drive instead of a generated one.
TEST(FrameLoading, Figure_LongestEventLoopStall) {
  Fixture f;
  QString dir = qgetenv("DIGIHEAD_STALL_DRIVE");
  if (dir.isEmpty()) {
    digihead::test::writeImageDrive(f.drive, 0, 80, cv::Size(640, 480), true, "jpg");
    dir = qpath(f.drive);
  }
  MainWindow w(&f.settings);
  w.resize(1000, 700);
  w.show();
  ASSERT_TRUE(w.openDrive(dir, true));
  ASSERT_TRUE(w.waitForFrame());
  w.jobs()->waitForAll();
  StallMeter meter;
  // Step by 7 (past the prefetched neighbours) every 30 ms, like a held key.
  int steps = 0, shownOnTime = 0;
  QObject::connect(&w, &MainWindow::frameShown, &w, [&] { ++shownOnTime; });
  QTimer stepper;
  stepper.setInterval(30);
  QObject::connect(&stepper, &QTimer::timeout, &w, [&] {
    w.showFrame(w.currentFrame() + 7);
    ++steps;
  });
  QElapsedTimer sync;
  sync.start();
  {
    // What one uncached step used to cost on the GUI thread: a synchronous decode.
    const Drive d = Drive::open(dir.toStdString());
    auto src = d.openFrames();
    (void)src->read(src->lastFrame(), FrameMode::Color);
  }
  const double syncMs = static_cast<double>(sync.nsecsElapsed()) / 1e6;
  meter.start();
  stepper.start();
  QTest::qWait(600);
  stepper.stop();
  w.waitForFrame();
  const double steppingMs = meter.stop();

  meter.start();
  const int job = w.session()->detectMovement("klt");
  ASSERT_GT(job, 0);
  QTimer stepper2;
  stepper2.setInterval(50);
  QObject::connect(&stepper2, &QTimer::timeout, &w, [&] { w.showFrame(w.currentFrame() - 3); });
  stepper2.start();
  QElapsedTimer jobClock;
  jobClock.start();
  (void)QTest::qWaitFor([&] { return w.jobs()->runningCount() == 0; }, 1000);
  stepper2.stop();
  const double jobMs = meter.stop();  // before the cancel below: waitForAll() blocks by design
  w.jobs()->cancelAll();
  w.jobs()->waitForAll();
  // Of which: applying the result on the GUI thread (timeline strip, suggestions, guidance).
  // A full-length drive's worth (6,000 frames, 200 s at 30 fps).
  std::vector<MovementEstimate> result(6000);
  for (int i = 0; i < 6000; ++i) {
    result[static_cast<std::size_t>(i)].frame = i;
    result[static_cast<std::size_t>(i)].shiftX = (i % 50) - 25;
    result[static_cast<std::size_t>(i)].shiftY = 0;
  }
  QElapsedTimer apply;
  apply.start();
  w.session()->setDetectedMovement(result);
  const double applyMs = static_cast<double>(apply.nsecsElapsed()) / 1e6;
  // And a job alone, nothing stepping.
  meter.start();
  ASSERT_GT(w.session()->detectMovement("klt"), 0);
  (void)QTest::qWaitFor([&] { return w.jobs()->runningCount() == 0; }, 600);
  const double jobAloneMs = meter.stop();
  w.jobs()->cancelAll();
  w.jobs()->waitForAll();
  std::cout << "[ measure  ] one synchronous frame decode: " << syncMs << " ms\n"
            << "[ measure  ] longest event-loop stall while stepping " << steps << " uncached frames ("
            << shownOnTime << " shown): " << steppingMs << " ms\n"
            << "[ measure  ] longest event-loop stall during the detection job (" << jobClock.elapsed()
            << " ms, stepping meanwhile): " << jobMs << " ms\n"
            << "[ measure  ] longest event-loop stall during the detection job, no stepping: " << jobAloneMs << " ms\n"
            << "[ measure  ] applying a detection of " << result.size() << " frames on the GUI thread: " << applyMs
            << " ms\n";
  RecordProperty("stall_stepping_ms", std::to_string(steppingMs));
  RecordProperty("stall_job_ms", std::to_string(jobMs));
  EXPECT_GT(steps, 0);
}

// A measurement, not a timed assertion: the longest event-loop stall during
// each kind of background work the workbench starts, while frames are stepped
// every 50 ms on the movement pane (so the point-vector detection of each
// shown frame runs too). On the bundled city drive (hand dots and masks);
// DIGIHEAD_STALL_DRIVE=path measures another annotated drive.
TEST(FrameLoading, Figure_LongestStallOfEveryWorkbenchJob) {
  Fixture f;
  QString dir = qgetenv("DIGIHEAD_STALL_DRIVE");
  if (dir.isEmpty()) dir = QString(DIGIHEAD_SOURCE_DIR) + "/sample_drives/city";
  MainWindow w(&f.settings);
  w.resize(1200, 800);
  w.show();
  ASSERT_TRUE(w.openDrive(dir, true));
  ASSERT_TRUE(w.waitForFrame());
  w.jobs()->waitForAll();
  const int first = w.currentFrame();
  StallMeter meter;
  QTimer stepper;
  stepper.setInterval(50);
  int steps = 0;
  QObject::connect(&stepper, &QTimer::timeout, &w, [&] {
    w.showFrame(first + (++steps * 7) % 120);
  });
  struct Row {
    std::string job;
    double jobMs, stallMs, stallCpuMs;
    int steps;
  };
  std::vector<Row> rows;
  auto measure = [&](const std::string& name, const std::function<int()>& start) {
    steps = 0;
    meter.start();
    stepper.start();
    QElapsedTimer clock;
    clock.start();
    const int id = start();
    if (id > 0) (void)QTest::qWaitFor([&] { return w.jobs()->runningCount() == 0; }, 60000);
    else QTest::qWait(1500);  // no job: stepping alone (each step detects its vectors)
    stepper.stop();
    const double ms = static_cast<double>(clock.nsecsElapsed()) / 1e6;
    const double stall = meter.stop();
    rows.push_back({name, ms, stall, meter.longestCpuMs(), steps});
    w.jobs()->waitForAll();
    (void)QTest::qWaitFor([&] { return w.suggestionLoader()->idle(); }, 5000);
  };
  w.showPane(MainWindow::kMovementPane);
  measure("stepping, point vectors of each shown frame", [] { return 0; });
  measure("detect movement (klt, whole drive)", [&] { return w.session()->detectMovement("klt"); });
  measure("build grids", [&] { return w.gridsPane()->buildFromDrive(dir); });
  measure("evaluation: load and table sweep", [&] {
    w.evaluatePane()->setTrainDrive(dir);
    w.evaluatePane()->setTestDrive(dir);
    return w.evaluatePane()->load();
  });
  // Of which, on the GUI thread: showing a finished grid set (thumbnails, overlay).
  const Drive d = Drive::open(dir.toStdString());
  const GridTrainingResult grids = trainPGridSet({sweepTrainDrive(d, SweepSources{})}, GridTrainingOptions{});
  w.showPane(MainWindow::kGridsPane);
  QElapsedTimer show;
  show.start();
  w.gridsPane()->setGrids(grids.set);
  const double showGridsMs = static_cast<double>(show.nsecsElapsed()) / 1e6;
  std::cout << "[ measure  ] GUI thread: showing a built grid set: " << showGridsMs << " ms\n";
  for (const Row& r : rows)
    std::cout << "[ measure  ] longest event-loop stall, " << r.job << ": " << r.stallMs << " ms, of which GUI-thread CPU "
              << r.stallCpuMs << " ms (job " << r.jobMs << " ms, " << r.steps << " steps)\n";
  double worst = 0;
  for (const Row& r : rows) worst = std::max(worst, r.stallMs);
  RecordProperty("stall_worst_ms", std::to_string(worst));
  EXPECT_EQ(rows.size(), 4u);
  EXPECT_TRUE(w.evaluatePane()->isLoaded());  // the jobs did run
  EXPECT_TRUE(w.gridsPane()->grids().has_value());
}

// A measurement, not a timed assertion (issue 25's goals): the longest
// event-loop stall while Annotate Drive runs with the grids and frames are
// stepped every 50 ms on the Regions pane; then while the review queue is
// walked (D every 50 ms, each frame with its auto layer); and how long a
// cancel takes to end the run. On a copy of the bundled city drive (its
// frames linked, so auto/ is written into the copy); DIGIHEAD_STALL_DRIVE=path
// measures another drive with hand masks.
TEST(FrameLoading, Figure_LongestStallOfAnnotateDriveAndReview) {
  namespace fs = std::filesystem;
  Fixture f;
  QString source = qgetenv("DIGIHEAD_STALL_DRIVE");
  if (source.isEmpty()) source = QString(DIGIHEAD_SOURCE_DIR) + "/sample_drives/city";
  fs::create_directories(f.drive);
  for (const auto& e : fs::directory_iterator(source.toStdString())) {
    const fs::path to = f.drive / e.path().filename();
    if (e.path().filename() == "auto" || e.path().filename() == "drive.lock") continue;
    if (e.path().filename() == "frames" || (e.is_regular_file() && e.file_size() > (10u << 20)))
      fs::create_symlink(fs::absolute(e.path()), to);
    else
      fs::copy(e.path(), to, fs::copy_options::recursive);
  }
  // The copy (6,000 truth masks for a full drive) written back before the
  // measurement: its writeback locked the new folders' directory blocks, and a
  // mask lookup on the GUI thread waited up to 0.7 s behind it.
  ::sync();
  // The loop runs as the workbench's does, in exec(): QTest::qWaitFor sleeps
  // 10 ms between its passes, time no workbench event could be handled in.
  auto runLoopUntil = [](auto&& connectQuit, int timeoutMs) {
    QEventLoop loop;
    QTimer::singleShot(timeoutMs, &loop, &QEventLoop::quit);
    connectQuit(loop);
    loop.exec();
  };
  MainWindow w(&f.settings);
  w.resize(1280, 860);
  w.show();
  ASSERT_TRUE(digihead::test::openAndWait(w, f.drive));
  ASSERT_GT(w.gridsPane()->buildFromDrive(qpath(f.drive)), 0);
  w.jobs()->waitForAll();
  ASSERT_TRUE(w.gridsPane()->grids().has_value());
  w.showPane(MainWindow::kRegionsPane);
  const int first = w.currentFrame();
  StallMeter meter(1);  // a spinning 0 ms tick would keep the loop from ever sleeping in exec()
  QTimer stepper;
  stepper.setInterval(50);
  int steps = 0;
  QObject::connect(&stepper, &QTimer::timeout, &w, [&] { w.showFrame(first + (++steps * 7) % 120); });
  meter.start();
  stepper.start();
  QElapsedTimer clock;
  clock.start();
  ASSERT_GT(w.annotateDrive(Annotator::Grid), 0);
  runLoopUntil([&](QEventLoop& loop) { QObject::connect(w.reviewQueue(), &ReviewQueue::annotateFinished, &loop, &QEventLoop::quit); },
               600000);
  ASSERT_FALSE(w.reviewQueue()->running());
  stepper.stop();
  const double runMs = static_cast<double>(clock.nsecsElapsed()) / 1e6;
  const double runStall = meter.stop(), runCpu = meter.longestCpuMs();
  const std::size_t frames = w.reviewQueue()->autoFrames();

  QTimer reviewer;
  reviewer.setInterval(50);
  int reviewed = 0, layered = 0;
  QEventLoop* walk = nullptr;
  QObject::connect(&reviewer, &QTimer::timeout, &w, [&] {
    // The auto layer is read and drawn off the GUI thread: was it there before the next step?
    if (reviewed > 0 && w.crayonPane()->canvas()->hasAutoLayer()) ++layered;
    if (w.goToDoubtful(1)) ++reviewed;
    if (reviewed >= 40 && walk) walk->quit();
  });
  meter.start();
  reviewer.start();
  runLoopUntil([&](QEventLoop& loop) { walk = &loop; }, 10000);
  walk = nullptr;
  reviewer.stop();
  const double reviewStall = meter.stop(), reviewCpu = meter.longestCpuMs();

  // Cancel: from the cancel to the job's end.
  const int id = w.annotateDrive(Annotator::Grid);
  ASSERT_GT(id, 0);
  bool started = false;
  QObject::connect(w.jobs(), &JobRunner::jobProgress, &w, [&](int job, qint64 done, qint64) {
    if (job == id && done > 0) started = true;
  });
  (void)QTest::qWaitFor([&] { return started || !w.reviewQueue()->running(); }, 60000);
  QElapsedTimer cancel;
  cancel.start();
  w.jobs()->cancel(id);
  ASSERT_TRUE(QTest::qWaitFor([&] { return !w.reviewQueue()->running(); }, 60000));
  const double cancelMs = static_cast<double>(cancel.nsecsElapsed()) / 1e6;

  std::cout << "[ measure  ] annotate drive (grids), " << frames << " frames: " << runMs << " ms; longest stall "
            << runStall << " ms (GUI CPU " << runCpu << " ms), " << steps << " steps\n";
  std::cout << "[ measure  ] review queue walk (D every 50 ms, auto layer): longest stall " << reviewStall << " ms (GUI CPU "
            << reviewCpu << " ms), " << reviewed << " frames, the auto layer shown on " << layered << " of "
            << reviewed - 1 << " before the next step\n";
  std::cout << "[ measure  ] cancel to end of the run: " << cancelMs << " ms" << (started ? "" : " (the run ended first)") << "\n";
  RecordProperty("stall_annotate_ms", std::to_string(runStall));
  RecordProperty("cancel_ms", std::to_string(cancelMs));
  EXPECT_GT(frames, 0u);
}
