#include "appearance/appearance_model.h"

#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "appearance/appearance_annotation.h"
#include "appearance/appearance_training.h"
#include "appearance/block_features.h"
#include "common/error.h"
#include "drive/annotation_store.h"
#include "test_support.h"

namespace digihead {
namespace {

// Asphalt-like: grey, fine low-contrast noise. Grass-like: green, coarse
// high-contrast noise. Both drawn pixel by pixel from a seeded generator.
void paintAsphalt(cv::Mat& img, const cv::Rect& r, std::mt19937& rng) {
  for (int y = r.y; y < r.y + r.height; ++y)
    for (int x = r.x; x < r.x + r.width; ++x) {
      const int v = 95 + static_cast<int>(rng() % 17) - 8;
      img.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<unsigned char>(v + 4), static_cast<unsigned char>(v), static_cast<unsigned char>(v));
    }
}
void paintGrass(cv::Mat& img, const cv::Rect& r, std::mt19937& rng) {
  for (int y = r.y; y < r.y + r.height; y += 2)
    for (int x = r.x; x < r.x + r.width; x += 2) {
      const int g = 70 + static_cast<int>(rng() % 100);
      const cv::Vec3b c(static_cast<unsigned char>(g / 4), static_cast<unsigned char>(g), static_cast<unsigned char>(g / 2));
      for (int dy = 0; dy < 2 && y + dy < r.y + r.height; ++dy)
        for (int dx = 0; dx < 2 && x + dx < r.x + r.width; ++dx) img.at<cv::Vec3b>(y + dy, x + dx) = c;
    }
}

// 160×120: asphalt on the left half, grass on the right; the painted mask
// marks only the left part of each (x < 40 safe, 80 ≤ x < 120 unsafe).
struct TwoTextures {
  cv::Mat bgr, mask;
  explicit TwoTextures(unsigned seed) : bgr(120, 160, CV_8UC3), mask(120, 160, CV_8UC1, cv::Scalar(kUnannotated)) {
    std::mt19937 rng(seed);
    paintAsphalt(bgr, {0, 0, 80, 120}, rng);
    paintGrass(bgr, {80, 0, 80, 120}, rng);
    mask(cv::Rect(0, 0, 40, 120)).setTo(kSafe);
    mask(cv::Rect(80, 0, 40, 120)).setTo(kUnsafe);
  }
};

AppearanceOptions smallOptions() {
  AppearanceOptions o;
  o.block = 5;
  o.usePrior = false;
  o.forest.trees = 8;
  o.forest.maxDepth = 8;
  return o;
}

TEST(AppearanceModel, TwoTexturesPaintedOnOneSideAreClassifiedOnTheOther) {
  const TwoTextures train(1);
  AppearanceTrainingStats stats;
  const AppearanceModel model = trainAppearance({{train.bgr, train.mask, 0}}, smallOptions(), {}, &stats);
  EXPECT_EQ(stats.safeOffered, 8u * 24u);    // 40×120 px of 5×5 blocks
  EXPECT_EQ(stats.unsafeOffered, 8u * 24u);
  // A fresh image of the same textures: score the unpainted halves,
  // away from the texture boundary (x = 80) and the windows that straddle it.
  const TwoTextures fresh(2);
  const AppearanceFrameAnnotation a = annotateFrame(model, fresh.bgr, 0, ThresholdRule(0.5));
  int right = 0, total = 0;
  for (int y = 0; y < 120; ++y) {
    for (int x = 40; x < 60; ++x, ++total) right += a.mask.at<unsigned char>(y, x) == kSafe;     // asphalt, unpainted
    for (int x = 125; x < 160; ++x, ++total) right += a.mask.at<unsigned char>(y, x) == kUnsafe;  // grass, unpainted
  }
  EXPECT_GE(right, total * 98 / 100) << right << " of " << total;
}

TEST(AppearanceModel, UnannotatedPixelsNeverBecomeLabels) {
  // The unpainted part holds a third texture (bright red); if it were
  // sampled as either label the counts below would be larger.
  TwoTextures t(3);
  t.bgr(cv::Rect(40, 0, 40, 120)).setTo(cv::Scalar(0, 0, 255));
  t.mask(cv::Rect(0, 0, 3, 120)).setTo(kUnannotated);  // a strip under half of each block in column 0 … 
  AppearanceTrainingStats stats;
  trainAppearance({{t.bgr, t.mask, 0}}, smallOptions(), {}, &stats);
  EXPECT_EQ(stats.safeOffered, 7u * 24u);  // … so column 0's blocks (2 of 5 px painted) are not labelled
  EXPECT_EQ(stats.unsafeOffered, 8u * 24u);
  EXPECT_EQ(stats.safeKept + stats.unsafeKept, 15u * 24u);

  // A mask with nothing painted cannot train.
  EXPECT_THROW(trainAppearance({{t.bgr, cv::Mat(120, 160, CV_8UC1, cv::Scalar(0)), 0}}, smallOptions()), std::invalid_argument);
}

TEST(AppearanceModel, SamplesAreCappedAndBalancedPerLabel) {
  AppearanceSamples s(2, 3, 7);
  const float rows[10][2] = {{0, 0}, {1, 1}, {2, 2}, {3, 3}, {4, 4}, {5, 5}, {6, 6}, {7, 7}, {8, 8}, {9, 9}};
  for (const auto& r : rows) s.add(r, 1);
  s.add(rows[0], 0);
  EXPECT_EQ(s.safeCount(), 3u);
  EXPECT_EQ(s.unsafeCount(), 1u);
  EXPECT_EQ(s.offered(1), 10u);
  const std::vector<std::uint8_t> l = s.labels();
  EXPECT_EQ(l, (std::vector<std::uint8_t>{0, 1, 1, 1}));
}

TEST(AppearanceModel, TrainingIsDeterministicAndCancellable) {
  const TwoTextures t(4);
  const AppearanceModel a = trainAppearance({{t.bgr, t.mask, 0}}, smallOptions());
  const AppearanceModel b = trainAppearance({{t.bgr, t.mask, 0}}, smallOptions());
  EXPECT_TRUE(a == b);
  std::stop_source stop;
  stop.request_stop();
  JobControl job;
  job.stop = stop.get_token();
  EXPECT_THROW(trainAppearance({{t.bgr, t.mask, 0}}, smallOptions(), job), JobCancelled);
}

TEST(AppearanceModel, SaveLoadRoundTripGivesIdenticalPredictions) {
  test::TempDir dir;
  const TwoTextures t(5);
  AppearanceOptions o = smallOptions();
  o.usePrior = true;  // the class priors travel in the file too
  const AppearanceModel model = trainAppearance({{t.bgr, t.mask, 0}, {t.bgr, t.mask, 2}}, o);
  ASSERT_TRUE(model.hasPrior());
  model.save(dir / "m.dhapp");
  const AppearanceModel back = AppearanceModel::load(dir / "m.dhapp");
  EXPECT_TRUE(back == model);
  for (MovementClass c : {0, 2, -3}) {
    const cv::Mat p = model.predict(t.bgr, c), q = back.predict(t.bgr, c);
    ASSERT_EQ(p.size(), q.size());
    EXPECT_EQ(std::memcmp(p.ptr<float>(), q.ptr<float>(), p.total() * sizeof(float)), 0);
  }
  // The prior of an unannotated-only layout is the thesis's 0.5 weight; a
  // painted class's prior is its mask's block values.
  EXPECT_FLOAT_EQ(model.prior(0).at<float>(0, 0), 1.0f);
  EXPECT_FLOAT_EQ(model.prior(0).at<float>(0, 20), 0.0f);
  EXPECT_FLOAT_EQ(model.prior(0).at<float>(0, 10), 0.5f);
  // Another frame size is refused when priors are present.
  EXPECT_THROW(model.predict(cv::Mat(60, 80, CV_8UC3, cv::Scalar(0)), 0), std::invalid_argument);
}

TEST(AppearanceModel, OtherFeatureSetsAndTheBoostedLearnerRoundTrip) {
  test::TempDir dir;
  const TwoTextures t(7);
  AppearanceOptions o = smallOptions();
  o.features = FeatureSet::parse("plain+orientation");
  o.learner = AppearanceLearner::Boosted;
  o.boosted.rounds = 20;
  o.boosted.threads = 1;
  const AppearanceModel model = trainAppearance({{t.bgr, t.mask, 0}}, o);
  EXPECT_EQ(model.learner(), AppearanceLearner::Boosted);
  EXPECT_TRUE(model.forest().empty());
  EXPECT_EQ(model.boosted().featureCount(), o.features.size());
  model.save(dir / "b.dhapp");
  const AppearanceModel back = AppearanceModel::load(dir / "b.dhapp");
  EXPECT_TRUE(back == model);
  EXPECT_EQ(back.features(), o.features);
  const cv::Mat p = model.predict(t.bgr, 0), q = back.predict(t.bgr, 0);
  EXPECT_EQ(std::memcmp(p.ptr<float>(), q.ptr<float>(), p.total() * sizeof(float)), 0);
  // It tells the two textures apart like the forest does.
  EXPECT_GT(p.at<float>(0, 0), 0.9f);
  EXPECT_LT(p.at<float>(0, 20), 0.1f);
}

TEST(AppearanceModel, VersionOneFilesStillLoadAsTheClassicForest) {
  test::TempDir dir;
  const TwoTextures t(8);
  AppearanceOptions o = smallOptions();  // what version 1 could hold
  o.features = FeatureSet::classic();
  o.smoothRadius = 0;
  o.calibrate = false;
  const AppearanceModel model = trainAppearance({{t.bgr, t.mask, 0}}, o);
  model.save(dir / "v2");
  // Version 1 had no feature names, learner tag, smoothing or calibration: cut them out.
  std::string bytes = test::readText(dir / "v2");
  const std::size_t body = std::strlen("digihead-appearance 2\n") + 8;  // block, feature count
  std::size_t names = 0;
  for (const std::string& n : FeatureSet::classic().names()) names += 4 + n.size();
  std::string v1 = bytes;
  v1.erase(body, names + 8 + 4 + 5 * 8 + 8);  // and the learner tag, smoothing radius and calibration
  v1.replace(0, std::strlen("digihead-appearance 2"), "digihead-appearance 1");
  test::writeText(dir / "v1", v1);
  const AppearanceModel back = AppearanceModel::load(dir / "v1");
  EXPECT_TRUE(back == model);
  EXPECT_EQ(back.features(), FeatureSet::classic());
}

TEST(AppearanceModel, BadModelFilesAreInputErrorsNamingTheFile) {
  test::TempDir dir;
  const TwoTextures t(6);
  const AppearanceModel model = trainAppearance({{t.bgr, t.mask, 0}}, smallOptions());
  model.save(dir / "good");
  const std::string bytes = test::readText(dir / "good");
  const auto expectInputError = [&](const std::string& name, const std::string& content, const std::string& needle) {
    test::writeText(dir / name, content);
    try {
      AppearanceModel::load(dir / name);
      ADD_FAILURE() << name << " loaded";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), (dir / name).string());
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expectInputError("empty", "", "not an appearance model");
  expectInputError("grid", "digihead-pgrids 1\n", "not an appearance model");
  std::string v3 = bytes;
  v3.replace(0, std::strlen("digihead-appearance 2"), "digihead-appearance 3");
  expectInputError("v3", v3, "version 3");
  std::string unknownColumn = bytes;
  unknownColumn.replace(unknownColumn.find("grey_std0"), 9, "grey_stdX");
  expectInputError("column", unknownColumn, "unknown feature column 'grey_stdX'");
  expectInputError("half", bytes.substr(0, bytes.size() / 2), "truncated");
  expectInputError("noend", bytes.substr(0, bytes.size() - 2), "truncated");
  expectInputError("extra", bytes.substr(0, bytes.size() - 4) + "junkjunk", "unexpected bytes");
  // A node whose child points backwards (a cycle) is refused, not followed.
  std::string bad = bytes;
  const std::size_t roots = bytes.size() - 4 - model.forest().nodeCount() * 16 - 4 * model.forest().treeCount();
  std::int32_t back = 0;
  std::memcpy(bad.data() + roots + 4 * model.forest().treeCount() + 8, &back, 4);  // node 0's left := 0
  expectInputError("cycle", bad, "bad child");
  EXPECT_THROW(AppearanceModel::load(dir / "missing"), InputError);
}

}  // namespace
}  // namespace digihead
