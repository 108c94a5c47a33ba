// File ▸ Export Labels… and Import Labels…: the dialogs' options run the
// core export and import on the job runner, offscreen.
#include <gtest/gtest.h>

#include <QAction>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QLineEdit>
#include <QPushButton>

#include "actions/workbench_actions.h"
#include "actions/workbench_settings.h"
#include "dialogs/label_interop_dialog.h"
#include "drive/annotation_store.h"
#include "jobs/job_runner.h"
#include "main_window.h"
#include "test_support.h"
#include "widget_test_support.h"

using namespace digihead;
using digihead::test::qpath;

namespace {

cv::Mat testMask(int frame) {
  cv::Mat m(48, 64, CV_8UC1, cv::Scalar(0));
  m(cv::Rect(0, 24, 64, 24)).setTo(1);
  m(cv::Rect(10 + frame, 30, 8, 8)).setTo(2);
  return m;
}

void clickOk(QDialog* d) {
  auto* buttons = d->findChild<QDialogButtonBox*>();
  ASSERT_NE(buttons, nullptr);
  QTest::mouseClick(buttons->button(QDialogButtonBox::Ok), Qt::LeftButton);
}

}  // namespace

TEST(LabelInteropDialogs, ExportThenImportThroughTheFileMenu) {
  digihead::test::TempDir tmp;
  WorkbenchSettings settings{qpath(tmp / "settings.ini")};
  const std::filesystem::path drive = tmp / "drive";
  digihead::test::writeImageDrive(drive, 0, 6, cv::Size(64, 48));
  const AnnotationStore store(drive / "annotations");
  for (int f : {1, 4}) store.writeMask(f, testMask(f));
  MainWindow w(&settings);
  ASSERT_TRUE(digihead::test::showActive(w));
  ASSERT_TRUE(digihead::test::openAndWait(w, drive));

  w.actions()->exportLabels->trigger();
  LabelExportDialog* ex = w.labelExportDialog();
  ASSERT_TRUE(ex->isVisible());
  EXPECT_EQ(ex->findChild<QLineEdit*>("exportOutFolder")->text(), qpath(tmp / "drive-labels"));
  ex->findChild<QComboBox*>("exportFormat")->setCurrentText("voc");
  clickOk(ex);
  ASSERT_TRUE(QTest::qWaitFor([&] { return w.jobs()->runningCount() == 0; }, 10000));
  EXPECT_TRUE(std::filesystem::exists(tmp / "drive-labels" / "SegmentationClass" / "000004.png"));
  EXPECT_TRUE(w.lastError().isEmpty()) << w.lastError().toStdString();

  // Back into the open drive as frames 2 and 3 (by a names file): new masks, the hand ones kept.
  digihead::test::writeText(tmp / "names.csv", "source,frame\n000001.png,2\n000004.png,3\n");
  w.actions()->importLabels->trigger();
  LabelImportDialog* im = w.labelImportDialog();
  ASSERT_TRUE(im->isVisible());
  im->findChild<QComboBox*>("importFormat")->setCurrentText("voc");
  im->findChild<QLineEdit*>("importFrom")->setText(qpath(tmp / "drive-labels"));
  im->findChild<QLineEdit*>("importNames")->setText(qpath(tmp / "names.csv"));
  clickOk(im);
  ASSERT_TRUE(QTest::qWaitFor([&] { return w.jobs()->runningCount() == 0; }, 10000));
  EXPECT_TRUE(w.lastError().isEmpty()) << w.lastError().toStdString();
  EXPECT_EQ(store.maskFrames(), (std::vector<int>{1, 2, 3, 4}));
  EXPECT_EQ(cv::countNonZero(store.readMask(2) != testMask(1)), 0);
  EXPECT_EQ(cv::countNonZero(store.readMask(3) != testMask(4)), 0);

  // Again: the masks exist now, so the import is refused and says why.
  w.actions()->importLabels->trigger();
  clickOk(w.labelImportDialog());
  ASSERT_TRUE(QTest::qWaitFor([&] { return w.jobs()->runningCount() == 0; }, 10000));
  EXPECT_NE(w.lastError().indexOf("already exists"), -1) << w.lastError().toStdString();
}
