#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/videoio.hpp>

#include "common/error.h"
#include "drive/accel_stream.h"
#include "drive/drive.h"
#include "record/drive_importer.h"
#include "test_support.h"

using namespace digihead;
using digihead::test::runCommand;
using digihead::test::TempDir;
using digihead::test::writeText;

namespace {

std::string cli() { return DIGIHEAD_CLI; }

/// 20 frames at 25 fps (40 ms a frame), lossless so extraction can be checked.
std::filesystem::path writeClip(const TempDir& tmp) {
  const auto path = tmp / "dashcam.mkv";
  cv::VideoWriter w(path.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('F', 'F', 'V', '1'), 25, cv::Size(48, 32));
  EXPECT_TRUE(w.isOpened());
  for (int f = 0; f < 20; ++f) w.write(digihead::test::numberedFrame(f, cv::Size(48, 32)));
  return path;
}

/// Times in ms from a logger whose clock starts at 1000; y holds the sample's number.
const char* kLog =
    "time,x,y,z\n"
    "1000,0.1,1,9.8\n"
    "1030,0.1,2,9.8\n"
    "1070,0.1,3,9.8\n"
    "1110,0.1,4,9.8\n"
    "1200,0.1,5,9.8\n"
    "1390,0.1,6,9.8\n"
    "1700,0.1,7,9.8\n";

std::vector<std::pair<int, double>> rows(const std::filesystem::path& accel) {
  std::vector<std::pair<int, double>> out;
  const AccelStream stream = AccelStream::read(accel);
  for (const auto& s : stream.samples()) out.emplace_back(s.frame, s.lateral);
  return out;
}

// `import` of `clip` with the sensor log `log` (written to tmp/log.csv) and `flags`, into tmp/drive.
digihead::test::CommandResult importClip(const TempDir& tmp, const std::filesystem::path& clip, const std::string& log,
                                         const std::string& flags) {
  writeText(tmp / "log.csv", log);
  return runCommand(cli() + " import --video " + clip.string() + " --imu " + (tmp / "log.csv").string() + flags + " --out " +
                    (tmp / "drive").string());
}

}  // namespace

TEST(CliImport, VideoBackedDriveWithPositiveOffsetLandsEachSampleOnItsFrame) {
  TempDir tmp;
  const auto clip = writeClip(tmp);
  const auto out = tmp / "drive";
  const auto r = importClip(tmp, clip, kLog, " --offset-ms 130 --lateral-axis y --json");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["frames"], 20);
  EXPECT_EQ(j["storage"], "video");
  EXPECT_EQ(j["imu"]["time_unit"], "ms");
  EXPECT_EQ(j["imu"]["samples_after_video"], 1);
  // Video times 130, 160, 200, 240, 330, 520 ms; 830 ms is past frame 19 (760–800 ms).
  const std::vector<std::pair<int, double>> expect{{3, 1}, {4, 2}, {5, 3}, {6, 4}, {8, 5}, {13, 6}};
  EXPECT_EQ(rows(out / "accel.csv"), expect);
  const Drive d = Drive::open(out);
  EXPECT_EQ(d.video(), "video.mkv");
  EXPECT_EQ(d.fps(), 25);
  EXPECT_TRUE(std::filesystem::exists(clip)) << "the source video is kept";

  const auto info = runCommand(cli() + " info --json " + out.string());
  ASSERT_EQ(info.exitCode, 0) << info.err;
  const auto ij = nlohmann::json::parse(info.out);
  EXPECT_EQ(ij["frames"], 20);
  EXPECT_EQ(ij["accel_samples"], 6);
  EXPECT_EQ(ij["accel_frames_own_sample"], 6);
  EXPECT_EQ(ij["accel_frames_covered"], 17);  // frames 3 … 19 (0 … 2 come before the first sample)
}

TEST(CliImport, NegativeOffsetDropsEarlySamplesAndExtractsFrames) {
  TempDir tmp;
  const auto clip = writeClip(tmp);
  const auto out = tmp / "drive";
  const auto r = importClip(tmp, clip, kLog, " --offset-ms -50 --lateral-axis -y --extract --json");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["storage"], "images");
  EXPECT_EQ(j["imu"]["samples_before_video"], 2);
  // Video times −50, −20 (dropped), 20, 60, 150, 340, 650 ms; the sign is flipped.
  const std::vector<std::pair<int, double>> expect{{0, -3}, {1, -4}, {3, -5}, {8, -6}, {16, -7}};
  EXPECT_EQ(rows(out / "accel.csv"), expect);
  const Drive d = Drive::open(out);
  auto frames = d.openFrames();
  EXPECT_EQ(frames->frameCount(), 20u);
  EXPECT_EQ(frames->firstFrame(), 0);
  EXPECT_EQ(frames->frameSize(), cv::Size(48, 32));
}

TEST(CliImport, OnePerFrameWritesTheGapFilledStream) {
  TempDir tmp;
  const auto clip = writeClip(tmp);
  writeText(tmp / "log.csv", kLog);
  ImportParams p;
  p.video = clip;
  p.imu = tmp / "log.csv";
  p.offsetMs = 130;
  p.lateralAxis = "y";
  p.onePerFrame = true;
  p.out = tmp / "drive";
  const ImportResult r = importDrive(p);
  EXPECT_EQ(r.samplesWritten, 17u);
  const auto got = rows(p.out / "accel.csv");
  ASSERT_EQ(got.size(), 17u);
  EXPECT_EQ(got[0], std::make_pair(3, 1.0));
  EXPECT_EQ(got[4], std::make_pair(7, 4.0));   // frame 7 has no sample: the one before (frame 6)
  EXPECT_EQ(got[16], std::make_pair(19, 6.0));
}

TEST(CliImport, MalformedSensorLogNamesTheLineAndWritesNoDrive) {
  TempDir tmp;
  const auto clip = writeClip(tmp);
  const auto out = tmp / "drive";
  const auto r = importClip(tmp, clip, "time,x,y,z\n0,1,2,3\n10,1,2,3\n20,1,2..5,3\n", "");
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_EQ(r.err, "error: " + (tmp / "log.csv").string() + ": line 4, column 'y': not a finite number: '2..5'\n");
  EXPECT_FALSE(std::filesystem::exists(out / "drive.json"));

  ImportParams p;
  p.video = tmp / "missing.mp4";
  p.out = out;
  EXPECT_THROW(importDrive(p), InputError);
}

TEST(CliImport, RefusesAFolderThatHoldsFiles) {
  TempDir tmp;
  const auto clip = writeClip(tmp);
  writeText(tmp / "drive" / "notes.txt", "mine");
  ImportParams p;
  p.video = clip;
  p.out = tmp / "drive";
  EXPECT_THROW(importDrive(p), OutputError);
  EXPECT_EQ(digihead::test::readText(tmp / "drive" / "notes.txt"), "mine");
}
