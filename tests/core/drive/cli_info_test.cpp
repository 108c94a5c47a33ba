#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/videoio.hpp>

#include "drive/accel_stream.h"
#include "drive/annotation_store.h"
#include "drive/drive.h"
#include "test_support.h"

using namespace digihead;
using digihead::test::runCommand;
using digihead::test::TempDir;

namespace {
std::string cli() { return DIGIHEAD_CLI; }
}  // namespace

TEST(CliInfo, ReportsImageDriveAsJson) {
  TempDir tmp;
  digihead::test::writeImageDrive(tmp.path(), 1, 12, cv::Size(40, 30), true, "jpg");
  std::filesystem::remove(tmp / "frames/000005.jpg");
  digihead::test::writeText(tmp / "accel.csv", "frame,lateral\n1,0.1\n1,0.2\n3,0.3\n");
  AnnotationStore store(tmp / "annotations");
  MovementDots dots;
  dots.set({11, 21.5, 14.5, {}});
  store.writeMovement(dots);
  store.writeMask(11, cv::Mat(30, 40, CV_8UC1, cv::Scalar(1)));

  const auto r = runCommand(cli() + " info --json " + tmp.path().string());
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["frames"], 11);
  EXPECT_EQ(j["first_frame"], 1);
  EXPECT_EQ(j["last_frame"], 12);
  EXPECT_EQ(j["missing_frames"], nlohmann::json::array({5}));
  EXPECT_EQ(j["width"], 40);
  EXPECT_EQ(j["height"], 30);
  EXPECT_EQ(j["storage"], "images");
  EXPECT_EQ(j["accel_samples"], 3);
  EXPECT_EQ(j["accel_frames_own_sample"], 2);
  EXPECT_EQ(j["accel_frames_covered"], 12);
  EXPECT_EQ(j["movement_annotations"], 1);
  EXPECT_EQ(j["region_annotations"], 1);
}

TEST(CliInfo, ReportsVideoDriveAsText) {
  TempDir tmp;
  {
    cv::VideoWriter w((tmp / "drive.mkv").string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('F', 'F', 'V', '1'), 30,
                      cv::Size(48, 32));
    ASSERT_TRUE(w.isOpened());
    for (int f = 0; f < 9; ++f) w.write(digihead::test::numberedFrame(f, cv::Size(48, 32)));
  }
  Drive d = Drive::create(tmp.path(), "clip", 30);
  d.setVideo("drive.mkv");
  d.save();
  const auto r = runCommand(cli() + " info " + tmp.path().string());
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("drive        clip (video)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("frames       9 (0 .. 8)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("size         48x32 colour"), std::string::npos) << r.out;
}

TEST(CliInfo, BadInputGivesErrorOnStderrAndNonZeroExit) {
  TempDir tmp;
  digihead::test::writeImageDrive(tmp.path(), 0, 3, cv::Size(16, 16));
  digihead::test::writeText(tmp / "accel.csv", "frame,lateral\n0,1\n1,oops\n");
  const auto r = runCommand(cli() + " info " + tmp.path().string());
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_TRUE(r.out.empty());
  EXPECT_EQ(r.err, "error: " + (tmp / "accel.csv").string() + ": line 3, column 'lateral': not a finite number: 'oops'\n");
  EXPECT_NE(runCommand(cli() + " info").exitCode, 0);
  EXPECT_EQ(runCommand(cli() + " info --help").exitCode, 0);
}
