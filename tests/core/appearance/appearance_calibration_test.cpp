#include "appearance/appearance_calibration.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "appearance/appearance_training.h"
#include "drive/annotation_store.h"

namespace digihead {
namespace {

double sigmoid(double z) { return 1 / (1 + std::exp(-z)); }

TEST(LogisticFit, RecoversTheCoefficientsOfItsOwnModel) {
  // Labels drawn from P(y = 1 | x) = σ(2x − 1): the fit's slope and intercept come back.
  std::mt19937_64 rng(4);
  std::vector<std::vector<double>> x;
  std::vector<int> y;
  for (int i = 0; i < 40000; ++i) {
    const double v = static_cast<double>(rng() % 4001) / 1000.0 - 2.0;
    x.push_back({v});
    y.push_back(static_cast<double>(rng() % 1000000) / 1e6 < sigmoid(2 * v - 1) ? 1 : 0);
  }
  const std::vector<double> b = fitLogistic(x, y, std::vector<double>(x.size(), 1.0), 0);
  ASSERT_EQ(b.size(), 2u);
  EXPECT_NEAR(b[0], 2.0, 0.06);
  EXPECT_NEAR(b[1], -1.0, 0.04);
  // Weights count like repeated rows: weight 2 on every row gives the same fit.
  const std::vector<double> w2 = fitLogistic(x, y, std::vector<double>(x.size(), 2.0), 0);
  EXPECT_NEAR(w2[0], b[0], 1e-9);
  EXPECT_NEAR(w2[1], b[1], 1e-9);
  EXPECT_THROW(fitLogistic({{1.0}, {2.0}}, {1, 1}, {1, 1}), std::invalid_argument);
}

TEST(AppearanceCalibration, MapsScoresAndStacksTheGrid) {
  AppearanceCalibration identity;
  EXPECT_EQ(identity.applyClassifier(0.3f), 0.3f);
  EXPECT_EQ(identity.applyCombined(0.3f, 0.7f), 0.5f);          // version 1: the mean
  EXPECT_EQ(identity.applyCombined(0.3f, std::nanf("")), 0.3f);  // no grid value: the classifier
  AppearanceCalibration c;
  c.fitted = true;
  c.classifier = {2, 0.5};
  c.combined = {1, 3, -1};
  // σ(2·logit(0.5) + 0.5) = σ(0.5)
  EXPECT_FLOAT_EQ(c.applyClassifier(0.5f), static_cast<float>(sigmoid(0.5)));
  // logit(0.75) = ln 3; σ(ln 3 + 3·0 − 1)
  EXPECT_FLOAT_EQ(c.applyCombined(0.75f, 0.5f), static_cast<float>(sigmoid(std::log(3.0) - 1)));
  // Scores of exactly 0 or 1 are clamped, not infinite.
  EXPECT_FLOAT_EQ(c.applyClassifier(1.0f), static_cast<float>(sigmoid(2 * std::log(0.999 / 0.001) + 0.5)));
  EXPECT_FLOAT_EQ(c.applyCombined(0.5f, std::nanf("")), c.applyClassifier(0.5f));
}

TEST(AppearanceCalibration, AGridThatKnowsBetterGetsTheWeight) {
  // Out-of-fold points where the classifier's score is noise and the grid's is the truth.
  std::mt19937_64 rng(9);
  std::vector<CalibrationPoint> pts;
  for (int i = 0; i < 4000; ++i) {
    const int label = static_cast<int>(rng() % 2);
    const float noise = static_cast<float>(rng() % 1000) / 1000.0f;
    pts.push_back({noise, label ? 0.9f : 0.1f, label, 1.0});
  }
  const AppearanceCalibration c = fitCalibration(pts, 3);
  EXPECT_TRUE(c.fitted);
  EXPECT_EQ(c.samples, 4000u);
  EXPECT_GT(c.combined[1], 5 * std::abs(c.combined[0]));
  EXPECT_GT(c.applyCombined(0.1f, 0.9f), 0.95f);  // a confident classifier is overruled
  EXPECT_LT(c.applyCombined(0.9f, 0.1f), 0.05f);
  EXPECT_NEAR(c.applyClassifier(0.9f), 0.5f, 0.05f);  // alone, the noise says nothing
}

TEST(AppearanceCalibration, TrainingFitsItOutOfFoldAndTheModelUsesIt) {
  // Three painted frames: left half bright (safe), right half dark (unsafe).
  std::vector<AppearanceTrainingFrame> frames;
  for (int f = 0; f < 3; ++f) {
    cv::Mat bgr(40, 60, CV_8UC3), mask(40, 60, CV_8UC1, cv::Scalar(kUnsafe));
    std::mt19937 rng(static_cast<unsigned>(f));
    for (int y = 0; y < 40; ++y)
      for (int x = 0; x < 60; ++x) {
        const int v = x < 30 ? 150 + static_cast<int>(rng() % 40) : 40 + static_cast<int>(rng() % 40);
        bgr.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<unsigned char>(v), static_cast<unsigned char>(v), static_cast<unsigned char>(v));
      }
    mask(cv::Rect(0, 0, 30, 40)).setTo(kSafe);
    frames.push_back({bgr, mask, 0});
  }
  AppearanceOptions o;
  o.forest.trees = 6;
  o.forest.maxDepth = 6;
  o.calibrate = true;
  o.smoothRadius = 0;  // the calibrated scores themselves
  const AppearanceModel m = trainAppearance(frames, o);
  ASSERT_TRUE(m.calibration().fitted);
  EXPECT_EQ(m.calibration().folds, 3);
  EXPECT_EQ(m.calibration().samples, 3u * 96u);  // every labelled block of every frame, once, out of fold
  const cv::Mat raw = [&] {
    AppearanceOptions u = o;
    u.calibrate = false;
    return trainAppearance(frames, u).predict(frames[0].bgr, 0);
  }();
  const cv::Mat p = m.predict(frames[0].bgr, 0);
  for (int i = 0; i < static_cast<int>(p.total()); ++i)
    EXPECT_FLOAT_EQ(p.at<float>(i), m.calibration().applyClassifier(raw.at<float>(i)));
  // Without calibration nothing is fitted and the scores are the learner's.
  o.calibrate = false;
  EXPECT_FALSE(trainAppearance(frames, o).calibration().fitted);
}

}  // namespace
}  // namespace digihead
