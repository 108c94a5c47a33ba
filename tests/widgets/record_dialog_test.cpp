#include <gtest/gtest.h>

#include <QPushButton>

#include "dialogs/record_dialog.h"
#include "jobs/job_runner.h"
#include "drive/drive.h"
#include "test_support.h"
#include "views/frame_view.h"
#include "widget_test_support.h"

using namespace digihead;
using digihead::test::qpath;

TEST(RecordDialog, RecordsADriveFromAVideoSourceWithALivePreview) {
  digihead::test::TempDir tmp;
  // An image sequence stands in for the camera (cv::VideoCapture reads printf patterns).
  digihead::test::writeImageDrive(tmp / "source", 0, 12, cv::Size(80, 60));
  JobRunner jobs;
  RecordDialog d(&jobs);
  d.setCamera(qpath(tmp / "source" / "frames" / "%06d.png"));
  d.setOutput(qpath(tmp / "recorded"));
  d.setFps(60);
  QString recordedDir;
  QObject::connect(&d, &RecordDialog::recorded, [&](const QString& dir) { recordedDir = dir; });
  d.show();
  auto* startStop = d.findChild<QPushButton*>("recordStartStop");
  ASSERT_NE(startStop, nullptr);
  QTest::mouseClick(startStop, Qt::LeftButton);
  ASSERT_TRUE(d.isRecording()) << d.statusText().toStdString();
  EXPECT_EQ(startStop->text(), "Stop");
  // The camera ends after 12 frames; the dialog notices on its own and finalises the drive.
  ASSERT_TRUE(QTest::qWaitFor([&] { return !d.isRecording(); }, 10000));
  EXPECT_EQ(recordedDir, qpath(tmp / "recorded"));
  EXPECT_EQ(d.lastStats().framesCaptured, 12u);
  EXPECT_FALSE(d.preview()->image().isNull());
  const Drive drive = Drive::open(tmp / "recorded");
  EXPECT_EQ(drive.openFrames()->frameCount(), d.lastStats().framesWritten);
  EXPECT_GT(d.lastStats().framesWritten, 0u);
}

TEST(RecordDialog, ACameraThatCannotOpenShowsAnError) {
  digihead::test::TempDir tmp;
  JobRunner jobs;
  RecordDialog d(&jobs);
  d.setCamera(qpath(tmp / "no-such-video.avi"));
  d.setOutput(qpath(tmp / "out"));
  EXPECT_FALSE(d.start());
  EXPECT_FALSE(d.isRecording());
  EXPECT_TRUE(d.statusText().startsWith("Cannot record")) << d.statusText().toStdString();
}
