#include <gtest/gtest.h>

#include <filesystem>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "drive/annotation_store.h"
#include "drive/drive.h"
#include "movement/detection_file.h"
#include "movement_test_images.h"
#include "test_support.h"

using namespace digihead;
using digihead::test::runCommand;
using digihead::test::TempDir;

namespace {

std::string cli() { return DIGIHEAD_CLI; }

// 8 frames panning 6 px a frame (content moving right), lag 2: shift +12, which
// at 320 px (bands scaled to half the 640-px widths) is Right2.
void writeDrive(const std::filesystem::path& dir, const std::string& style) {
  std::filesystem::create_directories(dir / "frames");
  Drive d = Drive::create(dir, dir.filename().string(), 30);
  d.setMovementLag(2);
  d.setFramesPattern("frames/%06d.png");
  d.extra()["style"] = style;
  d.save();
  const cv::Size size(320, 240);
  const cv::Mat canvas = digihead::test::texturedCanvas({size.width + 60, size.height + 10}, 41);
  for (int f = 0; f < 8; ++f) {
    char name[32];
    std::snprintf(name, sizeof name, "%06d.png", f);
    cv::imwrite((dir / "frames" / name).string(), digihead::test::window(canvas, 50 - 6 * f, size));
  }
  MovementDots truth;
  for (int f = 2; f < 8; ++f) truth.set({f, 159.5 + 12.4, 119.5, {}});  // Right2
  AnnotationStore(d.truthDir()).writeMovement(truth);
}

}  // namespace

TEST(CliMovement, DetectWritesTheDetectionCsv) {
  TempDir tmp;
  writeDrive(tmp / "city1", "city");
  const auto r = runCommand(cli() + " detect " + (tmp / "city1").string() + " --method klt --range 1:6 --out " +
                            (tmp / "d.csv").string());
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto rows = readDetections(tmp / "d.csv");
  ASSERT_EQ(rows.size(), 6u);
  EXPECT_EQ(rows[0].estimate.frame, 1);
  EXPECT_FALSE(rows[0].estimate.valid());  // frame −1 does not exist
  EXPECT_NEAR(rows[1].estimate.shiftX, 12, 0.5);
  EXPECT_EQ(rows[1].movementClass, 2);

  const auto j = runCommand(cli() + " detect " + (tmp / "city1").string() + " --method thesis --json");
  ASSERT_EQ(j.exitCode, 0) << j.err;
  const auto json = nlohmann::json::parse(j.out);
  EXPECT_EQ(json["method"], "thesis");
  ASSERT_EQ(json["frames"].size(), 8u);
  EXPECT_TRUE(json["frames"][0]["shift_x"].is_null());
  EXPECT_EQ(json["frames"][4]["class_name"], "Right2");

  const auto bad = runCommand(cli() + " detect " + (tmp / "nowhere").string());
  EXPECT_EQ(bad.exitCode, 1);
  EXPECT_NE(bad.err.find("nowhere"), std::string::npos) << bad.err;
}

TEST(CliMovement, EvaluateMovementReportsTheSchema) {
  TempDir tmp;
  writeDrive(tmp / "town", "city");
  writeDrive(tmp / "pass", "mountain");
  const auto r = runCommand(cli() + " evaluate-movement " + (tmp / "town").string() + " " + (tmp / "pass").string() +
                            " --method thesis klt --gold truth --json");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["results"].size(), 4u);
  for (const auto& row : j["results"]) {
    EXPECT_EQ(row["frames"], 6);
    EXPECT_EQ(row["error_adjacent"], 0.0) << row.dump();
    EXPECT_EQ(row["error_exact"], 0.0) << row.dump();
    EXPECT_LT(row["mae_px"].get<double>(), 0.9) << row.dump();
  }
  EXPECT_EQ(j["results"][0]["drive"], "town");
  EXPECT_EQ(j["results"][1]["method"], "klt");
  EXPECT_EQ(j["by_style"]["mountain"]["klt"]["error_adjacent"]["drives"], 1);

  const auto text = runCommand(cli() + " evaluate-movement " + (tmp / "town").string() + " --method klt");
  ASSERT_EQ(text.exitCode, 0) << text.err;
  EXPECT_NE(text.out.find("Standard Deviation"), std::string::npos);
  const auto unknown = runCommand(cli() + " evaluate-movement " + (tmp / "town").string() + " --method sift");
  EXPECT_EQ(unknown.exitCode, 1);
  EXPECT_NE(unknown.err.find("sift"), std::string::npos);
  const auto noGold = runCommand(cli() + " evaluate-movement " + (tmp / "town").string() + " --gold annotations");
  EXPECT_EQ(noGold.exitCode, 1);
  EXPECT_NE(noGold.err.find("movement.csv"), std::string::npos) << noGold.err;
}
