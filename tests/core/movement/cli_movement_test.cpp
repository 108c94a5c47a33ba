#include <gtest/gtest.h>

#include <filesystem>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "common/error.h"
#include "drive/annotation_store.h"
#include "drive/drive.h"
#include "movement/calibrated_drive_movement.h"
#include "movement/detection_file.h"
#include "movement/drive_movement_detection.h"
#include "movement_test_images.h"
#include "test_support.h"

using namespace digihead;
using digihead::test::runCommand;
using digihead::test::TempDir;
using digihead::test::writeText;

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
  const auto r = runCommand(cli() + " detect " + (tmp / "city1").string() + " --method klt --range 1:7 --out " +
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
  ASSERT_TRUE(json["frames"][4].contains("rotation_shift_x"));
  EXPECT_TRUE(json["frames"][4]["rotation_shift_x"].is_null());  // the thesis tracker has no rotation part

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

// Without a calibration file, klt-cal fits its gains on the drive's hand
// dots, and a dot's own frame is scored with gains fitted without it: here
// two dots, so each frame that is a dot gets the other dot's gains (folds
// shrink to leave-one-out) and any other frame both dots' gains. One plain
// least-squares round, so the gains are the closed form of the prior-pulled
// fit: g = (λ + Σ r·y) / (λ + Σ r²), λ = (2 px / 0.1)² = 400, r the estimate
// (no focal length: all of it counts as rotation), y the dot's shift.
TEST(CalibratedMovement, DotFramesAreScoredWithGainsFittedWithoutThem) {
  TempDir tmp;
  writeDrive(tmp / "pan", "city");
  const Drive drive = Drive::open(tmp / "pan");
  MovementDots hand;
  hand.set({3, 159.5 + 24, 119.5, {}});
  hand.set({5, 159.5 + 12, 119.5, {}});
  AnnotationStore(drive.annotationsDir()).writeMovement(hand);

  const std::vector<int> frames{3, 4, 5};
  const auto raw = detectDriveMovement(drive, "klt", DriveDetectionOptions{}, frames, JobControl{});
  ASSERT_EQ(raw.size(), 3u);
  for (const auto& e : raw) ASSERT_TRUE(e.valid()) << e.frame;
  const double r3 = raw[0].shiftX, r4 = raw[1].shiftX, r5 = raw[2].shiftX;
  ASSERT_NEAR(r3, 12, 0.5);

  CalibratedMethodOptions o;
  o.fit.rounds = 1;
  const auto cal = calibratedMethodEstimates(drive, "klt-cal", frames, o, JobControl{});
  ASSERT_EQ(cal.size(), 3u);
  const double lambda = 400;
  const double gainFrom5 = (lambda + r5 * 12) / (lambda + r5 * r5);
  const double gainFrom3 = (lambda + r3 * 24) / (lambda + r3 * r3);
  const double gainFromBoth = (lambda + r3 * 24 + r5 * 12) / (lambda + r3 * r3 + r5 * r5);
  EXPECT_NEAR(cal[0].shiftX, gainFrom5 * r3, 1e-9);  // frame 3: fitted on dot 5 alone
  EXPECT_NEAR(cal[1].shiftX, gainFromBoth * r4, 1e-9);
  EXPECT_NEAR(cal[2].shiftX, gainFrom3 * r5, 1e-9);   // frame 5: fitted on dot 3 alone
  EXPECT_GT(cal[2].shiftX, r5 + 2);                   // dot 3 says the detector is short

  // A drive without hand dots gives no evidence: the gains stay 1.
  writeDrive(tmp / "bare", "city");
  const Drive bare = Drive::open(tmp / "bare");
  const auto plain = detectDriveMovement(bare, "klt", DriveDetectionOptions{}, frames, JobControl{});
  const auto same = calibratedMethodEstimates(bare, "klt-cal", frames, CalibratedMethodOptions{}, JobControl{});
  ASSERT_EQ(same.size(), plain.size());
  for (std::size_t i = 0; i < same.size(); ++i) EXPECT_EQ(same[i].shiftX, plain[i].shiftX);
}

// calibrate-movement writes a calibration; detect and evaluate-movement apply
// it to another drive; a bad calibration file is named in the error.
TEST(CliMovement, CalibrateMovementWritesGainsThatOtherDrivesUse) {
  TempDir tmp;
  writeDrive(tmp / "a", "city");
  writeDrive(tmp / "b", "city");
  MovementDots hand;
  for (int f = 2; f < 8; ++f) hand.set({f, 159.5 + 15, 119.5, {}});  // the detector's 12 px are 25 % short
  AnnotationStore(Drive::open(tmp / "a").annotationsDir()).writeMovement(hand);
  const auto fit = runCommand(cli() + " calibrate-movement " + (tmp / "a").string() + " --out " + (tmp / "cal.json").string());
  ASSERT_EQ(fit.exitCode, 0) << fit.err;
  const MovementCalibration c = MovementCalibration::load(tmp / "cal.json");
  EXPECT_EQ(c.dots(), 6u);
  EXPECT_GT(c.rotationGain(), 1.1);
  EXPECT_LT(c.rotationGain(), 1.25);
  EXPECT_EQ(c.provenance()["drives"][0], "a");

  const auto d = runCommand(cli() + " detect " + (tmp / "b").string() + " --method klt-cal --calibration " +
                            (tmp / "cal.json").string() + " --range 4:5 --json");
  ASSERT_EQ(d.exitCode, 0) << d.err;
  const auto raw = runCommand(cli() + " detect " + (tmp / "b").string() + " --method klt --range 4:5 --json");
  ASSERT_EQ(raw.exitCode, 0) << raw.err;
  const double calibrated = nlohmann::json::parse(d.out)["frames"][0]["shift_x"].get<double>();
  const double plain = nlohmann::json::parse(raw.out)["frames"][0]["shift_x"].get<double>();
  EXPECT_NEAR(calibrated, c.rotationGain() * plain, 1e-9);

  const auto bench = runCommand(cli() + " detect " + (tmp / "a").string() + " --method klt-cal --bench --json");
  ASSERT_EQ(bench.exitCode, 0) << bench.err;
  EXPECT_EQ(nlohmann::json::parse(bench.out)["pairs"], 6);  // frames 2..7 (lag 2)

  const auto ev = runCommand(cli() + " evaluate-movement " + (tmp / "b").string() + " --method klt klt-cal --calibration " +
                             (tmp / "cal.json").string() + " --gold truth --json");
  ASSERT_EQ(ev.exitCode, 0) << ev.err;
  EXPECT_EQ(nlohmann::json::parse(ev.out)["results"][1]["method"], "klt-cal");

  writeText(tmp / "bad.json", R"({"format": "digihead-movement-calibration", "version": 1, "rotation_gain": "x", "parallax_gain": 1})");
  const auto bad = runCommand(cli() + " detect " + (tmp / "b").string() + " --method klt-cal --calibration " +
                              (tmp / "bad.json").string());
  EXPECT_EQ(bad.exitCode, 1);
  EXPECT_NE(bad.err.find("bad.json"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("rotation_gain"), std::string::npos) << bad.err;
  const auto noDots = runCommand(cli() + " calibrate-movement " + (tmp / "b").string() + " --out " + (tmp / "c2.json").string());
  EXPECT_EQ(noDots.exitCode, 1);
  EXPECT_NE(noDots.err.find("movement.csv"), std::string::npos) << noDots.err;
  EXPECT_FALSE(std::filesystem::exists(tmp / "c2.json"));
}
