#include "annotate/drive_annotation.h"

#include <atomic>

#include <gtest/gtest.h>

#include "drive/annotation_store.h"
#include "test_support.h"

namespace digihead {
namespace {

// 40 frames of 16×8; Center grid: lower half safe; Right2 grid: lower half unsafe.
struct Fixture {
  test::TempDir dir;
  PGridSet set;
  FrameShifts shifts;
  Fixture() {
    test::writeImageDrive(dir.path(), 0, 40, {16, 8}, false);
    cv::Mat safe(8, 16, CV_8UC1, cv::Scalar(2));
    safe(cv::Rect(0, 4, 16, 4)).setTo(1);
    set.add(0, safe);
    set.add(2, cv::Mat(8, 16, CV_8UC1, cv::Scalar(2)));
    for (int f = 0; f < 40; ++f)
      if (f != 7) shifts[f] = f % 2 ? 0.5 : 0.0;  // odd frames Right2 (bands scale with width: 0.375-0.625 px), frame 7 without an estimate
  }
};

TEST(DriveAnnotation, MasksLoadAsADrivesAnnotations) {
  Fixture fx;
  DriveAnnotationOptions o;
  o.confidence = true;
  o.overlay = true;
  const DriveAnnotationResult r =
      annotateDrive(Drive::open(fx.dir.path()), *makeGridAnnotator(fx.set, {2, 0.9, {}}), fx.shifts, fx.dir / "out", o);
  EXPECT_EQ(r.frames, 40u);
  EXPECT_EQ(r.framesWithoutClass, 1u);
  EXPECT_EQ(r.framesPerClass.at(2), 19u);
  EXPECT_EQ(r.framesPerClass.at(0), 21u);
  const AnnotationStore out(fx.dir / "out");
  ASSERT_EQ(out.maskFrames().size(), 40u);
  const cv::Mat centre = out.readMask(0, {16, 8});
  EXPECT_EQ(centre.at<unsigned char>(0, 0), 2);
  EXPECT_EQ(centre.at<unsigned char>(7, 15), 1);
  EXPECT_EQ(out.readMask(1).at<unsigned char>(7, 15), 2);  // Right2
  EXPECT_EQ(out.readMask(7).at<unsigned char>(7, 15), 1);  // no estimate: Center
  EXPECT_TRUE(std::filesystem::exists(fx.dir / "out" / "confidence" / "000003.png"));
  EXPECT_TRUE(std::filesystem::exists(fx.dir / "out" / "overlay" / "000003.jpg"));
  // A set of another size is refused.
  PGridSet other;
  other.add(0, cv::Mat(4, 4, CV_8UC1, cv::Scalar(1)));
  try {
    annotateDrive(Drive::open(fx.dir.path()), *makeGridAnnotator(other, {2, 0.9, {}}), fx.shifts, fx.dir / "out2", o);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "the grids are 4x4 but the drive's frames are 16x8");
  }
  EXPECT_FALSE(std::filesystem::exists(fx.dir / "out2"));  // refused before anything is written
}

TEST(DriveAnnotation, CancelledRunLeavesOnlyWholeFiles) {
  Fixture fx;
  std::stop_source stop;
  JobControl job;
  job.stop = stop.get_token();
  std::atomic<int> calls{0};
  job.progress = [&](std::size_t, std::size_t) {
    if (++calls == 5) stop.request_stop();
  };
  DriveAnnotationOptions o;
  o.workers = 2;
  EXPECT_THROW(annotateDrive(Drive::open(fx.dir.path()), *makeGridAnnotator(fx.set, {2, 0.9, {}}), fx.shifts, fx.dir / "out", o, job),
               JobCancelled);
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(fx.dir / "out" / "regions")) {
    ++files;
    const std::string name = e.path().filename().string();
    ASSERT_EQ(name.size(), 10u) << "stray file " << name;  // NNNNNN.png, no temporaries
    EXPECT_NO_THROW(readRegionMask(e.path(), {16, 8})) << name;
  }
  EXPECT_GE(files, 5u);
  EXPECT_LT(files, 40u);
}

}  // namespace
}  // namespace digihead
