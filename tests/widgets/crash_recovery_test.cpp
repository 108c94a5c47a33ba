// Crash recovery with a real kill: digihead_crash_painter (crash_painter.cpp)
// paints in a workbench without saving and is SIGKILLed; a fresh MainWindow
// on the same drive must offer the painting back, exactly, and a recovery
// copy must never be found half-written. Synchronised through the painter's
// stdout lines only; no timing assertions.
#include <gtest/gtest.h>

#include <QAbstractButton>
#include <QApplication>
#include <QMessageBox>
#include <QProcess>
#include <QTimer>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <thread>

#include "actions/workbench_settings.h"
#include "common/error.h"
#include "crash_painter.h"
#include "drive/annotation_store.h"
#include "main_window.h"
#include "panes/crayon_pane.h"
#include "test_support.h"
#include "views/crayon_canvas.h"
#include "widget_test_support.h"

using namespace digihead;
using digihead::test::qpath;

namespace {

const cv::Size kFrameSize(crash_painter::kFrameWidth, crash_painter::kFrameHeight);

/// Opens `drive` in `w` as a user does (not quiet), answering every message box
/// with `button` (or rejecting it) and adding its text to `asked`.
bool openAnswering(MainWindow& w, const std::filesystem::path& drive, QMessageBox::StandardButton button, QStringList& asked) {
  QTimer answer;
  answer.setInterval(5);
  QObject::connect(&answer, &QTimer::timeout, [&] {
    auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget());
    if (!box) return;
    asked << box->text();
    if (QAbstractButton* chosen = box->button(button)) chosen->click();
    else box->reject();
  });
  answer.start();
  return w.openDrive(qpath(drive));
}

/// A running digihead_crash_painter, read line by line.
class Painter {
 public:
  explicit Painter(const QStringList& args) {
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.insert("QT_QPA_PLATFORM", "offscreen");
    m_process.setProcessEnvironment(env);
    m_process.setProcessChannelMode(QProcess::ForwardedErrorChannel);
    m_process.start(QStringLiteral(DIGIHEAD_CRASH_PAINTER), args);
  }
  ~Painter() { kill(); }
  /// The next line the painter printed; "" once it has exited (or printed nothing for a minute: hung).
  std::string nextLine() {
    while (!m_process.canReadLine())
      if (!m_process.waitForReadyRead(60000)) break;
    return m_process.canReadLine() ? m_process.readLine().trimmed().toStdString() : std::string();
  }
  /// SIGKILL, then reap: afterwards its pid is really gone (the drive lock it left is stale).
  void kill() {
    if (m_process.state() == QProcess::NotRunning) return;
    m_process.kill();
    m_process.waitForFinished(-1);
  }
  QProcess::ExitStatus exitStatus() const { return m_process.exitStatus(); }
  int exitCode() const { return m_process.exitCode(); }

 private:
  QProcess m_process;
};

/// Checks a recovery copy of the "strokes" painter against the states the
/// painter went through: strokes 0 … k−1 complete, then at most one stroke
/// painted part-way from its left end, nothing else. Returns k, or −1 if the
/// mask is no such state.
int completeStrokesIn(const cv::Mat& m) {
  using namespace crash_painter;
  // Inner part of each stroke's row: painted at any widget-to-image rounding.
  constexpr int kInnerFrom = static_cast<int>(kStrokeFromX) + 2, kInnerTo = static_cast<int>(kStrokeToX) - 2;
  int complete = 0;
  bool ended = false;  // a stroke was missing or part-way: all later ones must be untouched
  for (int i = 0; i < kStrokeRows; ++i) {
    const uchar* row = m.ptr<uchar>(strokeRow(i));
    int painted = 0;
    bool gap = false;
    for (int x = kInnerFrom; x <= kInnerTo; ++x) {
      if (row[x] == strokeLabel(i)) {
        if (gap) return -1;  // strokes run left to right: painted pixels are a left prefix
        ++painted;
      } else if (row[x] == kUnannotated) {
        gap = true;
      } else {
        return -1;
      }
    }
    if (!ended && painted == kInnerTo - kInnerFrom + 1) {
      ++complete;
    } else {
      if (ended && painted > 0) return -1;
      ended = true;
    }
    // Midway between two strokes (3 rows off, beyond the 1.5 px brush radius) nothing is ever painted.
    if (cv::countNonZero(m.row(strokeRow(i) - 3)) != 0 || cv::countNonZero(m.row(strokeRow(i) + 3)) != 0) return -1;
  }
  return complete;
}

}  // namespace

TEST(CrashRecovery, KilledWorkbenchOffersItsUnsavedPaintingBackExactly) {
  digihead::test::TempDir tmp;
  const std::filesystem::path drive = tmp / "drive";
  digihead::test::writeImageDrive(drive, 0, 6, kFrameSize);
  constexpr int kFrame = 3;
  const AnnotationStore store(drive / "annotations");
  const AnnotationStore recovery(drive / "annotations" / "recovery");
  cv::Mat saved = cv::Mat::zeros(kFrameSize, CV_8UC1);
  saved.colRange(0, 16).setTo(kSafe);  // a saved mask the painter paints over (and partly erases)
  store.writeMask(kFrame, saved);
  const std::string savedBytes = digihead::test::readText(store.maskPath(kFrame));

  Painter painter({"once", qpath(drive), qpath(tmp / "painter.ini"), QString::number(kFrame), qpath(tmp / "expected.png")});
  ASSERT_EQ(painter.nextLine(), "ready") << "the painter exited with code " << painter.exitCode();
  painter.kill();
  EXPECT_EQ(painter.exitStatus(), QProcess::CrashExit);
  EXPECT_TRUE(std::filesystem::exists(drive / "drive.lock"));  // killed: it could not release its lock

  // What the killed process had in memory, at known pixels (crash_painter.h's strokes over the saved band).
  const cv::Mat painted = readRegionMask(tmp / "expected.png", kFrameSize);
  EXPECT_EQ(painted.at<uchar>(24, 2), kSafe);          // saved band, untouched
  EXPECT_EQ(painted.at<uchar>(24, 8), kUnannotated);   // saved band, erased
  EXPECT_EQ(painted.at<uchar>(12, 40), kSafe);         // safe stroke
  EXPECT_EQ(painted.at<uchar>(36, 40), kUnsafe);       // unsafe stroke
  EXPECT_EQ(painted.at<uchar>(24, 40), kUnannotated);  // between the strokes
  EXPECT_EQ(painted.at<uchar>(12, 20), kUnannotated);  // before the safe stroke's start
  EXPECT_EQ(digihead::test::readText(store.maskPath(kFrame)), savedBytes);  // nothing was saved for real
  EXPECT_EQ(recovery.maskFrames(), std::vector<int>{kFrame});

  // A fresh workbench opens the drive the way a user does (not quiet) and answers the offer "Yes".
  WorkbenchSettings settings(qpath(tmp / "test.ini"));
  MainWindow w(&settings);
  w.resize(900, 700);
  w.show();
  QStringList asked;
  ASSERT_TRUE(openAnswering(w, drive, QMessageBox::Yes, asked)) << w.lastError().toStdString();
  ASSERT_EQ(asked.size(), 1) << asked.join(" | ").toStdString();  // only the recovery offer (the stale lock is taken over)
  EXPECT_TRUE(asked.front().contains("frame 3")) << asked.front().toStdString();

  CrayonPane* pane = w.crayonPane();
  EXPECT_EQ(w.tabs()->currentIndex(), MainWindow::kRegionsPane);
  EXPECT_EQ(w.shownFrame(), kFrame);
  EXPECT_EQ(pane->frame(), kFrame);
  EXPECT_EQ(pane->recoverableFrames(), std::vector<int>{kFrame});
  EXPECT_TRUE(pane->hasUnsavedChanges());  // restored as unsaved work, not saved behind the user's back
  const cv::Mat restored = pane->canvas()->mask();
  ASSERT_EQ(restored.size(), kFrameSize);
  EXPECT_EQ(cv::countNonZero(restored != painted), 0);
  EXPECT_EQ(restored.at<uchar>(24, 2), kSafe);
  EXPECT_EQ(restored.at<uchar>(24, 8), kUnannotated);
  EXPECT_EQ(restored.at<uchar>(12, 40), kSafe);
  EXPECT_EQ(restored.at<uchar>(36, 40), kUnsafe);
  EXPECT_EQ(digihead::test::readText(store.maskPath(kFrame)), savedBytes);

  // One undo step goes back to the saved mask; saving the restored work replaces it and ends the recovery.
  pane->undoStack()->undo();
  EXPECT_EQ(cv::countNonZero(pane->canvas()->mask() != saved), 0);
  pane->undoStack()->redo();
  ASSERT_TRUE(pane->save());
  EXPECT_EQ(cv::countNonZero(store.readMask(kFrame, kFrameSize) != painted), 0);
  EXPECT_TRUE(pane->recoverableFrames().empty());
}

TEST(CrashRecovery, KillsAtRandomMomentsOfPaintingNeverLeaveAPartialRecoveryCopy) {
  digihead::test::TempDir tmp;
  const std::filesystem::path drive = tmp / "drive";
  constexpr int kFrame = 1;  // the painter paints a bare pane on this drive folder's annotations
  const AnnotationStore recovery(drive / "annotations" / "recovery");
  const char* env = std::getenv("DIGIHEAD_GUI_KILL_TRIALS");
  const int trials = env ? std::max(1, std::atoi(env)) : 12;  // ~0.3 s of CPU each (process start-up)
  std::mt19937 rng(std::random_device{}());

  int present = 0, lost = 0, temporaries = 0, minComplete = crash_painter::kStrokeRows, maxComplete = 0;
  for (int t = 0; t < trials; ++t) {
    std::filesystem::remove_all(recovery.root());
    Painter painter({"strokes", qpath(drive), qpath(tmp / "painter.ini"), QString::number(kFrame)});
    ASSERT_EQ(painter.nextLine(), "ready") << "the painter exited with code " << painter.exitCode();
    // Kill during stroke `at` (or, for kStrokeRows, after the last), a random moment into it.
    const int at = static_cast<int>(rng() % (crash_painter::kStrokeRows + 1));
    bool parked = false;
    for (int i = 0; i < at; ++i) {
      const std::string line = painter.nextLine();
      ASSERT_EQ(line.substr(0, line.find(" parked")), "stroke " + std::to_string(i));
      parked = parked || line.ends_with(" parked");
    }
    std::this_thread::sleep_for(std::chrono::microseconds(rng() % 3000));
    painter.kill();
    ASSERT_EQ(painter.exitStatus(), QProcess::CrashExit) << "trial " << t;

    const std::filesystem::path copy = recovery.maskPath(kFrame);
    if (!std::filesystem::exists(copy)) {
      if (parked) {
        ++lost;
        ADD_FAILURE() << "trial " << t << ": the recovery copy written before stroke " << at << " is gone";
      }
      continue;
    }
    ++present;
    try {
      const int complete = completeStrokesIn(readRegionMask(copy, kFrameSize));
      if (complete < 1) {  // a copy is written only once a stroke is finished
        ++lost;
        ADD_FAILURE() << "trial " << t << ": the recovery copy is no state the painter had";
      } else {
        minComplete = std::min(minComplete, complete);
        maxComplete = std::max(maxComplete, complete);
      }
    } catch (const InputError& e) {
      ++lost;
      ADD_FAILURE() << "trial " << t << ": " << e.what();
    }
    for (const auto& e : std::filesystem::directory_iterator(recovery.regionsDir()))
      temporaries += e.path().filename().string().starts_with(".");
    // Temporaries a kill leaves behind are never taken for recovery copies.
    EXPECT_EQ(recovery.maskFrames(), std::vector<int>{kFrame});
  }
  std::printf("[ figures  ] %d kills during painting: recovery copy present %d times (%d to %d strokes complete), "
              "%d lost or partial, %d temporaries left by kills\n",
              trials, present, present ? minComplete : 0, maxComplete, lost, temporaries);
  EXPECT_EQ(lost, 0);
  EXPECT_GT(present, 0);  // the kills did hit copies (else the test proves nothing)
}

TEST(CrashRecovery, TheOfferNamesEveryFrameWithACopyBeforeNoDiscardsThemAll) {
  digihead::test::TempDir tmp;
  const std::filesystem::path drive = tmp / "drive";
  digihead::test::writeImageDrive(drive, 0, 6, kFrameSize);
  const AnnotationStore recovery(drive / "annotations" / "recovery");
  recovery.writeMask(2, cv::Mat::ones(kFrameSize, CV_8UC1));
  recovery.writeMask(4, cv::Mat::ones(kFrameSize, CV_8UC1) * 2);
  WorkbenchSettings settings(qpath(tmp / "test.ini"));
  MainWindow w(&settings);
  w.show();
  QStringList asked;
  ASSERT_TRUE(openAnswering(w, drive, QMessageBox::No, asked));
  ASSERT_EQ(asked.size(), 1);
  EXPECT_TRUE(asked.front().contains("frames 2, 4")) << asked.front().toStdString();
  EXPECT_TRUE(w.crayonPane()->recoverableFrames().empty());
  EXPECT_FALSE(w.crayonPane()->hasUnsavedChanges());
}
