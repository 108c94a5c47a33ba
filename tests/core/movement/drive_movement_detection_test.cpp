#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>

#include <opencv2/imgcodecs.hpp>

#include "common/error.h"
#include "drive/drive.h"
#include "movement/detection_file.h"
#include "movement/drive_movement_detection.h"
#include "movement_test_images.h"
#include "test_support.h"

using namespace digihead;
using digihead::test::TempDir;

namespace {

const cv::Size kFrame(320, 240);
constexpr int kPanPerFrame = 4;  // px: frame f shows the canvas from x0 − 4f, content moves right

// A drive of `count` PNG frames panning steadily; frame `gap` (if ≥ 0) missing.
void writePanDrive(const std::filesystem::path& dir, int count, int lag, int gap = -1) {
  std::filesystem::create_directories(dir / "frames");
  Drive d = Drive::create(dir, "pan", 30);
  d.setFramesPattern("frames/%06d.png");
  d.setMovementLag(lag);
  d.save();
  const cv::Mat canvas = digihead::test::texturedCanvas({kFrame.width + kPanPerFrame * count + 20, kFrame.height + 10}, 31);
  const int x0 = kPanPerFrame * count + 10;
  for (int f = 0; f < count; ++f) {
    if (f == gap) continue;
    char name[32];
    std::snprintf(name, sizeof name, "%06d.png", f);
    cv::imwrite((dir / "frames" / name).string(), digihead::test::window(canvas, x0 - kPanPerFrame * f, kFrame));
  }
}

}  // namespace

TEST(DriveMovementDetection, SameResultWhateverTheChunking) {
  TempDir tmp;
  writePanDrive(tmp.path(), 16, 2, 9);
  const Drive drive = Drive::open(tmp.path());
  for (const std::string method : {"thesis", "klt"}) {
    DriveDetectionOptions one, many;
    one.chunks = 1;
    one.workers = 1;
    many.chunks = 5;
    const auto a = detectDriveMovement(drive, method, one, FrameRange{}, JobControl{});
    const auto b = detectDriveMovement(drive, method, many, FrameRange{}, JobControl{});
    ASSERT_EQ(a.size(), 15u) << method;  // 16 frames, one missing
    ASSERT_EQ(b.size(), a.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].frame, b[i].frame);
      EXPECT_EQ(a[i].flags, b[i].flags) << method << " frame " << a[i].frame;
      if (a[i].valid()) {
        EXPECT_EQ(a[i].shiftX, b[i].shiftX) << method << " frame " << a[i].frame;
      }
    }
    // Frames 0, 1 have no frame t−2; 11 pairs with the missing 9.
    for (const auto& e : a) {
      const bool partner = e.frame >= 2 && e.frame - 2 != 9;
      EXPECT_EQ(e.valid(), partner) << method << " frame " << e.frame;
      if (partner) {
        EXPECT_NEAR(e.shiftX, 2 * kPanPerFrame, 0.5) << method << " frame " << e.frame;
      }
    }
  }
}

TEST(DriveMovementDetection, RangeListProgressAndCancel) {
  TempDir tmp;
  writePanDrive(tmp.path(), 12, 3);
  const Drive drive = Drive::open(tmp.path());
  std::atomic<std::size_t> last{0}, total{0};
  JobControl job;
  job.progress = [&](std::size_t d, std::size_t t) {
    last = std::max<std::size_t>(last, d);
    total = t;
  };
  const auto r = detectDriveMovement(drive, "klt", {}, FrameRange{5, 8}, job);
  ASSERT_EQ(r.size(), 4u);
  EXPECT_EQ(r.front().frame, 5);
  EXPECT_EQ(last.load(), 4u);
  EXPECT_EQ(total.load(), 4u);
  const auto listed = detectDriveMovement(drive, "klt", {}, std::vector<int>{11, 4, 4, 40}, JobControl{});
  ASSERT_EQ(listed.size(), 3u);
  EXPECT_EQ(listed[0].frame, 4);
  EXPECT_NEAR(listed[1].shiftX, 3 * kPanPerFrame, 0.5);
  EXPECT_FALSE(listed[2].valid());  // frame 40 does not exist

  std::stop_source stop;
  stop.request_stop();
  JobControl cancelled;
  cancelled.stop = stop.get_token();
  EXPECT_THROW(detectDriveMovement(drive, "klt", {}, FrameRange{}, cancelled), JobCancelled);
  EXPECT_THROW(detectDriveMovement(drive, "nope", {}, FrameRange{}, JobControl{}), std::invalid_argument);
}

TEST(DetectionFile, RoundTripsAndRejectsBadRows) {
  MovementEstimate a;
  a.frame = 10;
  a.shiftX = -19.25;
  a.shiftY = 0.5;
  a.points = 40;
  a.inliers = 31;
  a.confidence = 0.75;
  a.flags = kGlare;
  MovementEstimate b;
  b.frame = 11;
  b.flags = kUniformTexture | kNoEstimate;
  const std::string text = formatDetections({a, b}, 640);
  EXPECT_EQ(text,
            "frame,shift_x,shift_y,class,points,inliers,confidence,flags\n"
            "10,-19.25,0.5,-1,40,31,0.75,4\n"
            "11,,,,0,0,0,10\n");
  const auto rows = parseDetections(text, "d.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].estimate.shiftX, -19.25);
  EXPECT_EQ(rows[0].movementClass, -1);
  EXPECT_EQ(rows[0].estimate.flags, static_cast<unsigned>(kGlare));
  EXPECT_FALSE(rows[1].estimate.valid());
  EXPECT_FALSE(rows[1].movementClass.has_value());

  TempDir tmp;
  writeDetections(tmp / "d.csv", {a, b}, 640);
  EXPECT_EQ(readDetections(tmp / "d.csv").size(), 2u);
  try {
    parseDetections("frame,shift_x,shift_y,class,points,inliers,confidence,flags\n5,1,,0,1,1,1,0\n", "bad.csv");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "bad.csv");
    EXPECT_EQ(e.where(), "line 2");
  }
  EXPECT_THROW(parseDetections("frame,shift_x\n1,2\n", "short.csv"), InputError);
  EXPECT_THROW(parseDetections("frame,shift_x,shift_y,class,points,inliers,confidence,flags\n5,1,1,0,1,1,1,0\n"
                               "5,1,1,0,1,1,1,0\n",
                               "dup.csv"),
               InputError);
}
