#include "accel/accel_model.h"
#include "accel/decision_tree_model.h"
#include "accel/least_squares_model.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "common/error.h"
#include "test_support.h"

namespace digihead {
namespace {

TEST(LeastSquaresModel, RecoversALinearModelWithBiasDespiteDuplicateColumns) {
  std::mt19937 rng(2);
  std::normal_distribution<double> n(0, 3);
  Eigen::MatrixXd x(200, 4);
  Eigen::VectorXd y(200);
  for (int r = 0; r < 200; ++r) {
    x(r, 0) = n(rng);
    x(r, 1) = n(rng) * 100;
    x(r, 2) = x(r, 0) / 5;  // like "(back 45, length 45) /5": collinear on purpose
    x(r, 3) = 7;            // constant column
    y(r) = 2 * x(r, 0) - 0.03 * x(r, 1) + 4;
  }
  const auto m = LeastSquaresModel::fit(x, y, {});
  const Eigen::VectorXd p = m.predict(x);
  EXPECT_LT((p - y).cwiseAbs().maxCoeff(), 1e-9);
  const std::vector<double> row = {1, 100, 0.2, 7};
  EXPECT_NEAR(m.predict(row), 2 - 3 + 4, 1e-9);
  // A strong ridge pulls every prediction towards the target mean.
  const auto r = LeastSquaresModel::fit(x, y, {1e6});
  EXPECT_NEAR(r.predict(row), y.mean(), 0.01);
  EXPECT_THROW(LeastSquaresModel::fit(Eigen::MatrixXd(0, 3), Eigen::VectorXd(0), {}), std::invalid_argument);
  EXPECT_THROW(LeastSquaresModel::fit(x, y, {-1}), std::invalid_argument);
  // JSON round trip gives the same predictions.
  const auto back = LeastSquaresModel::fromJson(m.toJson(), 4);
  EXPECT_EQ(back.predict(row), m.predict(row));
  EXPECT_THROW(LeastSquaresModel::fromJson(m.toJson(), 5), std::invalid_argument);
}

TEST(DecisionTreeModel, LearnsSeparableClassesAndSurvivesSerialisation) {
  Eigen::MatrixXd x(90, 2);
  std::vector<MovementClass> c;
  for (int r = 0; r < 90; ++r) {
    x(r, 0) = r;
    x(r, 1) = (r * 37) % 11;  // noise feature
    c.push_back(r < 30 ? -2 : r < 60 ? 0 : 3);
  }
  const auto t = DecisionTreeModel::fit(x, c, {});
  const auto back = DecisionTreeModel::deserialise(t.serialise());
  for (int r = 0; r < 90; ++r) {
    const std::vector<double> row = {x(r, 0), x(r, 1)};
    ASSERT_EQ(t.predict(row), c[static_cast<std::size_t>(r)]) << r;
    ASSERT_EQ(back.predict(row), c[static_cast<std::size_t>(r)]) << r;
  }
  EXPECT_THROW(DecisionTreeModel::deserialise("%YAML:1.0\n---\nnothing: 1\n"), std::invalid_argument);
}

// Rows of a 640-px drive whose shift is an exact linear function of one
// feature, plus a column of pure noise.
AccelSampleSet linearSet(int rows, bool randomLabels) {
  std::mt19937 rng(4);
  std::normal_distribution<double> n(0, 1);
  std::uniform_real_distribution<double> u(-80, 80);
  AccelSampleSet s;
  s.drive = "linear";
  s.frameWidth = 640;
  s.features.resize(rows, 2);
  s.shiftPx.resize(rows);
  for (int r = 0; r < rows; ++r) {
    s.frames.push_back(100 + 10 * r);
    s.features(r, 0) = n(rng) * 5;
    s.features(r, 1) = n(rng);
    s.shiftPx(r) = randomLabels ? u(rng) : 12 * s.features(r, 0) + 1;
  }
  return s;
}

double adjacentError(const AccelSampleSet& s, const std::vector<MovementEstimate>& e) {
  const MovementClassifier c;
  int miss = 0;
  for (std::size_t i = 0; i < e.size(); ++i)
    miss += !MovementClassifier::adjacent(c.classify(e[i].shiftX, 640), c.classify(s.shiftPx(static_cast<Eigen::Index>(i)), 640));
  return static_cast<double>(miss) / static_cast<double>(e.size());
}

TEST(AccelCrossValidation, LeastSquaresIsExactOnALinearRelation) {
  AccelTrainingOptions t;
  t.learner = AccelLearner::LeastSquares;
  const AccelSampleSet s = linearSet(120, false);
  const AccelValidation v = validateAccel(s, t);
  ASSERT_EQ(v.crossValidated.size(), 120u);
  for (std::size_t i = 0; i < 120; ++i) {
    EXPECT_NEAR(v.training[i].shiftX, s.shiftPx(static_cast<Eigen::Index>(i)), 1e-8);
    EXPECT_NEAR(v.crossValidated[i].shiftX, s.shiftPx(static_cast<Eigen::Index>(i)), 1e-8);
    EXPECT_EQ(v.crossValidated[i].frame, s.frames[i]);
  }
}

// The reason the thesis's training-set figure is not enough: a tree memorises
// random labels (training error ≈ 0) but cannot predict them (CV error high).
TEST(AccelCrossValidation, CrossValidatedErrorExposesMemorisation) {
  AccelTrainingOptions t;
  t.learner = AccelLearner::DecisionTree;
  t.tree.maxDepth = 30;
  t.tree.minSampleCount = 1;
  const AccelSampleSet s = linearSet(200, true);
  const AccelValidation v = validateAccel(s, t);
  EXPECT_LT(adjacentError(s, v.training), 0.05);
  EXPECT_GT(adjacentError(s, v.crossValidated), 0.5);
  EXPECT_EQ(adjacentError(s, v.crossValidated), adjacentError(s, validateAccel(s, t).crossValidated));  // fixed seed
}

TEST(AccelModel, TreeEstimatesAreBandCentresAndScaleWithWidth) {
  AccelTrainingOptions t;
  t.learner = AccelLearner::DecisionTree;
  const AccelSampleSet s = linearSet(300, false);
  const AccelModel m = AccelModel::train({s}, t);
  const MovementClassifier c;
  const std::vector<double> row = {2.0, 0.0};  // shift 25 px → Right2 (20–30 px)
  const MovementEstimate e = m.estimate(7, row, 640);
  EXPECT_EQ(e.frame, 7);
  EXPECT_EQ(c.classify(e.shiftX, 640), 2);
  EXPECT_EQ(e.shiftX, 25);
  EXPECT_EQ(m.estimate(7, row, 1280).shiftX, 50);
  EXPECT_TRUE(std::isnan(e.shiftY));
  EXPECT_EQ(e.confidence, AccelModel::kAccelConfidence);
}

TEST(AccelModel, LeastSquaresLearnsInReferencePixels) {
  AccelTrainingOptions t;
  t.learner = AccelLearner::LeastSquares;
  AccelSampleSet s = linearSet(100, false);
  s.frameWidth = 1280;  // the same drive seen at double resolution: shifts double
  s.shiftPx *= 2;
  const AccelModel m = AccelModel::train({s}, t);
  const std::vector<double> row = {2.0, 0.0};
  EXPECT_NEAR(m.estimate(0, row, 640).shiftX, 25, 1e-9);
  EXPECT_NEAR(m.estimate(0, row, 1280).shiftX, 50, 1e-9);
}

// A drive-level model file: two-feature sets above cannot be saved (the file
// pins the feature list), so use the real 74 features.
TEST(AccelModel, SavesAndLoadsAVersionedFile) {
  const AccelSampleSet s = test::randomAccelSamples(80, 9, 5);
  test::TempDir dir;
  for (AccelLearner l : {AccelLearner::LeastSquares, AccelLearner::DecisionTree}) {
    AccelTrainingOptions t;
    t.learner = l;
    t.features.smoothWindow = 10;
    const AccelModel m = AccelModel::train({s}, t);
    m.save(dir / "model.json");
    const AccelModel back = AccelModel::load(dir / "model.json");
    EXPECT_EQ(back.options().learner, l);
    EXPECT_EQ(back.options().features.smoothWindow, 10);
    const auto a = m.estimate(s), b = back.estimate(s);
    for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i].shiftX, b[i].shiftX) << i;
  }
  const std::string good = test::readText(dir / "model.json");
  const auto broken = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    const auto at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    t.replace(at, from.size(), to);
    test::writeText(dir / "bad.json", t);
    try {
      (void)AccelModel::load(dir / "bad.json");
      ADD_FAILURE() << "loaded a broken model (" << to << ")";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos) << e.what();
    }
  };
  broken("\"version\": 1", "\"version\": 2");
  broken("\"back 45, length 45\"", "\"back 46, length 46\"");
  broken("\"digihead-accel-model\"", "\"something-else\"");
  broken("\"learner\": \"tree\"", "\"learner\": \"forest\"");
}

}  // namespace
}  // namespace digihead
