#include "appearance/boosted_trees.h"

#include <random>

#include <gtest/gtest.h>

#include "common/progress.h"

namespace digihead {
namespace {

// Two features; safe iff x0 + x1 > 1 (x in [0, 1]).
struct Data {
  cv::Mat x;
  std::vector<std::uint8_t> y;
};
Data diagonal(int n, unsigned seed) {
  Data d{cv::Mat(n, 2, CV_32FC1), std::vector<std::uint8_t>(static_cast<std::size_t>(n))};
  std::mt19937 rng(seed);
  for (int i = 0; i < n; ++i) {
    const float a = static_cast<float>(rng() % 1000) / 1000.0f, b = static_cast<float>(rng() % 1000) / 1000.0f;
    d.x.at<float>(i, 0) = a;
    d.x.at<float>(i, 1) = b;
    d.y[static_cast<std::size_t>(i)] = a + b > 1.0f ? 1 : 0;
  }
  return d;
}

BoostedTrees::Options small() {
  BoostedTrees::Options o;
  o.rounds = 40;
  o.maxDepth = 4;
  o.threads = 1;
  return o;
}

TEST(BoostedTrees, LearnsASeparableRuleAndPredictsInPlace) {
  const Data train = diagonal(2000, 1), test = diagonal(500, 2);
  const BoostedTrees t = BoostedTrees::train(train.x, train.y, small());
  EXPECT_EQ(t.featureCount(), 2);
  EXPECT_EQ(t.rounds(), 40);
  std::vector<float> p(500);
  t.predictRows(test.x.ptr<float>(), 500, 2, p.data());
  int correct = 0;
  for (int i = 0; i < 500; ++i) {
    ASSERT_GE(p[static_cast<std::size_t>(i)], 0.0f);
    ASSERT_LE(p[static_cast<std::size_t>(i)], 1.0f);
    correct += (p[static_cast<std::size_t>(i)] >= 0.5f) == (test.y[static_cast<std::size_t>(i)] == 1);
  }
  EXPECT_GE(correct, 480);  // a diagonal from axis-aligned depth-4 trees: a few near the boundary miss
  // Far from the boundary it is sure.
  const float sure[4] = {0.05f, 0.05f, 0.95f, 0.95f};
  float q[2];
  t.predictRows(sure, 2, 2, q);
  EXPECT_LT(q[0], 0.1f);
  EXPECT_GT(q[1], 0.9f);
  // A stride wider than the row reads the same rows.
  cv::Mat wide(500, 3, CV_32FC1, cv::Scalar(-7));
  test.x.copyTo(wide.colRange(0, 2));
  std::vector<float> pw(500);
  t.predictRows(wide.ptr<float>(), 500, 3, pw.data());
  EXPECT_EQ(pw, p);
}

TEST(BoostedTrees, IsDeterministicAndSurvivesSerialisation) {
  const Data train = diagonal(1000, 3), test = diagonal(200, 4);
  const BoostedTrees a = BoostedTrees::train(train.x, train.y, small());
  const BoostedTrees b = BoostedTrees::train(train.x, train.y, small());
  EXPECT_TRUE(a == b);
  std::string bytes = "prefix";
  a.serialise(bytes);
  bytes += "tail";
  std::size_t pos = 6;
  const BoostedTrees c = BoostedTrees::deserialise(bytes, pos);
  EXPECT_EQ(bytes.substr(pos), "tail");
  std::vector<float> pa(200), pc(200);
  a.predictRows(test.x.ptr<float>(), 200, 2, pa.data());
  c.predictRows(test.x.ptr<float>(), 200, 2, pc.data());
  EXPECT_EQ(pa, pc);
  // Truncated: a clear error, not a crash.
  std::string cut = bytes.substr(0, bytes.size() - 40);
  pos = 6;
  EXPECT_THROW(BoostedTrees::deserialise(cut, pos), std::runtime_error);
}

TEST(BoostedTrees, RejectsBadInputAndStops) {
  const Data d = diagonal(100, 5);
  std::vector<std::uint8_t> one(100, 1);
  EXPECT_THROW(BoostedTrees::train(d.x, one, small()), std::invalid_argument);
  EXPECT_THROW(BoostedTrees::train(d.x, std::vector<std::uint8_t>(99, 0), small()), std::invalid_argument);
  std::stop_source stop;
  stop.request_stop();
  EXPECT_THROW(BoostedTrees::train(d.x, d.y, small(), JobControl{{}, stop.get_token()}), JobCancelled);
}

}  // namespace
}  // namespace digihead
