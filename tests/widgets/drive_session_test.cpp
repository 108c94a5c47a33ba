#include <gtest/gtest.h>

#include <QSignalSpy>

#include "common/image_geometry.h"
#include "jobs/job_runner.h"
#include "session/drive_session.h"
#include "test_support.h"
#include "widget_test_support.h"

using namespace digihead;
using digihead::test::shiftEstimate;
using digihead::test::qpath;

namespace {

constexpr int kW = 64, kH = 48;

}  // namespace

// The session on its own, without a window: what the panes are told and what they may ask.
TEST(DriveSession, OpensADriveAndAnswersShiftsFromTheDotsAndTheDetection) {
  digihead::test::TempDir tmp;
  const std::filesystem::path dir = tmp / "drive";
  digihead::test::writeImageDrive(dir, 0, 20, cv::Size(kW, kH));
  JobRunner jobs;
  DriveSession session(&jobs);
  EXPECT_FALSE(session.isOpen());
  EXPECT_FALSE(session.shiftOf(5).has_value());

  PendingDrive pending = session.load(qpath(dir));
  EXPECT_FALSE(pending.reopened);
  EXPECT_FALSE(session.lock(pending, false).has_value());  // nobody else holds it
  QSignalSpy opened(&session, &DriveSession::driveOpened);
  session.adopt(std::move(pending));
  EXPECT_EQ(opened.count(), 1);
  ASSERT_TRUE(session.isOpen());
  EXPECT_EQ(session.frames().lastFrame(), 19);
  EXPECT_TRUE(session.load(qpath(dir)).reopened);  // the same drive again keeps its lock

  QSignalSpy detection(&session, &DriveSession::detectionChanged);
  session.setDetectedMovement({shiftEstimate(4, 6.0), shiftEstimate(5, 2.0)});
  EXPECT_EQ(detection.count(), 1);
  EXPECT_DOUBLE_EQ(*session.shiftOf(5), 2.0);

  QSignalSpy annotations(&session, &DriveSession::annotationsChanged);
  const cv::Point2d centre = imageCentre(cv::Size(kW, kH));
  session.setMovementDot(MovementDot{5, centre.x + 3.0, centre.y, {}});
  EXPECT_EQ(annotations.count(), 1);
  EXPECT_DOUBLE_EQ(*session.shiftOf(5), 3.0);  // the hand dot wins over the detection
  EXPECT_EQ(session.frameShifts(), (FrameShifts{{4, 6.0}, {5, 3.0}}));
  jobs.waitForAll();
}

// The session owns the dots: it reads them with the drive, saves each change
// at once and says which frame changed; the drive opened again has them back.
TEST(DriveSession, OwnsTheMovementDotsSavesEachChangeAndReadsThemBack) {
  digihead::test::TempDir tmp;
  const std::filesystem::path dir = tmp / "drive";
  digihead::test::writeImageDrive(dir, 0, 20, cv::Size(kW, kH));
  digihead::test::writeText(dir / "annotations" / "movement.csv", "frame,dot_x,dot_y\n12,30,20\n");
  JobRunner jobs;
  DriveSession session(&jobs);
  session.setMovementDot(MovementDot{3, 10, 10, {}});  // no drive open: nothing to edit
  EXPECT_EQ(session.movementDots().size(), 0u);

  session.adopt(session.load(qpath(dir)));
  ASSERT_EQ(session.movementDots().size(), 1u);
  EXPECT_DOUBLE_EQ(session.movementDots().find(12)->x, 30);

  QSignalSpy changed(&session, &DriveSession::movementDotsChanged);
  QSignalSpy annotations(&session, &DriveSession::annotationsChanged);
  session.setMovementDot(MovementDot{15, 40.5, 21.25, {}});
  ASSERT_EQ(changed.count(), 1);
  EXPECT_EQ(changed.takeFirst().at(0).toInt(), 15);
  EXPECT_EQ(annotations.count(), 1);
  const AnnotationStore store(dir / "annotations");
  EXPECT_EQ(digihead::test::readText(store.movementPath()), "frame,dot_x,dot_y\n12,30,20\n15,40.5,21.25\n");

  session.setMovementDot(MovementDot{12, 31, 20, {}});  // moves it
  ASSERT_EQ(changed.count(), 1);
  EXPECT_EQ(changed.takeFirst().at(0).toInt(), 12);
  EXPECT_TRUE(session.removeMovementDot(15));
  ASSERT_EQ(changed.count(), 1);
  EXPECT_EQ(changed.takeFirst().at(0).toInt(), 15);
  EXPECT_FALSE(session.removeMovementDot(15));  // none left there: nothing said
  EXPECT_EQ(changed.count(), 0);
  EXPECT_EQ(annotations.count(), 3);
  EXPECT_EQ(digihead::test::readText(store.movementPath()), "frame,dot_x,dot_y\n12,31,20\n");

  // Opening the drive again reads what was saved.
  session.setMovementDot(MovementDot{7, 1, 2, {}});
  session.adopt(session.load(qpath(dir)));
  ASSERT_EQ(session.movementDots().size(), 2u);
  EXPECT_DOUBLE_EQ(session.movementDots().find(7)->y, 2);
  EXPECT_DOUBLE_EQ(session.movementDots().find(12)->x, 31);
  jobs.waitForAll();
}

// A malformed movement.csv is reported by load(), before the open drive (and its dots) change.
TEST(DriveSession, AMalformedMovementFileIsRefusedAndKeepsTheOpenDrivesDots) {
  digihead::test::TempDir tmp;
  digihead::test::writeImageDrive(tmp / "good", 0, 20, cv::Size(kW, kH));
  digihead::test::writeImageDrive(tmp / "bad", 0, 20, cv::Size(kW, kH));
  digihead::test::writeText(tmp / "bad" / "annotations" / "movement.csv", "frame,dot_x,dot_y\n3,abc,4\n");
  JobRunner jobs;
  DriveSession session(&jobs);
  session.adopt(session.load(qpath(tmp / "good")));
  session.setMovementDot(MovementDot{4, 5, 6, {}});
  EXPECT_THROW(session.load(qpath(tmp / "bad")), std::exception);
  EXPECT_EQ(session.drive()->dir(), tmp / "good");
  ASSERT_NE(session.movementDots().find(4), nullptr);
  jobs.waitForAll();
}

// A dot that cannot be saved stays in the session (and on screen) and the failure is reported.
TEST(DriveSession, AFailedSaveOfTheDotsIsReported) {
  digihead::test::TempDir tmp;
  const std::filesystem::path dir = tmp / "drive";
  digihead::test::writeImageDrive(dir, 0, 20, cv::Size(kW, kH));
  JobRunner jobs;
  DriveSession session(&jobs);
  session.adopt(session.load(qpath(dir)));
  std::filesystem::create_directories(dir / "annotations" / "movement.csv");  // a folder where the file goes
  QSignalSpy failed(&session, &DriveSession::saveFailed);
  session.setMovementDot(MovementDot{4, 5, 6, {}});
  ASSERT_EQ(failed.count(), 1);
  EXPECT_TRUE(failed.takeFirst().at(0).toString().contains("movement.csv"));
  EXPECT_NE(session.movementDots().find(4), nullptr);
  jobs.waitForAll();
}
