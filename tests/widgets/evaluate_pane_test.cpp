#include <gtest/gtest.h>

#include <QChartView>
#include <QDockWidget>
#include <QLabel>
#include <QLayout>
#include <QPushButton>
#include <QScrollArea>
#include <QSignalSpy>
#include <QElapsedTimer>
#include <QDoubleSpinBox>
#include <QFile>
#include <QGraphicsScene>
#include <QGraphicsTextItem>
#include <QLineSeries>
#include <QSlider>
#include <QStyle>
#include <QTableWidget>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "actions/workbench_settings.h"
#include "drive/annotation_store.h"
#include "drive/drive.h"
#include "eval/sweep.h"
#include "eval/sweep_drives.h"
#include "jobs/job_runner.h"
#include "main_window.h"
#include "movement/calibrated_drive_movement.h"
#include "movement/drive_movement_detection.h"
#include "movement/movement_evaluation.h"
#include "panes/evaluate_pane.h"
#include "test_support.h"
#include "views/frame_view.h"
#include "views/image_convert.h"
#include "views/overlay_colors.h"
#include "widget_test_support.h"

using namespace digihead;
using digihead::test::qpath;

namespace {

constexpr int kW = 64, kH = 48;

/// This process's peak resident memory (VmHWM), in MiB; 0 where unknown.
double peakResidentMiB() {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("VmHWM:", 0) == 0) return std::strtod(line.c_str() + 6, nullptr) / 1024;
  return 0;
}

/// A drive with 20 hand-annotated frames of varied classes and masks, so
/// accuracy and completeness move with both sliders.
struct EvalFixture {
  digihead::test::TempDir tmp;
  std::filesystem::path drive = tmp / "drive";
  SweepSources sources;
  EvalFixture() {
    digihead::test::writeImageDrive(drive, 0, 60, cv::Size(kW, kH));
    AnnotationStore store(drive / "annotations");
    MovementDots dots;
    const int offsets[] = {0, 3, -3, 6, 0, -6, 2};
    for (int f = 0; f < 60; f += 3) {
      cv::Mat m(kH, kW, CV_8UC1, cv::Scalar(0));
      for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
          const bool left = x < 14 + (f % 9) * 3 + (y % 4);
          const bool right = x > 40 + (f % 5) * 3 - (y % 3);
          m.at<uchar>(y, x) = left ? 1 : right ? 2 : ((x + y + f) % 7 == 0 ? 1 : 0);
        }
      store.writeMask(f, m);
      dots.set({f, 31.5 + offsets[(f / 3) % 7], 20, {}});
    }
    store.writeMovement(dots);
    sources.trainClasses = HandDots{};
    sources.testClasses = HandDots{};
  }
  SweepOptions options(int repeats) const {
    SweepOptions so;
    so.cell = 4;
    so.repeats = repeats;
    so.modes = {GridMode::Thesis};
    return so;
  }
};

struct CorePoint {
  double accuracy, completeness;
};

/// What `digihead-cli sweep` reports for one point (thesis mode, thesis protocol).
CorePoint corePoint(const SweepData& data, SweepOptions so, double subsample, double threshold) {
  so.thresholds = {threshold};
  so.subsamples = {subsample};
  const SweepResult r = runSweep(data, so);
  for (const SweepPoint& p : r.points)
    if (p.protocol == "thesis") return {p.accuracy.mean, p.completeness.mean};
  ADD_FAILURE() << "no thesis point";
  return {};
}

QString percent(double v) { return QStringLiteral("%1%").arg(100 * v, 0, 'f', 2); }

/// Widget position of a slider's handle centre.
QPoint handleCentre(const QSlider* s) {
  const int len = s->style()->pixelMetric(QStyle::PM_SliderLength, nullptr, s);
  const int x = QStyle::sliderPositionFromValue(s->minimum(), s->maximum(), s->value(), s->width() - len) + len / 2;
  return {x, s->height() / 2};
}

struct LoadedPane {
  EvalFixture fx;
  JobRunner jobs;
  EvaluatePane pane;
  std::optional<SweepData> data;
  explicit LoadedPane(int repeats = 3) {
    pane.setJobRunner(&jobs);
    pane.setSources(fx.sources);
    pane.setRepeats(repeats);
    pane.setCellSize(4);
    pane.setTrainDrive(qpath(fx.drive));
    pane.setTestDrive(qpath(fx.drive));
    pane.resize(1300, 850);
    pane.show();
    const Drive d = Drive::open(fx.drive);
    data.emplace(SweepData::load({sweepTrainDrive(d, fx.sources)}, {sweepTestDrive(d, fx.sources)}, fx.options(repeats)));
  }
  bool load() {
    if (pane.load() <= 0) return false;
    return QTest::qWaitFor([&] { return pane.isLoaded(); }, 10000) && settle();
  }
  /// Lets the background draws and the deferred chart/preview update land.
  bool settle() { return QTest::qWaitFor([&] { return pane.isUpToDate(); }, 10000); }
};

}  // namespace

TEST(EvaluatePane, MovingTheSlidersShowsExactlyWhatCoreComputesForThatPoint) {
  LoadedPane t;
  ASSERT_TRUE(t.load());
  ASSERT_EQ(t.pane.data()->trainFrames().size(), 20u);
  const SweepOptions so = t.fx.options(3);
  auto check = [&](const char* where) {
    ASSERT_TRUE(t.settle()) << where;
    const CorePoint p = corePoint(*t.data, so, t.pane.subsample(), t.pane.threshold());
    EXPECT_DOUBLE_EQ(t.pane.shownAccuracy(), p.accuracy) << where;
    EXPECT_DOUBLE_EQ(t.pane.shownCompleteness(), p.completeness) << where;
    EXPECT_TRUE(t.pane.accuracyText().startsWith(percent(p.accuracy))) << where << ": " << t.pane.accuracyText().toStdString();
    EXPECT_TRUE(t.pane.completenessText().startsWith(percent(p.completeness))) << where;
  };
  check("initial point");
  EXPECT_DOUBLE_EQ(t.pane.threshold(), 0.90);
  EXPECT_DOUBLE_EQ(t.pane.subsample(), 0.10);

  // Keyboard on the threshold slider: 0.90 → 0.93, then down to 0.51.
  QSlider* ts = t.pane.thresholdSlider();
  ts->setFocus();
  for (int i = 0; i < 3; ++i) QTest::keyClick(ts, Qt::Key_Right);
  EXPECT_DOUBLE_EQ(t.pane.threshold(), 0.93);
  EXPECT_DOUBLE_EQ(t.pane.thresholdSpin()->value(), 0.93);
  check("threshold 0.93");
  QTest::keyClick(ts, Qt::Key_Home);
  QTest::keyClick(ts, Qt::Key_Right);
  EXPECT_DOUBLE_EQ(t.pane.threshold(), 0.51);
  check("threshold 0.51");

  // Drag the sub-sample handle: the numbers follow every move, before the release.
  QSlider* ss = t.pane.subsampleSlider();
  QPoint at = handleCentre(ss);
  QTest::mousePress(ss, Qt::LeftButton, {}, at);
  int moved = 0;
  double lastRate = t.pane.subsample();
  for (int step = 0; step < 4; ++step) {
    at += QPoint(ss->width() / 6, 0);
    QTest::mouseMove(ss, at);
    if (t.pane.subsample() != lastRate) {
      ++moved;
      lastRate = t.pane.subsample();
      check("while dragging the sub-sample");
    }
  }
  QTest::mouseRelease(ss, Qt::LeftButton, {}, at);
  EXPECT_GE(moved, 3);
  EXPECT_GT(t.pane.subsample(), 0.5);
  EXPECT_DOUBLE_EQ(t.pane.subsampleSpin()->value(), t.pane.subsample());

  // Typing into the threshold spin box moves the slider and the point.
  QDoubleSpinBox* spin = t.pane.thresholdSpin();
  spin->setFocus();
  spin->selectAll();
  QTest::keyClicks(spin, "0.77");
  QTest::keyClick(spin, Qt::Key_Enter);
  EXPECT_EQ(ts->value(), 77);
  check("typed threshold 0.77");
  EXPECT_GE(t.pane.lastUpdateMs(), 0.0);
}

TEST(EvaluatePane, TablesChartsAndExportsFollowTheSweep) {
  LoadedPane t(2);
  ASSERT_TRUE(t.load());
  ASSERT_TRUE(QTest::qWaitFor([&] { return t.pane.tableResult().has_value(); }, 20000));
  const SweepOptions so = t.fx.options(2);
  QTableWidget* acc = t.pane.accuracyTable();
  QTableWidget* comp = t.pane.completenessTable();
  ASSERT_EQ(acc->rowCount(), 8);
  ASSERT_EQ(acc->columnCount(), 6);
  EXPECT_EQ(acc->horizontalHeaderItem(5)->text(), "0.98");
  EXPECT_EQ(acc->verticalHeaderItem(1)->text(), "0.1");
  const CorePoint p = corePoint(*t.data, so, 0.1, 0.7);
  EXPECT_EQ(acc->item(1, 2)->text(), percent(p.accuracy));
  EXPECT_EQ(comp->item(1, 2)->text(), percent(p.completeness));
  // Completeness at threshold 0.5 is 100 % (every cell classified): the top of the colour scale.
  EXPECT_EQ(comp->item(0, 0)->text(), "100.00%");
  EXPECT_NEAR(comp->item(0, 0)->background().color().hueF(), 1.0 / 3, 0.01);
  double lowest = 2;
  int lr = 0, lc = 0;
  for (int r = 0; r < comp->rowCount(); ++r)
    for (int c = 0; c < comp->columnCount(); ++c)
      if (comp->item(r, c)->data(Qt::UserRole).toDouble() < lowest) {
        lowest = comp->item(r, c)->data(Qt::UserRole).toDouble();
        lr = r;
        lc = c;
      }
  EXPECT_EQ(comp->item(lr, lc)->background().color(), EvaluatePane::scoreColor(lowest));

  // The chart against the threshold has a point per threshold 0.50 … 0.99; against the rate one per rate.
  auto series = [](QChartView* v, int i) { return static_cast<QLineSeries*>(v->chart()->series().at(i)); };
  EXPECT_EQ(series(t.pane.thresholdChart(), 1)->count(), 50);  // completeness is defined everywhere
  EXPECT_NEAR(series(t.pane.thresholdChart(), 1)->at(0).y(), 100.0, 1e-9);
  EXPECT_EQ(series(t.pane.subsampleChart(), 1)->count(), 11);

  digihead::test::TempDir out;
  const QString csv = qpath(out / "tables.csv");
  ASSERT_TRUE(t.pane.exportTablesCsv(csv));
  const std::string text = digihead::test::readText(out / "tables.csv");
  EXPECT_EQ(text.substr(0, text.find('\n')), "accuracy,0.5,0.6,0.7,0.8,0.9,0.98");
  EXPECT_NE(text.find("\ncompleteness,0.5,0.6,0.7,0.8,0.9,0.98\n0.05,1.000000,"), std::string::npos);
  ASSERT_TRUE(t.pane.exportChart(t.pane.thresholdChart(), qpath(out / "t.png")));
  ASSERT_TRUE(t.pane.exportChart(t.pane.subsampleChart(), qpath(out / "s.svg")));
  const QImage png(qpath(out / "t.png"));
  ASSERT_FALSE(png.isNull());
  EXPECT_GE(png.width(), 640);
  EXPECT_NE(digihead::test::readText(out / "s.svg").find("<svg"), std::string::npos);
}

TEST(EvaluatePane, ExportsRefuseTheDrivesAnnotationsAndTruth) {
  LoadedPane t(1);
  const std::filesystem::path regions = t.fx.drive / "annotations" / "regions";
  const QString why = t.pane.exportRefusal(qpath(regions / "tables.csv"));
  EXPECT_TRUE(why.contains("is inside the hand annotations of drive")) << why.toStdString();
  EXPECT_FALSE(t.pane.exportTablesCsv(qpath(regions / "tables.csv")));
  EXPECT_FALSE(t.pane.exportChart(t.pane.thresholdChart(), qpath(regions / "000000.png")));
  EXPECT_FALSE(std::filesystem::exists(regions / "tables.csv"));
  EXPECT_EQ(AnnotationStore(t.fx.drive / "annotations").readMask(0).at<uchar>(0, 0), 1);  // the hand mask is intact
  EXPECT_TRUE(t.pane.exportRefusal(qpath(t.fx.drive / "truth" / "t.svg")).contains("ground truth"));
  // Beside the drive's folders it is written.
  EXPECT_TRUE(t.pane.exportRefusal(qpath(t.fx.drive / "tables.csv")).isEmpty());
  EXPECT_TRUE(t.pane.exportTablesCsv(qpath(t.fx.drive / "tables.csv")));
}

TEST(EvaluatePane, PreviewsTheCurrentFrameAutoAnnotatedAtTheChosenPoint) {
  LoadedPane t(1);
  ASSERT_TRUE(t.load());
  const QImage frame = toQImage(digihead::test::numberedFrame(7, cv::Size(kW, kH)));
  t.pane.setPreviewFrame(7, frame, 3.0);  // Right class (shift +3 px on a 64-px frame)
  const cv::Mat& labels = t.pane.previewLabels();
  ASSERT_EQ(labels.cols, kW);
  ASSERT_EQ(labels.rows, kH);
  // Core's grid for that class and draw, thresholded by the same rule.
  const SweepOptions so = t.fx.options(1);
  const SweepEvaluator ev(*t.data, so);
  const auto grids = ev.classGrids(ev.sumTraining(sweepDraw(ev, t.pane.subsample(), so.seed, 0)), GridMode::Thesis, 0);
  const MovementClassifier k;
  const auto& cells = grids[static_cast<std::size_t>(k.index(k.classify(3.0, kW)))];
  const ThresholdRule rule(t.pane.threshold());
  int safe = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const int expected =
          y < kH / 2 ? 0 : static_cast<int>(rule.classify(cells[static_cast<std::size_t>((y / 4 - 6) * 16 + x / 4)], so.weights));
      ASSERT_EQ(labels.at<uchar>(y, x), expected) << x << "," << y;
      safe += expected == 1;
    }
  ASSERT_GT(safe, 0);
  // Safe pixels are the frame blended with the safe colour.
  const QImage shown = t.pane.preview()->image();
  const QRgb under = frame.pixel(1, kH - 1), over = shown.pixel(1, kH - 1);
  ASSERT_EQ(labels.at<uchar>(kH - 1, 1), 1);
  EXPECT_EQ(qBlue(over), static_cast<int>(std::lround(0.55 * qBlue(under) + 0.45 * kSafeColor.blue())));
  EXPECT_EQ(qRed(over), static_cast<int>(std::lround(0.55 * qRed(under) + 0.45 * kSafeColor.red())));
  EXPECT_EQ(shown.pixel(5, 5), frame.convertToFormat(QImage::Format_RGB32).pixel(5, 5));  // outside the ROI: untouched
  // Moving the threshold re-annotates the preview.
  t.pane.thresholdSlider()->setValue(50);
  ASSERT_TRUE(t.settle());
  int classified = 0;
  for (int y = kH / 2; y < kH; ++y)
    for (int x = 0; x < kW; ++x) classified += t.pane.previewLabels().at<uchar>(y, x) != 0;
  EXPECT_EQ(classified, kW * kH / 2);  // at 0.5 every cell is classified
}

TEST(EvaluatePane, AMissingDriveFailsTheLoadWithAMessage) {
  JobRunner jobs;
  EvaluatePane pane;
  pane.setJobRunner(&jobs);
  pane.setTrainDrive("/nonexistent/drive");
  pane.setTestDrive("/nonexistent/drive");
  QString message;
  QObject::connect(&pane, &EvaluatePane::loadFailed, [&](const QString& m) { message = m; });
  ASSERT_GT(pane.load(), 0);
  jobs.waitForAll();
  EXPECT_FALSE(pane.isLoaded());
  EXPECT_FALSE(message.isEmpty());
}

// A measurement, not a timed assertion: what one slider move costs on the GUI
// thread (evaluate the point, redraw the curve on a sub-sample move, re-annotate
// the preview). DIGIHEAD_EVAL_DRIVE=path measures on a drive with truth masks
// (train and test on its truth, as `--grab-sources truth` does).
TEST(EvaluatePane, Figure_CostOfALiveSliderMove) {
  std::optional<EvalFixture> fx;
  JobRunner jobs;
  EvaluatePane pane;
  pane.setJobRunner(&jobs);
  const QString env = qgetenv("DIGIHEAD_EVAL_DRIVE");
  SweepSources src;
  QString dir = env;
  if (env.isEmpty()) {
    fx.emplace();
    src = fx->sources;
    dir = qpath(fx->drive);
  } else {
    src.trainMasks = src.gold = MaskSource::Truth;
    src.trainClasses = src.testClasses = TruthDots{};
    src.testFrames = TestFrames::All;
  }
  pane.setSources(src);
  pane.setTrainDrive(dir);
  pane.setTestDrive(dir);
  pane.resize(1300, 850);
  pane.show();
  bool tables = false;
  QObject::connect(&pane, &EvaluatePane::tablesReady, [&] { tables = true; });
  QElapsedTimer load;
  load.start();
  ASSERT_GT(pane.load(), 0);
  // A drive given by DIGIHEAD_EVAL_DRIVE may be an hour long (108,000 frames: minutes to
  // load); DIGIHEAD_EVAL_TIMEOUT_S bounds the wait, 3 hours unless set.
  int loadTimeoutMs = 120000;
  if (!env.isEmpty()) {
    bool ok = false;
    const int s = qEnvironmentVariableIntValue("DIGIHEAD_EVAL_TIMEOUT_S", &ok);
    loadTimeoutMs = ok && s > 0 ? s * 1000 : 3 * 3600 * 1000;
  }
  const int stepTimeoutMs = env.isEmpty() ? 20000 : loadTimeoutMs;  // a move re-scores every test frame
  ASSERT_TRUE(QTest::qWaitFor([&] { return pane.isLoaded(); }, loadTimeoutMs));
  const double loadMs = static_cast<double>(load.elapsed());
  const double loadPeakMiB = peakResidentMiB();
  if (!env.isEmpty()) {  // a long drive: the load's figures at once, before the minutes of slider moves
    std::printf("[ measure  ] loaded %s in %.0f ms, peak resident memory (VmHWM) %.1f MiB\n", env.toStdString().c_str(),
                loadMs, loadPeakMiB);
    std::fflush(stdout);
  }
  const Drive d = Drive::open(dir.toStdString());
  const QImage frame = toQImage(d.openFrames()->read(d.openFrames()->lastFrame(), FrameMode::Color));
  pane.setPreviewFrame(0, frame, 0.0);
  ASSERT_TRUE(QTest::qWaitFor([&] { return pane.isUpToDate(); }, stepTimeoutMs));
  // GUI-thread time per move: the point, then the deferred curve + preview.
  double worstT = 0, sumT = 0, worstS = 0, sumS = 0, worstWait = 0, sumWait = 0;
  int nT = 0, nS = 0;
  for (int v = 50; v <= 99; v += 3) {
    pane.thresholdSlider()->setValue(v);
    const double sync = pane.lastUpdateMs();
    ASSERT_TRUE(QTest::qWaitFor([&] { return pane.isUpToDate(); }, stepTimeoutMs));
    worstT = std::max(worstT, std::max(sync, pane.lastDeferredMs()));
    sumT += sync + pane.lastDeferredMs();
    ++nT;
  }
  for (int v = 5; v <= 100; v += 5) {
    QElapsedTimer wait;
    wait.start();
    pane.subsampleSlider()->setValue(v);
    const double sync = pane.lastUpdateMs();
    ASSERT_TRUE(QTest::qWaitFor([&] { return pane.isUpToDate(); }, stepTimeoutMs));
    const double shown = static_cast<double>(wait.nsecsElapsed()) / 1e6;
    worstS = std::max(worstS, std::max({sync, pane.lastUpdateMs(), pane.lastDeferredMs()}));
    sumS += sync + pane.lastUpdateMs() + pane.lastDeferredMs();
    worstWait = std::max(worstWait, shown);
    sumWait += shown;
    ++nS;
  }
  // A given drive: the tables' sweep (started at load, in the background) is part of the
  // pane's cost too, so its memory is in the peak.
  if (!env.isEmpty()) {
    ASSERT_TRUE(QTest::qWaitFor([&] { return tables; }, loadTimeoutMs));
  }
  const std::string tablesNote =
      env.isEmpty() ? std::string()
                    : QStringLiteral(" and the tables' sweep (tables %1 s after the load began)")
                          .arg(static_cast<double>(load.elapsed()) / 1000, 0, 'f', 1)
                          .toStdString();
  std::printf("[ measure  ] evaluate pane on %s: load %.0f ms (%zu train / %zu test frames, %d draws)\n"
              "[ measure  ]   threshold move: GUI thread %.2f ms mean, longest single step %.2f ms\n"
              "[ measure  ]   sub-sample move: GUI thread %.2f ms mean, longest single step %.2f ms; new draws shown after "
              "%.1f ms mean, %.1f ms worst (background)\n"
              "[ measure  ]   peak resident memory (VmHWM) %.1f MiB at load, %.1f MiB after the slider moves%s\n",
              env.isEmpty() ? "the test drive" : env.toStdString().c_str(), loadMs, pane.data()->trainFrames().size(),
              pane.data()->testFrames().size(), pane.options().repeats, sumT / nT, worstT, sumS / nS, worstS, sumWait / nS,
              worstWait, loadPeakMiB, peakResidentMiB(), tablesNote.c_str());
  jobs.cancelAll();
  jobs.waitForAll();
  EXPECT_GT(nS, 0);
}

TEST(EvaluatePane, ScoresTheMovementDetectorsAgainstTheGoldDots) {
  EvalFixture fx;
  JobRunner jobs;
  EvaluatePane pane;
  pane.setJobRunner(&jobs);
  pane.setTrainDrive(qpath(fx.drive));
  pane.setTestDrive(qpath(fx.drive));
  bool scored = false;
  QObject::connect(&pane, &EvaluatePane::movementScored, [&] { scored = true; });
  ASSERT_GT(pane.scoreMovement(), 0);
  ASSERT_TRUE(QTest::qWaitFor([&] { return scored; }, 20000));
  // Core's own score of the same estimates.
  const Drive d = Drive::open(fx.drive);
  const cv::Size size(kW, kH);
  const std::vector<GoldMovement> gold = goldFromDots(AnnotationStore(d.annotationsDir()).readMovement(size), size);
  std::vector<int> frames;
  for (const GoldMovement& g : gold) frames.push_back(g.frame);
  DriveDetectionOptions options;
  options.workers = 1;
  const MovementScore klt = scoreMovement(gold, detectDriveMovement(d, "klt", options, frames, {}), kW);
  CalibratedMethodOptions calibrated;
  calibrated.detection = options;
  const MovementScore kltCal = scoreMovement(gold, calibratedMethodEstimates(d, "klt-cal", frames, calibrated, {}), kW);
  QTableWidget* t = pane.movementTable();
  ASSERT_EQ(t->rowCount(), 3);
  EXPECT_EQ(t->item(1, 1)->text(), "klt");
  EXPECT_EQ(t->item(1, 2)->text(), "20");
  EXPECT_EQ(t->item(1, 3)->text(), QStringLiteral("%1%").arg(100 * klt.errorAdjacent, 0, 'f', 2));
  EXPECT_EQ(t->item(1, 4)->text(), QStringLiteral("%1%").arg(100 * klt.errorExact, 0, 'f', 2));
  EXPECT_EQ(t->item(2, 1)->text(), "klt-cal");
  EXPECT_EQ(t->item(2, 4)->text(), QStringLiteral("%1%").arg(100 * kltCal.errorExact, 0, 'f', 2));
  EXPECT_EQ(t->item(2, 5)->text(), QStringLiteral("%1").arg(kltCal.maePx, 0, 'f', 2));
}

TEST(EvaluatePane, EveryControlKeepsAClickableSizeAt1024x700WithTheAccelerometerOpen) {
  digihead::test::TempDir tmp;
  WorkbenchSettings settings(qpath(tmp / "s.ini"));
  MainWindow w(&settings);
  ASSERT_TRUE(digihead::test::showAt(w, QSize(1024, 700), MainWindow::kEvaluatePane));
  auto* dock = w.findChild<QDockWidget*>("accelDock");
  ASSERT_NE(dock, nullptr);
  ASSERT_TRUE(dock->isVisible());
  for (const char* name : {"evalTrainDrive", "evalTestDrive", "evalTrainMasks", "evalTrainClasses", "evalGold",
                           "evalTestFrames", "evalTestClasses", "evalCell", "evalRepeats", "evalLoad"}) {
    auto* c = w.evaluatePane()->findChild<QWidget*>(name);
    ASSERT_NE(c, nullptr) << name;
    EXPECT_TRUE(c->isVisible()) << name;
    // Its full width, and tall enough for its text; all of it on screen, nothing clipped.
    EXPECT_GE(c->width(), c->minimumSizeHint().expandedTo(c->minimumSize()).width()) << name;
    EXPECT_GE(c->height(), c->fontMetrics().height() + 4) << name;
    EXPECT_EQ(c->visibleRegion().boundingRect(), c->rect()) << name;
    const QPoint centre = c->rect().center();
    EXPECT_EQ(w.childAt(c->mapTo(&w, centre)), c->childAt(centre) ? c->childAt(centre) : c) << name;
  }
  auto* load = w.evaluatePane()->findChild<QPushButton*>("evalLoad");
  QSignalSpy clicked(load, &QPushButton::clicked);
  QTest::mouseClick(load, Qt::LeftButton, {}, load->rect().center());
  EXPECT_EQ(clicked.count(), 1);
}

TEST(EvaluatePane, AHundredPercentLineIsInsideTheChartAndNearPerfectCellsAreGreen) {
  LoadedPane t(1);
  // The y axis is padded: a line at 100 % is drawn inside the plot, not on its border.
  for (QChartView* v : {t.pane.thresholdChart(), t.pane.subsampleChart()}) {
    QChart* chart = v->chart();
    auto* series = static_cast<QLineSeries*>(chart->series().at(0));
    const QRectF plot = chart->plotArea();
    ASSERT_GT(plot.height(), 50);
    const double y100 = chart->mapToPosition(QPointF(0.6, 100), series).y();
    const double y0 = chart->mapToPosition(QPointF(0.6, 0), series).y();
    EXPECT_GT(y100, plot.top() + 3);
    EXPECT_LT(y0, plot.bottom() - 3);
  }
  ASSERT_TRUE(t.load());
  ASSERT_TRUE(QTest::qWaitFor([&] { return t.pane.tableResult().has_value(); }, 20000));
  // The colour says how good a value is, not where it ranks in its table: across both
  // tables a higher value is never redder, and a near-perfect one is green.
  std::vector<std::pair<double, double>> cells;  // value, hue
  for (QTableWidget* table : {t.pane.accuracyTable(), t.pane.completenessTable()})
    for (int r = 0; r < table->rowCount(); ++r)
      for (int c = 0; c < table->columnCount(); ++c)
        cells.emplace_back(table->item(r, c)->data(Qt::UserRole).toDouble(), table->item(r, c)->background().color().hueF());
  std::sort(cells.begin(), cells.end());
  ASSERT_EQ(cells.size(), 96u);
  EXPECT_LT(cells.front().first, 0.99);
  for (std::size_t i = 1; i < cells.size(); ++i) EXPECT_GE(cells[i].second, cells[i - 1].second - 1e-6) << cells[i].first;
  for (const auto& [v, hue] : cells) {
    if (v >= 0.99) {
      EXPECT_GT(hue, 0.3) << v;
    }
  }
}

TEST(EvaluatePane, OneFrameIsOneFrame) {
  digihead::test::TempDir tmp;
  const std::filesystem::path drive = tmp / "drive";
  digihead::test::writeImageDrive(drive, 0, 12, cv::Size(kW, kH));
  AnnotationStore store(drive / "annotations");
  cv::Mat m(kH, kW, CV_8UC1, cv::Scalar(1));
  m.colRange(40, kW).setTo(2);
  store.writeMask(0, m);
  MovementDots dots;
  dots.set({0, 31.5, 20, {}});
  store.writeMovement(dots);
  JobRunner jobs;
  EvaluatePane pane;
  pane.setJobRunner(&jobs);
  SweepSources s;
  s.trainClasses = s.testClasses = HandDots{};
  pane.setSources(s);
  pane.setRepeats(1);
  pane.setTrainDrive(qpath(drive));
  pane.setTestDrive(qpath(drive));
  ASSERT_GT(pane.load(), 0);
  ASSERT_TRUE(QTest::qWaitFor([&] { return pane.isLoaded(); }, 10000));
  const QString info = pane.findChild<QLabel*>("evalDataInfo")->text();
  EXPECT_TRUE(info.startsWith("1 training frame, 1 test frame (")) << info.toStdString();
  EXPECT_TRUE(info.contains("1 draw per point")) << info.toStdString();
  jobs.waitForAll();
}

TEST(EvaluatePane, TheControlsColumnFitsTheWindowAndScrollsOnlyBelowItsMinimum) {
  for (const QSize size : {QSize(1024, 700), QSize(1280, 860), QSize(1600, 1000)}) {
    digihead::test::TempDir tmp;
    WorkbenchSettings settings(qpath(tmp / "s.ini"));
    MainWindow w(&settings);
    ASSERT_TRUE(digihead::test::showAt(w, size, MainWindow::kEvaluatePane));
    auto* preview = w.evaluatePane()->findChild<QWidget*>("evalPreview");
    auto* caption = w.evaluatePane()->findChild<QWidget*>("evalPreviewInfo");
    auto* scroll = w.evaluatePane()->findChild<QScrollArea*>("evalControlsScroll");
    ASSERT_NE(preview, nullptr);
    ASSERT_NE(caption, nullptr);
    ASSERT_NE(scroll, nullptr);
    // Its least height at its width (the wrapped captions take more lines when narrow).
    const int viewport = scroll->viewport()->height(), minimum = scroll->widget()->layout()->totalMinimumHeightForWidth(scroll->widget()->width());
    ASSERT_GE(minimum, scroll->widget()->minimumSizeHint().height());
    const std::string at = std::to_string(size.width()) + "x" + std::to_string(size.height());
    if (viewport >= minimum) {
      // Room for it all: no scrolling, the caption's last line on screen, the preview taking the rest.
      EXPECT_EQ(scroll->widget()->height(), viewport) << at;
      EXPECT_LE(caption->mapTo(scroll->widget(), QPoint(0, caption->height())).y(), viewport) << at;
      EXPECT_GT(preview->height(), preview->minimumHeight()) << at;
    } else {
      EXPECT_EQ(scroll->widget()->height(), minimum) << at;  // scrolls, nothing below its minimum
    }
  }
}

TEST(EvaluatePane, EachChartsTitleNamesTheValueTheOtherParameterIsHeldAtAndFitsAt1024x700) {
  EvalFixture fx;
  digihead::test::TempDir tmp;
  WorkbenchSettings settings(qpath(tmp / "s.ini"));
  MainWindow w(&settings);
  ASSERT_TRUE(digihead::test::showAt(w, QSize(1024, 700), MainWindow::kEvaluatePane));
  EvaluatePane& pane = *w.evaluatePane();
  QChart* byThreshold = pane.thresholdChart()->chart();
  QChart* bySubsample = pane.subsampleChart()->chart();
  // What the chart draws as its title: elided ("…") when it does not fit.
  auto shownTitle = [](QChart* chart) {
    digihead::test::settleLayouts();
    for (QGraphicsItem* item : chart->scene()->items())
      if (auto* text = dynamic_cast<QGraphicsTextItem*>(item);
          text && text->sceneBoundingRect().bottom() <= chart->mapToScene(chart->plotArea().topLeft()).y())
        return text->toPlainText().toStdString();
    return std::string("(no title)");
  };
  auto fits = [&](QChart* chart, const char* where) { EXPECT_EQ(shownTitle(chart), chart->title().toStdString()) << where; };
  EXPECT_EQ(byThreshold->title().toStdString(), "Against the threshold");
  EXPECT_EQ(bySubsample->title().toStdString(), "Against the sub-sample rate");
  fits(byThreshold, "nothing loaded");
  fits(bySubsample, "nothing loaded");
  pane.setSources(fx.sources);
  pane.setRepeats(1);
  pane.setCellSize(4);
  pane.setTrainDrive(qpath(fx.drive));
  pane.setTestDrive(qpath(fx.drive));
  ASSERT_GT(pane.load(), 0);
  // The sub-sample chart is drawn from the table, which comes after the load.
  ASSERT_TRUE(QTest::qWaitFor([&] { return pane.isLoaded() && pane.isUpToDate() && pane.tableResult(); }, 20000));
  EXPECT_EQ(byThreshold->title().toStdString(), "At sub-sample rate 0.10");
  EXPECT_EQ(bySubsample->title().toStdString(), "At threshold 0.90");
  fits(byThreshold, "loaded");
  fits(bySubsample, "loaded");
  pane.thresholdSlider()->setValue(77);
  ASSERT_TRUE(QTest::qWaitFor([&] { return pane.isUpToDate(); }, 10000));
  EXPECT_EQ(bySubsample->title().toStdString(), "At threshold 0.77");
  EXPECT_EQ(byThreshold->title().toStdString(), "At sub-sample rate 0.10");  // its curve did not change
  pane.subsampleSlider()->setValue(100);
  ASSERT_TRUE(QTest::qWaitFor([&] { return pane.isUpToDate(); }, 10000));
  EXPECT_EQ(byThreshold->title().toStdString(), "At sub-sample rate 1.00");
  EXPECT_EQ(bySubsample->title().toStdString(), "At threshold 0.77");
  fits(byThreshold, "the widest rate");
  w.jobs()->waitForAll();
}
