#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <map>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>

#include "common/error.h"
#include "common/opencv_threads.h"
#include "drive/drive.h"
#include "movement/detection_file.h"
#include "movement/drive_movement_detection.h"
#include "movement/klt_detector.h"
#include "movement_test_images.h"
#include "test_support.h"

using namespace digihead;
using digihead::test::TempDir;

namespace {

const cv::Size kFrame(320, 240);
constexpr int kPanPerFrame = 4;  // px: frame f shows the canvas from x0 − 4f, content moves right

// A drive of `count` PNG frames panning `pan` px a frame (content moving
// right) over a canvas made from `seed`; frame `gap` (if ≥ 0) missing.
void writeFastPanDrive(const std::filesystem::path& dir, int count, int lag, int pan, unsigned seed, int gap = -1) {
  std::filesystem::create_directories(dir / "frames");
  Drive d = Drive::create(dir, "pan", 30);
  d.setFramesPattern("frames/%06d.png");
  d.setMovementLag(lag);
  d.save();
  const cv::Mat canvas = digihead::test::texturedCanvas({kFrame.width + pan * count + 20, kFrame.height + 10}, seed);
  const int x0 = pan * count + 10;
  for (int f = 0; f < count; ++f) {
    if (f == gap) continue;
    char name[32];
    std::snprintf(name, sizeof name, "%06d.png", f);
    cv::imwrite((dir / "frames" / name).string(), digihead::test::window(canvas, x0 - pan * f, kFrame));
  }
}

// The same at kPanPerFrame.
void writePanDrive(const std::filesystem::path& dir, int count, int lag, int gap = -1) {
  writeFastPanDrive(dir, count, lag, kPanPerFrame, 31, gap);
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

// The programs keep OpenCV on the calling thread (keepOpenCvOnCallingThread);
// that must change speed only, never a detection.
TEST(DriveMovementDetection, SameResultWithOrWithoutOpenCvThreads) {
  TempDir tmp;
  writePanDrive(tmp.path(), 14, 3);
  const Drive drive = Drive::open(tmp.path());
  const int before = cv::getNumThreads();
  for (const std::string method : {"thesis", "klt"}) {
    cv::setNumThreads(-1);  // OpenCV's default: all cores
    EXPECT_GT(cv::getNumThreads(), 1);
    const auto threaded = detectDriveMovement(drive, method, DriveDetectionOptions{}, FrameRange{}, JobControl{});
    keepOpenCvOnCallingThread();
    EXPECT_EQ(cv::getNumThreads(), 1);
    const auto serial = detectDriveMovement(drive, method, DriveDetectionOptions{}, FrameRange{}, JobControl{});
    ASSERT_EQ(serial.size(), threaded.size());
    int valid = 0;
    for (std::size_t i = 0; i < serial.size(); ++i) {
      EXPECT_EQ(serial[i].flags, threaded[i].flags) << method << " frame " << serial[i].frame;
      if (!serial[i].valid()) continue;
      ++valid;
      EXPECT_EQ(serial[i].shiftX, threaded[i].shiftX) << method << " frame " << serial[i].frame;
      EXPECT_EQ(serial[i].shiftY, threaded[i].shiftY) << method << " frame " << serial[i].frame;
      EXPECT_EQ(serial[i].inliers, threaded[i].inliers) << method << " frame " << serial[i].frame;
    }
    EXPECT_EQ(valid, 11) << method;  // 14 frames, lag 3
  }
  cv::setNumThreads(before);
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
  const auto r = detectDriveMovement(drive, "klt", {}, FrameRange{5, 9}, job);  // frames 5 … 8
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
  a.rotationShiftX = -16.5;
  MovementEstimate b;
  b.frame = 11;
  b.flags = kUniformTexture | kNoEstimate;
  const std::string text = formatDetections({a, b}, 640);
  EXPECT_EQ(text,
            "frame,shift_x,shift_y,class,points,inliers,confidence,flags,rotation_shift_x\n"
            "10,-19.25,0.5,-1,40,31,0.75,4,-16.5\n"
            "11,,,,0,0,0,10,\n");
  const auto rows = parseDetections(text, "d.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].estimate.shiftX, -19.25);
  EXPECT_EQ(rows[0].movementClass, -1);
  EXPECT_EQ(rows[0].estimate.flags, static_cast<unsigned>(kGlare));
  EXPECT_EQ(rows[0].estimate.rotationShiftX, -16.5);
  EXPECT_FALSE(rows[1].estimate.valid());
  EXPECT_TRUE(std::isnan(rows[1].estimate.rotationShiftX));
  // A file from before the rotation column was appended still reads.
  const auto old = parseDetections("frame,shift_x,shift_y,class,points,inliers,confidence,flags\n5,1,2,0,1,1,1,0\n", "v1.csv");
  ASSERT_EQ(old.size(), 1u);
  EXPECT_EQ(old[0].estimate.shiftX, 1.0);
  EXPECT_TRUE(std::isnan(old[0].estimate.rotationShiftX));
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

namespace {

// Every field, NaN equal to NaN: the drive loop must agree bit for bit.
void expectSameEstimate(const MovementEstimate& a, const MovementEstimate& b, const std::string& what) {
  EXPECT_EQ(a.frame, b.frame) << what;
  EXPECT_EQ(a.flags, b.flags) << what;
  EXPECT_EQ(a.points, b.points) << what;
  EXPECT_EQ(a.inliers, b.inliers) << what;
  auto same = [](double x, double y) { return (x != x && y != y) || x == y; };
  EXPECT_TRUE(same(a.shiftX, b.shiftX)) << what << ": " << a.shiftX << " vs " << b.shiftX;
  EXPECT_TRUE(same(a.shiftY, b.shiftY)) << what << ": " << a.shiftY << " vs " << b.shiftY;
  EXPECT_TRUE(same(a.confidence, b.confidence)) << what << ": " << a.confidence << " vs " << b.confidence;
}

// 480×360 colour frames turning at a varying rate and drifting vertically,
// with a blank frame (5: uniform texture), a half-saturated one (11: glare)
// and a gap (8).
void writeTurningDrive(const std::filesystem::path& dir, int count, int lag) {
  const cv::Size size(480, 360);
  std::filesystem::create_directories(dir / "frames");
  Drive d = Drive::create(dir, "turning", 30);
  d.setFramesPattern("frames/%06d.png");
  d.setMovementLag(lag);
  d.save();
  const cv::Mat canvas = digihead::test::texturedCanvas({size.width + 6 * count + 40, size.height + 40}, 7);
  int x = 3 * count + 20;
  for (int f = 0; f < count; ++f) {
    x += (f % 7) - 3;  // −3 … +3 px per frame
    if (f == 8) continue;
    const int y = 20 + (f % 5) - 2;
    cv::Mat frame = canvas(cv::Rect(x, y, size.width, size.height)).clone();
    if (f == 5) frame.setTo(cv::Scalar::all(128));
    if (f == 11) frame(cv::Rect(0, 0, size.width, size.height / 2)).setTo(cv::Scalar::all(255));
    char name[32];
    std::snprintf(name, sizeof name, "%06d.png", f);
    cv::imwrite((dir / "frames" / name).string(), frame);
  }
}

}  // namespace

// The drive loop prepares each frame once (klt: pyramids, corners, the step
// from the frame before) and hands each detection its prepared frames
// t−lag … t; that must give exactly what the detector gives on the decoded
// frames t−lag … t prepared one after the other.
TEST(DriveMovementDetection, PreparedFramesGiveTheChainedEstimates) {
  TempDir tmp;
  constexpr int kLag = 2;
  writeTurningDrive(tmp.path(), 14, kLag);
  const Drive drive = Drive::open(tmp.path());
  const auto source = drive.openFrames();
  // GrayHalf is what klt runs on; Color also takes its greyscale and
  // work-size reduction (480 px is above its work width).
  for (const FrameMode mode : {FrameMode::GrayHalf, FrameMode::Color}) {
    const std::string name = mode == FrameMode::Color ? "colour" : "grey";
    DriveDetectionOptions o;
    o.frameMode = mode;
    o.workers = 2;
    o.chunks = 3;
    const auto run = detectDriveMovement(drive, "klt", o, FrameRange{}, JobControl{});
    const std::vector<int> listed{4, 7, 11, 13};  // partners only earlier, t only later
    const auto sparse = detectDriveMovement(drive, "klt", o, listed, JobControl{});
    const auto detector = createMovementDetector("klt", driveDetectorOptions(drive, *source, mode, o.detector));
    std::map<int, cv::Mat> decoded;
    for (int f = 0; f < 14; ++f)
      if (source->has(f)) decoded[f] = source->read(f, mode);
    auto pairwise = [&](int t) {
      MovementEstimate e;
      e.flags = kNoEstimate;
      if (decoded.count(t) && decoded.count(t - kLag)) {
        std::vector<std::unique_ptr<const PreparedFrame>> prepared;
        std::vector<const PreparedFrame*> chain;
        for (int f = t - kLag; f <= t; ++f) {
          const PreparedFrame* before = prepared.empty() ? nullptr : prepared.back().get();
          prepared.push_back(decoded.count(f) ? detector->prepareAfter(decoded[f], before) : nullptr);
          chain.push_back(prepared.back().get());
        }
        e = detector->detectPreparedChain(chain).estimate;
      }
      e.frame = t;
      return e;
    };
    ASSERT_EQ(run.size(), 13u);
    int valid = 0;
    for (const auto& e : run) {
      expectSameEstimate(e, pairwise(e.frame), name + " frame " + std::to_string(e.frame));
      valid += e.valid();
    }
    EXPECT_GE(valid, 6) << name;  // the drive is not all blank or missing
    ASSERT_EQ(sparse.size(), listed.size());
    for (std::size_t i = 0; i < listed.size(); ++i)
      expectSameEstimate(sparse[i], pairwise(listed[i]), name + " listed frame " + std::to_string(listed[i]));
    // The blank and the saturated frame keep their flags on the prepared path.
    ASSERT_EQ(run[7].frame, 7);
    EXPECT_TRUE(run[7].flags & kUniformTexture) << name;  // its frame t−lag (5) is blank
    EXPECT_TRUE(sparse[2].flags & kGlare) << name;            // frame 11
    EXPECT_TRUE(sparse[2].valid()) << name;
  }
}

TEST(DriveMovementDetection, OneFrameWithItsVectorsMatchesTheDriveRun) {
  TempDir tmp;
  writePanDrive(tmp.path(), 12, 2, 7);
  const Drive drive = Drive::open(tmp.path());
  const auto source = drive.openFrames();
  for (const std::string method : {"thesis", "klt"}) {
    const auto run = detectDriveMovement(drive, method, DriveDetectionOptions{}, FrameRange{}, JobControl{});
    int withVectors = 0;
    for (const MovementEstimate& e : run) {
      const MovementDetection d = detectFrameMovement(drive, *source, method, DriveDetectionOptions{}, e.frame);
      const std::string where = method + " frame " + std::to_string(e.frame);
      expectSameEstimate(d.estimate, e, where);
      if (!e.valid()) {
        EXPECT_TRUE(d.vectors.empty()) << where;
        continue;
      }
      ++withVectors;
      ASSERT_EQ(static_cast<int>(d.vectors.size()), e.points) << where;
      int inliers = 0;
      for (const MotionVector& v : d.vectors) inliers += v.inlier;
      EXPECT_EQ(inliers, e.inliers) << where;
    }
    // Frames 0, 1 lack t−2; 7 is missing, 9 pairs with it: 8 of 11 estimated.
    EXPECT_EQ(withVectors, 8) << method;
  }
  EXPECT_FALSE(detectFrameMovement(drive, *source, "klt", DriveDetectionOptions{}, 9).estimate.valid());
  EXPECT_THROW(detectFrameMovement(drive, *source, "nope", DriveDetectionOptions{}, 5), std::invalid_argument);
}

// A pan of 20 px a frame at lag 10: 200 px of a 320-px frame between t−lag
// and t, beyond the coarse correlation's ±30 % (96 px) by far more than LK's
// reach, but each one-frame step is small. The chain of steps carries the seeds; the
// pair alone loses the frame.
TEST(DriveMovementDetection, KltChainsOneFrameStepsThroughAFastPan) {
  TempDir tmp;
  constexpr int kCount = 16, kLag = 10, kPan = 20;
  writeFastPanDrive(tmp.path(), kCount, kLag, kPan, 5);
  const Drive drive = Drive::open(tmp.path());
  const auto run = detectDriveMovement(drive, "klt", DriveDetectionOptions{}, FrameRange{}, JobControl{});
  ASSERT_EQ(run.size(), static_cast<std::size_t>(kCount));
  const auto source = drive.openFrames();
  const auto pairOnly = createMovementDetector(
      "klt", driveDetectorOptions(drive, *source, FrameMode::GrayHalf, MovementDetectorOptions{}));
  for (int t = kLag; t < kCount; ++t) {
    const MovementEstimate& e = run[static_cast<std::size_t>(t)];
    ASSERT_TRUE(e.valid()) << "frame " << t;
    EXPECT_EQ(e.flags & (kTooFewPoints | kFromSteps), 0u) << "frame " << t;
    EXPECT_NEAR(e.shiftX, kLag * kPan, 0.5) << "frame " << t;
    EXPECT_NEAR(e.shiftY, 0, 0.5) << "frame " << t;
    // The same pair without the frames between: lost or far off.
    const MovementEstimate alone =
        pairOnly->estimate(source->read(t - kLag, FrameMode::GrayHalf), source->read(t, FrameMode::GrayHalf));
    EXPECT_FALSE(alone.valid() && std::abs(alone.shiftX - kLag * kPan) < 0.5) << "frame " << t << ": " << alone.shiftX;
  }
}

// So fast (30 px a frame, 300 of 320 px at lag 10) that frames t−lag and t
// share a strip too narrow for the pair's own tracks: the composed steps
// answer, flagged kFromSteps, with low confidence — an estimate, not a loss.
TEST(DriveMovementDetection, KltAnswersFromTheStepsWhenThePairSharesTooLittle) {
  TempDir tmp;
  constexpr int kCount = 12, kLag = 10, kPan = 30;
  writeFastPanDrive(tmp.path(), kCount, kLag, kPan, 9);
  const Drive drive = Drive::open(tmp.path());
  const auto run = detectDriveMovement(drive, "klt", DriveDetectionOptions{}, FrameRange{kLag, {}}, JobControl{});
  ASSERT_EQ(run.size(), 2u);
  for (const MovementEstimate& e : run) {
    ASSERT_TRUE(e.valid()) << "frame " << e.frame;
    EXPECT_TRUE(e.flags & kFromSteps) << "frame " << e.frame;
    EXPECT_NEAR(e.shiftX, kLag * kPan, 2.0) << "frame " << e.frame;
    EXPECT_EQ(e.confidence, KltDetector::kStepsOnlyConfidence) << "frame " << e.frame;
  }
}
