// Issue 25's annotation loop: Annotate Drive into auto/, the auto layer, the
// review queue, Accept, and what an auto run must never touch.
#include <gtest/gtest.h>

#include <QAction>
#include <QSignalSpy>
#include <QUndoStack>
#include <atomic>
#include <fstream>
#include <iterator>
#include <thread>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "actions/workbench_actions.h"
#include "actions/workbench_settings.h"
#include "annotate/frame_annotator.h"
#include "drive/annotation_store.h"
#include "eval/sweep_drives.h"
#include "jobs/job_runner.h"
#include "main_window.h"
#include "panes/crayon_pane.h"
#include "panes/grids_pane.h"
#include "session/review_queue.h"
#include "test_support.h"
#include "views/crayon_canvas.h"
#include "views/overlay_colors.h"
#include "views/timeline_widget.h"
#include "widget_test_support.h"

using namespace digihead;
using digihead::test::qpath;
namespace fs = std::filesystem;

namespace {

constexpr int kW = 64, kH = 48, kFrames = 12, kHandFrame = 3;

/// Top half safe, bottom half unsafe; the left 8 columns unannotated.
cv::Mat halves() {
  cv::Mat m(kH, kW, CV_8UC1, cv::Scalar(1));
  m.rowRange(kH / 2, kH).setTo(2);
  m.colRange(0, 8).setTo(0);
  return m;
}

/// A hand mask unlike anything the grids propose.
cv::Mat handMask() {
  cv::Mat m(kH, kW, CV_8UC1, cv::Scalar(2));
  m.colRange(0, kW / 2).setTo(1);
  return m;
}

std::string bytesOf(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<fs::path> filesUnder(const fs::path& dir) {
  std::vector<fs::path> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out.push_back(fs::relative(e.path(), dir));
  std::sort(out.begin(), out.end());
  return out;
}

MovementEstimate estimate(int frame, double confidence) {
  MovementEstimate e;
  e.frame = frame;
  e.shiftX = 0;
  e.shiftY = 0;
  e.confidence = confidence;
  return e;
}

struct Fixture : digihead::test::WorkbenchFixture {
  std::unique_ptr<MainWindow> w;

  /// A 12-frame drive with a hand mask on frame 3, open, with a grid set of one Center frame.
  void open() {
    digihead::test::writeImageDrive(drive, 0, kFrames, cv::Size(kW, kH));
    AnnotationStore(drive / "annotations").writeMask(kHandFrame, handMask());
    w = std::make_unique<MainWindow>(&settings);
    ASSERT_TRUE(w->openDrive(qpath(drive), true));
    PGridSet set;
    set.add(0, halves());
    w->gridsPane()->setGrids(set);
  }
  void annotate() {
    ASSERT_GT(w->annotateDrive(Annotator::Grid), 0);
    ASSERT_TRUE(QTest::qWaitFor([&] { return !w->reviewQueue()->running(); }, 10000));
  }
  fs::path autoDir() const { return drive / "auto"; }
};

}  // namespace

TEST(ReviewLoop, AnnotateDriveWritesEveryFrameIntoAutoAndLeavesTheHandMasksAlone) {
  Fixture f;
  f.open();
  const std::string handBytes = bytesOf(f.drive / "annotations/regions/000003.png");
  const std::vector<fs::path> handFiles = filesUnder(f.drive / "annotations");
  f.annotate();

  const cv::Mat expected = makeGridAnnotator(*f.w->gridsPane()->grids())->annotate({}, 0, true).mask;
  for (int frame = 0; frame < kFrames; ++frame) {
    char name[16];
    std::snprintf(name, sizeof name, "%06d.png", frame);
    const cv::Mat mask = cv::imread((f.autoDir() / "regions" / name).string(), cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(mask.empty()) << name;
    EXPECT_EQ(cv::countNonZero(mask != expected), 0) << name;
    EXPECT_TRUE(fs::exists(f.autoDir() / "confidence" / name)) << name;
  }
  std::ifstream in(f.autoDir() / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(in);
  EXPECT_EQ(summary["format"], "digihead-auto-annotations");
  EXPECT_TRUE(summary["complete"].get<bool>());
  EXPECT_EQ(summary["annotator"], "grid");
  EXPECT_EQ(summary["frames"].size(), static_cast<std::size_t>(kFrames));
  // The hand annotations are as they were, byte for byte, and nothing was added to them.
  EXPECT_EQ(bytesOf(f.drive / "annotations/regions/000003.png"), handBytes);
  EXPECT_EQ(filesUnder(f.drive / "annotations"), handFiles);
  // Every frame has an auto mask; the hand-painted one is not in the queue.
  EXPECT_EQ(f.w->reviewQueue()->autoFrames(), static_cast<std::size_t>(kFrames));
  EXPECT_EQ(f.w->reviewQueue()->queue().size(), static_cast<std::size_t>(kFrames - 1));
  EXPECT_FALSE(f.w->reviewQueue()->doubtOf(kHandFrame).has_value());
  EXPECT_EQ(f.w->timeline()->doubt().size(), static_cast<std::size_t>(kFrames - 1));

  // A second run replaces its own files and still leaves the hand mask alone.
  f.annotate();
  EXPECT_EQ(bytesOf(f.drive / "annotations/regions/000003.png"), handBytes);
  EXPECT_EQ(filesUnder(f.drive / "annotations"), handFiles);
}

TEST(ReviewLoop, AnAutoFolderThatNoAutoRunMarkedIsRefusedAndKept) {
  Fixture f;
  f.open();
  fs::create_directories(f.autoDir());
  digihead::test::writeText(f.autoDir() / "notes.txt", "mine");
  QSignalSpy finished(f.w->reviewQueue(), &ReviewQueue::annotateFinished);
  f.annotate();
  ASSERT_EQ(finished.count(), 1);
  EXPECT_FALSE(finished.at(0).at(1).toBool());
  EXPECT_TRUE(finished.at(0).at(0).toString().contains("no auto-annotation run wrote")) << finished.at(0).at(0).toString().toStdString();
  EXPECT_EQ(filesUnder(f.autoDir()), std::vector<fs::path>{"notes.txt"});
  EXPECT_EQ(f.w->reviewQueue()->autoFrames(), 0u);
}

TEST(ReviewLoop, TheAutoLayerShowsWithItsConfidenceWhereNoHandMaskExists) {
  Fixture f;
  f.open();
  f.annotate();
  f.w->showPane(MainWindow::kRegionsPane);
  f.w->showFrame(5);
  ASSERT_TRUE(f.w->waitForFrame());
  CrayonCanvas* canvas = f.w->crayonPane()->canvas();
  ASSERT_TRUE(canvas->hasAutoLayer());
  // One frame behind each cell: P = 1 above, 0 below — sure, so alpha 140; teal and amber, not the hand's blue and red.
  EXPECT_EQ(canvas->autoLayerPixel(40, 5), qPremultiply(qRgba(kAutoSafeColor.red(), kAutoSafeColor.green(), kAutoSafeColor.blue(), 140)));
  EXPECT_EQ(canvas->autoLayerPixel(40, 40),
            qPremultiply(qRgba(kAutoUnsafeColor.red(), kAutoUnsafeColor.green(), kAutoUnsafeColor.blue(), 140)));
  EXPECT_EQ(qAlpha(canvas->autoLayerPixel(2, 5)), 0);  // no data: unsure, clear
  // The auto layer is never the mask: nothing is painted or unsaved.
  EXPECT_EQ(cv::countNonZero(canvas->mask()), 0);
  EXPECT_FALSE(f.w->crayonPane()->hasUnsavedChanges());

  // A hand mask wins.
  f.w->showFrame(kHandFrame);
  ASSERT_TRUE(f.w->waitForFrame());
  EXPECT_FALSE(canvas->hasAutoLayer());
  // The toggle.
  f.w->showFrame(5);
  ASSERT_TRUE(f.w->waitForFrame());
  ASSERT_TRUE(canvas->hasAutoLayer());
  f.w->actions()->showAutoLayer->setChecked(false);
  EXPECT_FALSE(canvas->hasAutoLayer());
  f.w->actions()->showAutoLayer->setChecked(true);
  EXPECT_TRUE(canvas->hasAutoLayer());
}

TEST(ReviewLoop, TheAutoLayerReadOffTheGuiThreadIsNeverAnotherFramesLayer) {
  Fixture f;
  f.open();
  f.annotate();
  // Frame 7's auto mask differs from the others': unsafe everywhere.
  ASSERT_TRUE(cv::imwrite((f.autoDir() / "regions" / "000007.png").string(), cv::Mat(kH, kW, CV_8UC1, cv::Scalar(kUnsafe))));
  const QRgb safe = qPremultiply(qRgba(kAutoSafeColor.red(), kAutoSafeColor.green(), kAutoSafeColor.blue(), 140));
  const QRgb unsafe = qPremultiply(qRgba(kAutoUnsafeColor.red(), kAutoUnsafeColor.green(), kAutoUnsafeColor.blue(), 140));
  CrayonCanvas* canvas = f.w->crayonPane()->canvas();
  f.w->showPane(MainWindow::kRegionsPane);
  f.w->showFrame(7);  // now decoded and cached, so showing it again is at once
  ASSERT_TRUE(f.w->waitForFrame());
  ASSERT_TRUE(canvas->hasAutoLayer());
  EXPECT_EQ(canvas->autoLayerPixel(40, 5), unsafe);
  f.w->showFrame(5);
  ASSERT_TRUE(f.w->waitForFrame());
  ASSERT_TRUE(canvas->hasAutoLayer());
  EXPECT_EQ(canvas->autoLayerPixel(40, 5), safe);
  // When frame 7 shows again, its layer is there or none is: never frame 5's.
  std::vector<QRgb> atShow;
  QObject::connect(f.w.get(), &MainWindow::frameShown, f.w.get(),
                   [&](int frame) { atShow.push_back(frame == 7 && canvas->hasAutoLayer() ? canvas->autoLayerPixel(40, 5) : 0); });
  f.w->showFrame(7);
  ASSERT_TRUE(f.w->waitForFrame());
  ASSERT_EQ(atShow.size(), 1u);
  EXPECT_NE(atShow.front(), safe);
  ASSERT_TRUE(canvas->hasAutoLayer());
  EXPECT_EQ(canvas->autoLayerPixel(40, 5), unsafe);
  // Back on frame 5, read again: safe.
  f.w->showFrame(5);
  ASSERT_TRUE(f.w->waitForFrame());
  EXPECT_EQ(canvas->autoLayerPixel(40, 5), safe);
}

TEST(ReviewLoop, TheQueueGoesMostDoubtfulFirstAndAcceptMakesAHandMask) {
  Fixture f;
  f.open();
  // Every frame the same class and the same regions: only movement confidence
  // (frame 7 unsure) and the distance to the hand frame 3 tell them apart.
  std::vector<MovementEstimate> detection;
  for (int frame = 0; frame < kFrames; ++frame) detection.push_back(estimate(frame, frame == 7 ? 0.1 : 1.0));
  f.w->session()->setDetectedMovement(detection);
  f.annotate();
  std::vector<int> order;
  for (const FrameDoubt& d : f.w->reviewQueue()->queue()) order.push_back(d.frame);
  EXPECT_EQ(order, (std::vector<int>{7, 11, 10, 9, 8, 0, 6, 1, 5, 2, 4}));
  EXPECT_GT(f.w->timeline()->doubt().at(7), f.w->timeline()->doubt().at(11));

  ASSERT_TRUE(digihead::test::showActive(*f.w));
  f.w->showPane(MainWindow::kMovementPane);
  QTest::keyClick(f.w.get(), Qt::Key_D);
  EXPECT_EQ(f.w->currentFrame(), 7);
  EXPECT_EQ(f.w->tabs()->currentIndex(), MainWindow::kRegionsPane);  // reviewing is painting
  QTest::keyClick(f.w.get(), Qt::Key_D);
  EXPECT_EQ(f.w->currentFrame(), 11);
  QTest::keyClick(f.w.get(), Qt::Key_D, Qt::ShiftModifier);
  EXPECT_EQ(f.w->currentFrame(), 7);
  ASSERT_TRUE(f.w->waitForFrame());

  // Accept: the auto mask is saved as the hand mask, as one undo step.
  const cv::Mat autoMask = f.w->reviewQueue()->autoMask(7);
  QTest::keyClick(f.w.get(), Qt::Key_A, Qt::ShiftModifier);
  const cv::Mat saved = AnnotationStore(f.drive / "annotations").readMask(7);
  ASSERT_FALSE(saved.empty());
  EXPECT_EQ(cv::countNonZero(saved != autoMask), 0);
  EXPECT_EQ(f.w->crayonPane()->undoStack()->count(), 1);
  EXPECT_FALSE(f.w->crayonPane()->hasUnsavedChanges());
  EXPECT_FALSE(f.w->reviewQueue()->doubtOf(7).has_value());  // reviewed: out of the queue
  EXPECT_FALSE(f.w->crayonPane()->canvas()->hasAutoLayer());  // the hand mask wins now
  // The next doubtful frame is the one that moved up into its place.
  QTest::keyClick(f.w.get(), Qt::Key_D);
  EXPECT_EQ(f.w->currentFrame(), 11);

  // Accept never replaces a hand mask.
  const std::string handBytes = bytesOf(f.drive / "annotations/regions/000003.png");
  f.w->showFrame(kHandFrame);
  ASSERT_TRUE(f.w->waitForFrame());
  EXPECT_FALSE(f.w->acceptAutoMask());
  EXPECT_EQ(bytesOf(f.drive / "annotations/regions/000003.png"), handBytes);
}

namespace {

/// A pixel annotator that holds its calls after the first few until released,
/// so a test can cancel a run in the middle.
class GatedAnnotator final : public FrameAnnotator {
 public:
  GatedAnnotator(std::unique_ptr<FrameAnnotator> inner, std::atomic<int>& calls, std::atomic<bool>& release)
      : m_inner(std::move(inner)), m_calls(calls), m_release(release) {}
  Annotator kind() const override { return Annotator::Classifier; }
  const MovementClassifier& classifier() const override { return m_inner->classifier(); }
  bool readsPixels() const override { return true; }
  void checkFrameSize(cv::Size size) const override { m_inner->checkFrameSize(size); }
  FrameAnnotation annotate(const cv::Mat&, MovementClass cls, bool withConfidence) const override {
    if (++m_calls > 4)
      while (!m_release) std::this_thread::yield();
    return m_inner->annotate({}, cls, withConfidence);
  }

 private:
  std::unique_ptr<FrameAnnotator> m_inner;
  std::atomic<int>& m_calls;
  std::atomic<bool>& m_release;
};

}  // namespace

TEST(ReviewLoop, ACancelledRunLeavesOnlyWholeFilesAndTheQueueHoldsThem) {
  digihead::test::TempDir tmp;
  const fs::path drive = tmp / "drive";
  constexpr int kMany = 200;
  digihead::test::writeImageDrive(drive, 0, kMany, cv::Size(kW, kH));
  PGridSet set;
  set.add(0, halves());
  std::atomic<int> calls{0};
  std::atomic<bool> release{false};
  JobRunner jobs;
  ReviewQueue queue(&jobs);
  queue.setDrive(Drive::open(drive));
  const int id = queue.annotate(std::make_shared<GatedAnnotator>(makeGridAnnotator(set), calls, release), {});
  ASSERT_GT(id, 0);
  ASSERT_TRUE(QTest::qWaitFor([&] { return calls > 4; }, 10000));
  QSignalSpy finished(&queue, &ReviewQueue::annotateFinished);
  jobs.cancel(id);
  release = true;
  ASSERT_TRUE(QTest::qWaitFor([&] { return finished.count() == 1; }, 10000));
  EXPECT_FALSE(finished.at(0).at(1).toBool());
  // Only whole frame files (no temporaries), each a mask of the frame size; fewer than the drive's frames.
  const fs::path dir = drive / "auto";
  std::size_t masks = 0;
  for (const fs::path& p : filesUnder(dir)) {
    if (p == "summary.json") continue;
    ASSERT_EQ(p.extension(), ".png") << p;
    const cv::Mat m = cv::imread((dir / p).string(), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(m.size(), cv::Size(kW, kH)) << p;
    ASSERT_EQ(m.type(), CV_8UC1) << p;
    if (p.parent_path() == "regions") ++masks;
  }
  EXPECT_LT(masks, static_cast<std::size_t>(kMany));
  std::ifstream in(dir / "summary.json");
  EXPECT_FALSE(nlohmann::json::parse(in)["complete"].get<bool>());
  // The queue is reloaded with exactly the frames written.
  ASSERT_TRUE(QTest::qWaitFor([&] { return jobs.runningCount() == 0; }, 10000));
  EXPECT_EQ(queue.autoFrames(), masks);
}

TEST(ReviewLoop, ASavedCorrectionRebuildsTheGridsAndReannotatesInTheBackground) {
  Fixture f;
  digihead::test::writeImageDrive(f.drive, 0, kFrames, cv::Size(kW, kH));
  AnnotationStore(f.drive / "annotations").writeMask(kHandFrame, handMask());
  // Every frame dotted at the centre: Center, whichever frames the grids are built from.
  MovementDots dots;
  for (int frame = 0; frame < kFrames; ++frame) dots.set({frame, kW / 2.0, kH / 2.0, {}});
  AnnotationStore(f.drive / "annotations").writeMovement(dots);
  f.w = std::make_unique<MainWindow>(&f.settings);
  ASSERT_TRUE(f.w->openDrive(qpath(f.drive), true));
  f.w->reviewQueue()->setRelearnDelay(50);
  SweepSources sources;
  sources.trainClasses = sources.testClasses = HandDots{};
  f.w->gridsPane()->setSources(sources);
  // Grids from the one hand mask (left half safe, right half unsafe), every frame annotated with them.
  ASSERT_GT(f.w->gridsPane()->buildFromDrive(qpath(f.drive)), 0);
  ASSERT_TRUE(QTest::qWaitFor([&] { return f.w->gridsPane()->grids().has_value(); }, 10000));
  f.annotate();
  ASSERT_EQ(f.w->reviewQueue()->autoMask(7).at<uchar>(10, 5), kSafe);

  // The annotator says the left half of frame 5 is unsafe: the two masks now disagree there.
  f.w->showPane(MainWindow::kRegionsPane);
  f.w->showFrame(5);
  ASSERT_TRUE(f.w->waitForFrame());
  ASSERT_TRUE(f.w->crayonPane()->startFrom(cv::Mat(kH, kW, CV_8UC1, cv::Scalar(kUnsafe)), "correct"));
  ASSERT_TRUE(f.w->crayonPane()->save());
  // Rebuilt and re-annotated by jobs, while the event loop runs: the left half is unsure, the right still unsafe.
  ASSERT_TRUE(QTest::qWaitFor(
      [&] {
        const cv::Mat m = f.w->reviewQueue()->autoMask(7);
        return !f.w->reviewQueue()->running() && !m.empty() && m.at<uchar>(10, 5) == kUnannotated;
      },
      10000));
  const cv::Mat m = f.w->reviewQueue()->autoMask(7);
  EXPECT_EQ(m.at<uchar>(10, kW - 5), kUnsafe);
  EXPECT_EQ(f.w->gridsPane()->framesBehind(0), 2u);
  EXPECT_FALSE(f.w->reviewQueue()->relearnPending());
  // Both hand masks are as painted.
  EXPECT_EQ(cv::countNonZero(AnnotationStore(f.drive / "annotations").readMask(5) != kUnsafe), 0);
  EXPECT_EQ(cv::countNonZero(AnnotationStore(f.drive / "annotations").readMask(kHandFrame) != handMask()), 0);

  // Switched off, a correction changes nothing else.
  f.w->actions()->learnFromCorrections->setChecked(false);
  f.w->showFrame(8);
  ASSERT_TRUE(f.w->waitForFrame());
  ASSERT_TRUE(f.w->crayonPane()->startFrom(cv::Mat(kH, kW, CV_8UC1, cv::Scalar(kSafe)), "correct"));
  ASSERT_TRUE(f.w->crayonPane()->save());
  EXPECT_FALSE(f.w->reviewQueue()->relearnScheduled());
  EXPECT_FALSE(f.w->reviewQueue()->relearnPending());
  EXPECT_EQ(f.w->jobs()->runningCount(), 0);
  EXPECT_EQ(f.w->gridsPane()->framesBehind(0), 2u);
}

TEST(ReviewLoop, OpeningAnotherDriveEndsAnAnnotateDriveRunBeforeItWritesIntoTheOldOne) {
  digihead::test::WorkbenchFixture f;
  // Long enough that the open lands mid-run even on a loaded machine, where the
  // GUI thread may take seconds to see the run's first progress: 3,000 frames,
  // hard links to 10 images (written quickly; each is still decoded).
  constexpr int kMany = 3000, kImages = 10, kBigW = 320, kBigH = 240;
  digihead::test::writeImageDrive(f.drive, 0, kImages, cv::Size(kBigW, kBigH));
  for (int i = kImages; i < kMany; ++i) {
    char from[32], to[32];
    std::snprintf(from, sizeof from, "%06d.png", i % kImages);
    std::snprintf(to, sizeof to, "%06d.png", i);
    fs::create_hard_link(f.drive / "frames" / from, f.drive / "frames" / to);
  }
  const fs::path other = f.tmp / "other";
  digihead::test::writeImageDrive(other, 0, 10, cv::Size(kBigW, kBigH));
  MainWindow w(&f.settings);
  ASSERT_TRUE(w.openDrive(qpath(f.drive), true));
  cv::Mat grid(kBigH, kBigW, CV_8UC1, cv::Scalar(1));
  grid.rowRange(kBigH / 2, kBigH).setTo(2);
  PGridSet set;
  set.add(0, grid);
  w.gridsPane()->setGrids(set);
  // The other drive is opened once a few frames are written, while the run goes on.
  bool opened = false, runningAtOpen = false, runningAfterOpen = true;
  std::vector<fs::path> filesAtOpen;
  int job = 0;
  QObject::connect(w.jobs(), &JobRunner::jobProgress, &w, [&](int id, qint64 done, qint64) {
    if (opened || id != job || done < 3) return;
    runningAtOpen = !w.jobs()->title(job).isEmpty();
    opened = w.openDrive(qpath(other), true);
    runningAfterOpen = !w.jobs()->title(job).isEmpty();
    filesAtOpen = filesUnder(f.drive / "auto");
  });
  job = w.annotateDrive(Annotator::Grid);
  ASSERT_GT(job, 0);
  ASSERT_TRUE(QTest::qWaitFor([&] { return opened; }, 20000));
  EXPECT_TRUE(runningAtOpen);
  EXPECT_FALSE(runningAfterOpen);  // ended before openDrive() returned
  EXPECT_FALSE(w.reviewQueue()->running());
  ASSERT_TRUE(QTest::qWaitFor([&] { return w.jobs()->runningCount() == 0; }, 20000));
  QCoreApplication::processEvents();
  // Nothing was written into the old drive after it was let go of; what was is whole.
  EXPECT_EQ(filesUnder(f.drive / "auto"), filesAtOpen);
  std::size_t masks = 0;
  for (const fs::path& p : filesAtOpen) {
    if (p == "summary.json") continue;
    const cv::Mat m = cv::imread((f.drive / "auto" / p).string(), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(m.size(), cv::Size(kBigW, kBigH)) << p;
    masks += p.parent_path() == "regions";
  }
  EXPECT_GE(masks, 3u);
  EXPECT_LT(masks, static_cast<std::size_t>(kMany));
  EXPECT_FALSE(fs::exists(other / "auto"));
  EXPECT_EQ(w.reviewQueue()->autoFrames(), 0u);  // the new drive's queue holds nothing of the old one
}

TEST(ReviewLoop, TheTimelinesDoubtRowSpansTheDrivesRangeOfDoubt) {
  TimelineWidget t;
  t.setRange(0, 9);
  t.resize(408, 46);
  t.setDoubt({{1, 0.1}, {5, 0.3}, {8, 0.2}});  // doubts as real drives give them: close together
  EXPECT_DOUBLE_EQ(t.doubtBrightness(0.1), TimelineWidget::kMinDoubtBrightness);
  EXPECT_DOUBLE_EQ(t.doubtBrightness(0.2), 0.6);
  EXPECT_DOUBLE_EQ(t.doubtBrightness(0.3), 1.0);
  const QImage img = t.grab().toImage();
  const int y = static_cast<int>(4 + 38.0 * 7 / 8);  // the middle of the fourth row of the track (4 … 42)
  auto at = [&](int frame) { return img.pixelColor(static_cast<int>(t.xOf(frame)), y); };
  auto scaled = [](double k) {
    return QColor::fromRgbF(kDoubtColor.redF() * k, kDoubtColor.greenF() * k, kDoubtColor.blueF() * k);
  };
  EXPECT_EQ(at(5), kDoubtColor);  // the most doubtful frame: full magenta
  EXPECT_EQ(at(8), scaled(0.6));
  EXPECT_EQ(at(1), scaled(TimelineWidget::kMinDoubtBrightness));
  EXPECT_EQ(at(3), QColor(40, 42, 46));  // no doubt (a hand frame): the track
  t.setDoubt({{2, 0.25}});  // one level of doubt: shown in full
  EXPECT_DOUBLE_EQ(t.doubtBrightness(0.25), 1.0);
}
