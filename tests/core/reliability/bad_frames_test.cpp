// Corrupt, truncated and mis-sized frames in the middle of a drive: the frame
// source names them, batch jobs skip them under the Skip policy and stop on
// them under Fail (--strict).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "common/error.h"
#include "drive/drive.h"
#include "drive/frame_file_name.h"
#include "drive/frame_source.h"
#include "drive/unreadable_frames.h"
#include "movement/drive_movement_detection.h"
#include "test_support.h"

using namespace digihead;
using digihead::test::numberedFrame;
using digihead::test::readText;
using digihead::test::TempDir;
using digihead::test::writeImageDrive;
using digihead::test::writeText;
namespace fs = std::filesystem;

namespace {

std::string frameName(int f, const std::string& ext) { return "frames/" + frameFileName(f, ext); }

// The error read() gives for `frame`, or an empty string if it reads fine.
std::string readError(FrameSource& src, int frame, FrameMode mode, bool* unreadable = nullptr) {
  try {
    src.read(frame, mode);
    return {};
  } catch (const UnreadableFrameError& e) {
    if (unreadable) *unreadable = true;
    EXPECT_EQ(e.frame(), frame);
    return e.what();
  } catch (const InputError& e) {
    if (unreadable) *unreadable = false;
    return e.what();
  }
}

// A textured drive (a detector finds points in it) of `count` JPEG frames.
void writeTexturedDrive(const fs::path& dir, int count, cv::Size size, int lag) {
  test::writeTexturedDrive(dir, count, size, lag, 7, size.width + 4 * count);
}

}  // namespace

TEST(BadFrames, TruncatedAndCorruptJpegAndPngAreUnreadableFramesNamingFileAndFrame) {
  for (const std::string ext : {"jpg", "png"}) {
    TempDir tmp;
    writeImageDrive(tmp.path(), 0, 8, cv::Size(32, 24), true, ext);
    test::truncateFile(tmp / frameName(2, ext), 0.5);
    {  // Corrupt: the right signature, then garbage.
      std::string bytes = readText(tmp / frameName(3, ext));
      for (std::size_t i = 16; i < bytes.size(); ++i) bytes[i] = static_cast<char>((i * 37) & 0xff);
      writeText(tmp / frameName(3, ext), bytes);
    }
    writeText(tmp / frameName(4, ext), "");                    // empty file
    writeText(tmp / frameName(5, ext), "not an image at all");  // plain text
    auto src = Drive::open(tmp.path()).openFrames();
    for (int f : {2, 3, 4, 5})
      for (FrameMode mode : {FrameMode::Color, FrameMode::Gray, FrameMode::GrayHalf}) {
        bool unreadable = false;
        const std::string msg = readError(*src, f, mode, &unreadable);
        EXPECT_TRUE(unreadable) << ext << " frame " << f << ": " << msg;
        EXPECT_NE(msg.find((tmp / frameName(f, ext)).string() + ": frame " + std::to_string(f) + ": "), std::string::npos) << msg;
      }
    for (int f : {0, 1, 6, 7}) EXPECT_EQ(readError(*src, f, FrameMode::Color), "") << ext << " frame " << f;
  }
}

TEST(BadFrames, TruncatedJpegMessageSaysTruncated) {
  TempDir tmp;
  writeImageDrive(tmp.path(), 0, 3, cv::Size(64, 48), true, "jpg");
  test::truncateFile(tmp / frameName(1, "jpg"), 0.8);  // libjpeg alone would decode this with grey rows
  auto src = Drive::open(tmp.path()).openFrames();
  EXPECT_EQ(readError(*src, 1, FrameMode::Color),
            (tmp / frameName(1, "jpg")).string() + ": frame 1: truncated JPEG (no end-of-image marker after the image data)");
  // Bytes after the end-of-image marker (some cameras append some) are fine.
  std::ofstream(tmp / frameName(2, "jpg"), std::ios::binary | std::ios::app) << "trailer";
  EXPECT_EQ(readError(*src, 2, FrameMode::Color), "");
}

TEST(BadFrames, FramesOfADifferentSizeAreUnreadableFrames) {
  TempDir tmp;
  writeImageDrive(tmp.path(), 0, 5, cv::Size(32, 24), true, "png");
  cv::imwrite((tmp / frameName(3, "png")).string(), numberedFrame(3, cv::Size(24, 32)));
  auto src = Drive::open(tmp.path()).openFrames();
  for (FrameMode mode : {FrameMode::Color, FrameMode::Gray, FrameMode::GrayHalf}) {
    bool unreadable = false;
    const std::string msg = readError(*src, 3, mode, &unreadable);
    EXPECT_TRUE(unreadable);
    // The grey half-size mode compares half sizes.
    const std::string want = mode == FrameMode::GrayHalf ? "size 12x16 differs from the drive's 16x12"
                                                         : "size 24x32 differs from the drive's 32x24";
    EXPECT_NE(msg.find(want), std::string::npos) << msg;
  }
}

TEST(BadFrames, CorruptFirstFrameDoesNotMakeTheDriveUnreadable) {
  TempDir tmp;
  writeImageDrive(tmp.path(), 5, 4, cv::Size(32, 24), true, "png");
  writeText(tmp / frameName(5, "png"), "garbage");
  auto src = Drive::open(tmp.path()).openFrames();
  EXPECT_EQ(src->frameSize(), cv::Size(32, 24));
  EXPECT_EQ(src->frameCount(), 4u);
  bool unreadable = false;
  readError(*src, 5, FrameMode::Color, &unreadable);
  EXPECT_TRUE(unreadable);
  EXPECT_EQ(readError(*src, 6, FrameMode::Color), "");
  // If no frame decodes at all, opening fails and says so.
  for (int f = 6; f < 9; ++f) writeText(tmp / frameName(f, "png"), "garbage");
  try {
    Drive::open(tmp.path()).openFrames();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), (tmp / "frames").string() + ": none of the 4 frames can be decoded");
  }
}

TEST(BadFrames, AbsentFrameIsAPlainInputErrorNotSkippable) {
  TempDir tmp;
  writeImageDrive(tmp.path(), 0, 4, cv::Size(16, 16), true, "png");
  fs::remove(tmp / frameName(2, "png"));
  auto src = Drive::open(tmp.path()).openFrames();
  UnreadableFrames skip(UnreadableFramePolicy::Skip);
  EXPECT_THROW(skip.read(*src, 2, FrameMode::Color), InputError);
  EXPECT_EQ(skip.count(), 0u);
}

TEST(BadFrames, PolicySkipRecordsOncePolicyFailRethrows) {
  TempDir tmp;
  writeImageDrive(tmp.path(), 0, 6, cv::Size(16, 12), true, "png");
  writeText(tmp / frameName(4, "png"), "broken");
  writeText(tmp / frameName(1, "png"), "broken");
  auto src = Drive::open(tmp.path()).openFrames();
  UnreadableFrames skip(UnreadableFramePolicy::Skip);
  for (int f = 0; f < 6; ++f) {
    const cv::Mat m = skip.read(*src, f, FrameMode::Color);
    EXPECT_EQ(m.empty(), f == 1 || f == 4) << f;
  }
  skip.read(*src, 4, FrameMode::Gray);  // a second time: still listed once
  ASSERT_EQ(skip.count(), 2u);
  const auto list = skip.skipped();
  EXPECT_EQ(list[0].frame, 1);
  EXPECT_EQ(list[1].frame, 4);
  EXPECT_EQ(list[1].file, (tmp / frameName(4, "png")).string());
  EXPECT_EQ(list[1].reason, "cannot decode image (corrupt or truncated)");
  EXPECT_TRUE(skip.contains(4));
  EXPECT_FALSE(skip.contains(3));
  EXPECT_EQ(skip.summary(1), "skipped 2 unreadable frames: " + (tmp / frameName(1, "png")).string() +
                                 " (frame 1): cannot decode image (corrupt or truncated); and 1 more");

  UnreadableFrames fail(UnreadableFramePolicy::Fail);
  EXPECT_NO_THROW(fail.read(*src, 3, FrameMode::Color));
  EXPECT_THROW(fail.read(*src, 4, FrameMode::Color), UnreadableFrameError);
  EXPECT_EQ(fail.count(), 0u);
  EXPECT_EQ(fail.summary(), "");
}

TEST(BadFrames, DetectionSkipsACorruptMiddleFrameAndGoesOn) {
  TempDir good, bad;
  const int lag = 2, n = 24;
  writeTexturedDrive(good.path(), n, cv::Size(96, 64), lag);
  writeTexturedDrive(bad.path(), n, cv::Size(96, 64), lag);
  test::truncateFile(bad / frameName(10, "jpg"), 0.6);
  DriveDetectionOptions o;
  o.workers = 2;
  const auto expected = detectDriveMovement(Drive::open(good.path()), "klt", o, FrameRange{}, JobControl{});

  for (int chunks : {1, 3, 7}) {
    UnreadableFrames skipped(UnreadableFramePolicy::Skip);
    o.unreadable = &skipped;
    o.chunks = chunks;
    const auto got = detectDriveMovement(Drive::open(bad.path()), "klt", o, FrameRange{}, JobControl{});
    ASSERT_EQ(got.size(), expected.size());
    int valid = 0;
    for (std::size_t i = 0; i < got.size(); ++i) {
      const int f = got[i].frame;
      if (f == 10 || f == 10 + lag) {
        EXPECT_EQ(got[i].flags, kNoEstimate) << "frame " << f;
        continue;
      }
      if (f > 10 && f < 10 + lag) {
        // klt's chain t−lag … t runs through the bad frame: the pair is
        // tracked from the coarse guess instead, still an estimate.
        ASSERT_TRUE(got[i].valid()) << "frame " << f;
        EXPECT_NEAR(got[i].shiftX, expected[i].shiftX, 0.05) << "frame " << f;
        valid += 1;
        continue;
      }
      EXPECT_EQ(got[i].flags, expected[i].flags) << "frame " << f;
      EXPECT_EQ(got[i].points, expected[i].points) << "frame " << f;
      if (expected[i].valid()) {
        EXPECT_EQ(got[i].shiftX, expected[i].shiftX) << "frame " << f;
      }
      valid += got[i].valid();
    }
    EXPECT_GT(valid, n / 2) << "the job went on after the bad frame";
    ASSERT_EQ(skipped.count(), 1u);
    EXPECT_EQ(skipped.skipped()[0].frame, 10);
  }
  // Strict: the same drive is an error naming the frame.
  UnreadableFrames strict(UnreadableFramePolicy::Fail);
  o.unreadable = &strict;
  try {
    detectDriveMovement(Drive::open(bad.path()), "klt", o, FrameRange{}, JobControl{});
    FAIL();
  } catch (const UnreadableFrameError& e) {
    EXPECT_EQ(e.frame(), 10);
    EXPECT_EQ(e.file(), (bad / frameName(10, "jpg")).string());
  }
  // Without a policy object an unreadable frame is an error too (library default).
  o.unreadable = nullptr;
  EXPECT_THROW(detectDriveMovement(Drive::open(bad.path()), "klt", o, FrameRange{}, JobControl{}), InputError);
}

namespace {
void writeVideoDrive(const fs::path& dir, int frames, cv::Size size) {
  {
    cv::VideoWriter w((dir / "drive.mkv").string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('F', 'F', 'V', '1'), 30, size);
    ASSERT_TRUE(w.isOpened());
    for (int f = 0; f < frames; ++f) w.write(numberedFrame(f, size));
  }
  Drive d = Drive::create(dir, "clip", 30);
  d.setVideo("drive.mkv");
  d.save();
}
}  // namespace

TEST(BadFrames, VideoThatCannotBeOpenedNamesTheFile) {
  TempDir tmp;
  Drive d = Drive::create(tmp.path(), "clip", 30);
  d.setVideo("drive.mkv");
  d.save();
  try {
    Drive::open(tmp.path()).openFrames();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), (tmp / "drive.mkv").string() + ": video file does not exist");
  }
  writeText(tmp / "drive.mkv", std::string(4096, 'x'));
  try {
    Drive::open(tmp.path()).openFrames();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), (tmp / "drive.mkv").string());
  }
}

TEST(BadFrames, VideoThatEndsEarlyGivesUnreadableFramesNotACrash) {
  TempDir tmp;
  const cv::Size size(48, 32);
  writeVideoDrive(tmp.path(), 30, size);
  auto src = Drive::open(tmp.path()).openFrames();
  const std::size_t claimed = src->frameCount();
  ASSERT_EQ(claimed, 30u);
  // Cut the file: the container still claims 30 frames but fewer decode.
  test::truncateFile(tmp / "drive.mkv", 0.5);
  src = Drive::open(tmp.path()).openFrames();
  UnreadableFrames skip(UnreadableFramePolicy::Skip);
  int decoded = 0;
  for (int f = src->firstFrame(); f <= src->lastFrame(); ++f) decoded += !skip.read(*src, f, FrameMode::Color).empty();
  EXPECT_GT(decoded, 0);
  EXPECT_EQ(static_cast<std::size_t>(decoded) + skip.count(), src->frameCount());
  // Here the cut file still claims 30 frames and 15 decode.
  ASSERT_GT(skip.count(), 0u) << "the truncated video no longer claims more frames than it holds";
  const auto first = skip.skipped().front();
  EXPECT_EQ(first.frame, decoded);
  EXPECT_EQ(first.file, (tmp / "drive.mkv").string());
  EXPECT_NE(first.reason.find("video ended early"), std::string::npos) << first.reason;
  // Reading a decodable frame again after the failures seeks back correctly.
  const cv::Mat again = src->read(3, FrameMode::Color);
  EXPECT_EQ(cv::norm(again, numberedFrame(3, size), cv::NORM_INF), 0);
}
