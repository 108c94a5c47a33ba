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
  MovementDots dots;
  const cv::Point2d centre = imageCentre(cv::Size(kW, kH));
  dots.set(MovementDot{5, centre.x + 3.0, centre.y, {}});
  session.setMovementDots(dots);
  EXPECT_EQ(annotations.count(), 1);
  EXPECT_DOUBLE_EQ(*session.shiftOf(5), 3.0);  // the hand dot wins over the detection
  EXPECT_EQ(session.frameShifts(), (FrameShifts{{4, 6.0}, {5, 3.0}}));
  jobs.waitForAll();
}
