#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "common/error.h"
#include "drive/drive.h"
#include "test_support.h"

using namespace digihead;
using digihead::test::numberedFrame;
using digihead::test::TempDir;
using digihead::test::writeImageDrive;

namespace fs = std::filesystem;

namespace {
bool samePixels(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return false;
  return cv::norm(a, b, cv::NORM_INF) == 0;
}
}  // namespace

TEST(ImageSequence, NumberingStartsAnywhereAndGapsAreReported) {
  TempDir tmp;
  writeImageDrive(tmp.path(), 37, 10, cv::Size(33, 20));
  fs::remove(tmp / "frames/000040.png");
  fs::remove(tmp / "frames/000041.png");
  auto src = Drive::open(tmp.path()).openFrames();
  EXPECT_EQ(src->firstFrame(), 37);
  EXPECT_EQ(src->lastFrame(), 46);
  EXPECT_EQ(src->frameCount(), 8u);
  EXPECT_EQ(src->missingFrames(), (std::vector<int>{40, 41}));
  EXPECT_EQ(src->frameSize(), cv::Size(33, 20));
  EXPECT_TRUE(samePixels(src->read(45, FrameMode::Color), numberedFrame(45, cv::Size(33, 20))));
  try {
    src->read(40, FrameMode::Color);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("000040.png: frame 40: frame is missing"), std::string::npos);
  }
}

TEST(ImageSequence, GreyscaleFramesAndModes) {
  TempDir tmp;
  writeImageDrive(tmp.path(), 0, 2, cv::Size(31, 17), /*color=*/false);
  auto src = Drive::open(tmp.path()).openFrames();
  EXPECT_FALSE(src->isColor());
  EXPECT_EQ(src->read(1, FrameMode::Color).type(), CV_8UC3);
  EXPECT_TRUE(samePixels(src->read(1, FrameMode::Gray), numberedFrame(1, cv::Size(31, 17), false)));
  EXPECT_EQ(src->read(1, FrameMode::GrayHalf).size(), cv::Size(16, 9));
}

TEST(ImageSequence, CorruptAndMismatchedFramesNameFileAndFrame) {
  TempDir tmp;
  writeImageDrive(tmp.path(), 0, 4, cv::Size(32, 24), true, "jpg");
  digihead::test::writeText(tmp / "frames/000002.jpg", "\xFF\xD8\xFF garbage");
  cv::imwrite((tmp / "frames/000003.jpg").string(), numberedFrame(3, cv::Size(30, 24)));
  auto src = Drive::open(tmp.path()).openFrames();
  try {
    src->read(2, FrameMode::Color);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), (tmp / "frames/000002.jpg").string());
    EXPECT_EQ(e.where(), "frame 2");
  }
  try {
    src->read(3, FrameMode::Gray);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("size 30x24 differs from the drive's 32x24"), std::string::npos);
  }
  EXPECT_NO_THROW(src->read(1, FrameMode::Color));
}

TEST(ImageSequence, BadPatternAndEmptyFolder) {
  TempDir tmp;
  writeImageDrive(tmp.path(), 0, 1, cv::Size(8, 8));
  auto d = Drive::open(tmp.path());
  d.setFramesPattern("frames/still.png");
  EXPECT_THROW(d.openFrames(), InputError);
  d.setFramesPattern("frames/%06d.jpg");
  EXPECT_THROW(d.openFrames(), InputError);
}

TEST(VideoSource, LosslessVideoMatchesImagesAndSeeksExactly) {
  TempDir tmp;
  const cv::Size size(64, 48);
  const int n = 40;
  writeImageDrive(tmp / "images", 0, n, size);
  {
    cv::VideoWriter w((tmp / "drive.mkv").string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('F', 'F', 'V', '1'), 30, size);
    ASSERT_TRUE(w.isOpened()) << "OpenCV lacks an FFV1 writer";
    for (int f = 0; f < n; ++f) w.write(numberedFrame(f, size));
  }
  Drive video = Drive::create(tmp.path(), "video", 30);
  video.setVideo("drive.mkv");
  video.save();
  auto images = Drive::open(tmp / "images").openFrames();
  auto vid = Drive::open(tmp.path()).openFrames();
  ASSERT_EQ(vid->frameCount(), static_cast<std::size_t>(n));
  ASSERT_EQ(vid->frameSize(), size);
  for (int f = 0; f < n; ++f)
    ASSERT_TRUE(samePixels(vid->read(f, FrameMode::Color), images->read(f, FrameMode::Color))) << "frame " << f;
  // Seeks: backwards, forwards far, forwards near; each equals reading through.
  for (int f : {17, 3, 35, 36, 38, 0, 25}) {
    EXPECT_TRUE(samePixels(vid->read(f, FrameMode::Color), numberedFrame(f, size))) << "seek to " << f;
  }
  auto clone = vid->clone();
  // Grey from a video is converted from the decoded colour (image files may decode to grey directly, ±1 apart).
  EXPECT_TRUE(samePixels(clone->read(21, FrameMode::Gray), convertFrame(images->read(21, FrameMode::Color), FrameMode::Gray)));
  EXPECT_THROW(vid->read(n, FrameMode::Color), InputError);
}

TEST(VideoSource, UnopenableVideoIsAnError) {
  TempDir tmp;
  digihead::test::writeText(tmp / "drive.mp4", "not a video at all");
  Drive d = Drive::create(tmp.path(), "v", 30);
  d.setVideo("drive.mp4");
  EXPECT_THROW(d.openFrames(), InputError);
  d.setVideo("missing.mp4");
  EXPECT_THROW(d.openFrames(), InputError);
}
