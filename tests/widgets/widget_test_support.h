#pragma once

#include <QCoreApplication>
#include <QEvent>
#include <QImage>
#include <QSize>
#include <QString>
#include <QTest>
#include <QWidget>
#include <filesystem>

#include <opencv2/core.hpp>

#include "actions/workbench_settings.h"
#include "test_support.h"

// Waiting in a test: ASSERT_TRUE(QTest::qWaitFor(predicate, ms)). Qt's
// QTRY_*, QVERIFY and QCOMPARE do not fail a GoogleTest test: they return from
// it, so a timeout would silently skip the rest of the test.
namespace digihead::test {

inline QString qpath(const std::filesystem::path& p) { return QString::fromStdString(p.string()); }

/// A temporary folder holding the workbench's settings file and a place for a drive.
struct WorkbenchFixture {
  TempDir tmp;
  WorkbenchSettings settings{qpath(tmp / "settings.ini")};
  std::filesystem::path drive = tmp / "drive";
};

/// Lets posted layout requests land (a label's new text, a shown pane relayouts).
inline void settleLayouts() {
  for (int i = 0; i < 3; ++i) {
    QCoreApplication::sendPostedEvents(nullptr, QEvent::LayoutRequest);
    QCoreApplication::processEvents();
  }
}

/// Shows `w` and waits until it is the active window, so window shortcuts fire.
inline bool showActive(QWidget& w) {
  w.show();
  w.activateWindow();
  return QTest::qWaitForWindowActive(&w);
}

/// Shows the window `w` at `size` (1024×700: a small laptop's screen) on tab
/// `pane`, active and with its layouts settled; false unless it got that size.
template <typename Window>
bool showAt(Window& w, QSize size, int pane) {
  w.resize(size);
  if (!showActive(w)) return false;
  w.showPane(pane);
  settleLayouts();
  return w.size() == size;
}

/// Opens `drive` in the window `w` quietly (asking nothing) and waits until its first frame is shown.
template <typename Window>
bool openAndWait(Window& w, const std::filesystem::path& drive) {
  return w.openDrive(qpath(drive), true) && w.waitForFrame();
}

/// Pixels of `m` equal to `value`.
inline int countValue(const cv::Mat& m, int value) {
  int n = 0;
  for (int y = 0; y < m.rows; ++y)
    for (int x = 0; x < m.cols; ++x) n += m.at<uchar>(y, x) == value;
  return n;
}

/// Whether every pixel is 0, 1 or 2.
inline bool onlyLabels(const cv::Mat& m) {
  for (int y = 0; y < m.rows; ++y)
    for (int x = 0; x < m.cols; ++x)
      if (m.at<uchar>(y, x) > 2) return false;
  return true;
}

}  // namespace digihead::test
