#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "accel/accel_drive_methods.h"
#include "accel/accel_model.h"
#include "accel/accel_samples.h"
#include "movement/movement_evaluation.h"
#include "drive/accel_stream.h"
#include "drive/annotation_store.h"
#include "drive/drive.h"
#include "test_support.h"

namespace digihead {
namespace {

std::string cli() { return DIGIHEAD_CLI; }

// A 64×48 drive of 300 frames whose gold shift is an exact linear function of
// "back 10, length 10" of the accelerometer (px of a 64-px frame: 1/10 of
// the 640-px reference), with dots every 3rd frame.
void writeAccelDrive(const std::filesystem::path& dir, double phase) {
  test::writeImageDrive(dir, 0, 300, cv::Size(64, 48), false, "png");
  AccelStream a;
  std::vector<double> lat;
  for (int f = 0; f < 300; ++f) {
    lat.push_back(3 * std::sin(f / 17.0 + phase));
    a.append({f, lat.back(), {}});
  }
  a.write(Drive::open(dir).accelPath());
  MovementDots dots;
  for (int f = 60; f < 300; f += 3) {
    double s = 0;
    for (int i = f - 9; i <= f; ++i) s += lat[static_cast<std::size_t>(i)];
    dots.set({f, 31.5 + 0.2 * s, 23.5, {}});
  }
  AnnotationStore(Drive::open(dir).annotationsDir()).writeMovement(dots);
}

TEST(CliTrainAccel, TrainsSavesAndTheModelAppliesToAnotherDrive) {
  test::TempDir tmp;
  writeAccelDrive(tmp / "a", 0);
  writeAccelDrive(tmp / "b", 1.3);
  const auto model = (tmp / "m.json").string();
  const auto r = test::runCommand(cli() + " train-accel " + (tmp / "a").string() + " --learner lsq --json --out " + model);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["rows"], 80);
  EXPECT_EQ(j["drives"][0]["training"]["error_exact"], 0.0);
  EXPECT_EQ(j["drives"][0]["cross_validated"]["error_exact"], 0.0);
  EXPECT_EQ(j["drives"][0]["gold_without_row"], 0);  // every dot has 50 frames of data before it
  const AccelModel m = AccelModel::load(model);
  EXPECT_EQ(m.options().learner, AccelLearner::LeastSquares);
  EXPECT_EQ(m.provenance()["rows"], 80);

  // Drive b was never seen: the shift is still the same function of the stream.
  const Drive b = Drive::open(tmp / "b");
  AccelMethodOptions o;
  o.model = m;
  const auto est = accelMethodEstimates(b, "accel-lsq", std::vector<int>{10, 48, 150, 299}, o, JobControl{});
  ASSERT_EQ(est.size(), 4u);
  EXPECT_FALSE(est[0].valid());  // too early for back 50
  EXPECT_FALSE(est[1].valid());  // frame 49 is the first with 50 frames of data
  const auto dots = AnnotationStore(b.annotationsDir()).readMovement();
  EXPECT_NEAR(est[2].shiftX, dots.find(150)->x - 31.5, 1e-6);
  EXPECT_THROW(accelMethodEstimates(b, "accel-tree", std::vector<int>{150}, o, JobControl{}), std::invalid_argument);

  // Without a model the drive's own gold frames get cross-validated estimates.
  AccelMethodOptions own;
  own.features.smoothWindow = 0;
  const auto cv = accelMethodEstimates(b, "accel-lsq", std::vector<int>{150, 151}, own, JobControl{});
  EXPECT_NEAR(cv[0].shiftX, dots.find(150)->x - 31.5, 1e-6);
}

TEST(CliTrainAccel, ReportsBadInputByName) {
  test::TempDir tmp;
  writeAccelDrive(tmp / "a", 0);
  const auto out = " --out " + (tmp / "m.json").string();
  auto r = test::runCommand(cli() + " train-accel " + (tmp / "a").string() + " --learner forest" + out);
  EXPECT_NE(r.exitCode, 0);
  std::filesystem::remove(tmp / "a" / "accel.csv");
  r = test::runCommand(cli() + " train-accel " + (tmp / "a").string() + " --learner tree" + out);
  EXPECT_NE(r.exitCode, 0);
  EXPECT_NE(r.err.find("accel.csv"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(tmp / "m.json"));
}


// Without a model, fusion cross-validates both learners on the drive's gold
// frames and fuses the better one; the blank frames give klt nothing, so
// every frame is flagged and takes that learner's estimate.
TEST(AccelFusion, FusesTheLearnerWithTheLowerCrossValidatedError) {
  test::TempDir tmp;
  writeAccelDrive(tmp / "a", 0);
  const Drive d = Drive::open(tmp / "a");
  AccelMethodOptions o;
  o.features.smoothWindow = 0;
  std::vector<int> frames;
  for (int f = 60; f < 300; f += 3) frames.push_back(f);
  const auto lsq = accelMethodEstimates(d, "accel-lsq", frames, o, JobControl{});
  const auto tree = accelMethodEstimates(d, "accel-tree", frames, o, JobControl{});
  const auto gold = loadGoldMovement(d, GoldMovementSource::Hand, cv::Size(64, 48));
  const double lsqError = scoreMovement(gold, lsq, 64).errorAdjacent;
  const double treeError = scoreMovement(gold, tree, 64).errorAdjacent;
  const DriveFusion f = fuseDrive(d, frames, o, JobControl{});
  const bool lsqWins = lsqError < treeError;
  EXPECT_EQ(f.learner, lsqWins ? AccelLearner::LeastSquares : AccelLearner::DecisionTree)
      << "lsq " << lsqError << " tree " << treeError;
  const auto& chosen = lsqWins ? lsq : tree;
  ASSERT_EQ(f.fusion.fused.size(), chosen.size());
  EXPECT_EQ(f.fusion.fromAccelerometer, chosen.size());
  for (std::size_t i = 0; i < chosen.size(); ++i) {
    EXPECT_EQ(f.fusion.fused[i].frame, chosen[i].frame);
    EXPECT_EQ(f.fusion.fused[i].shiftX, chosen[i].shiftX) << "frame " << chosen[i].frame;
    EXPECT_TRUE(f.fusion.fused[i].flags & kFromAccelerometer);
  }
  // The gold is an exact linear function of the stream: least squares has no error and is fused.
  EXPECT_EQ(lsqError, 0.0);
}

}  // namespace
}  // namespace digihead
