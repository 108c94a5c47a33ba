#include <cmath>
#include <cstring>
#include <random>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "appearance/appearance_annotation.h"
#include "appearance/appearance_training.h"
#include "appearance/binary_io.h"
#include "appearance/block_features.h"
#include "drive/annotation_store.h"

namespace digihead {
namespace {

// Speed work on the prediction path must not move a single bit: these
// references compute the same numbers the slow, obvious way — window sums by
// plain pixel loops (exact integers, then the documented double arithmetic),
// the forest by walking its serialised nodes — and the model must match
// them bit for bit.

cv::Mat referenceFeatures(const cv::Mat& bgr, int b, const cv::Mat& prior) {
  const BlockFeatures::Channels ch = BlockFeatures::channels(bgr);
  const CellLayout layout{bgr.size(), b};
  cv::Mat out(layout.count(), BlockFeatures::kCount, CV_32FC1);
  const float invW = 1.0f / static_cast<float>(bgr.cols), invH = 1.0f / static_cast<float>(bgr.rows);
  for (int by = 0; by < layout.rows(); ++by)
    for (int bx = 0; bx < layout.cols(); ++bx) {
      float* f = out.ptr<float>(by * layout.cols() + bx);
      const int rhos[3] = {0, 2, 6};
      for (int s = 0; s < 3; ++s) {
        const cv::Rect r = BlockFeatures::window(layout, bx, by, rhos[s]);
        std::int64_t sum[6] = {0, 0, 0, 0, 0, 0};
        for (int y = r.y; y < r.y + r.height; ++y)
          for (int x = r.x; x < r.x + r.width; ++x) {
            const cv::Vec3b lab = ch.lab.at<cv::Vec3b>(y, x);
            const int g = ch.grey.at<unsigned char>(y, x);
            sum[0] += lab[0];
            sum[1] += lab[1];
            sum[2] += lab[2];
            sum[3] += g;
            sum[4] += g * g;
            sum[5] += ch.gradient.at<unsigned char>(y, x);
          }
        const double n = r.area();
        for (int c = 0; c < 3; ++c) f[3 * s + c] = static_cast<float>(static_cast<double>(sum[c]) / n);
        f[11 + s] = static_cast<float>(static_cast<double>(sum[5]) / n);
        if (s < 2) {
          const double mean = static_cast<double>(sum[3]) / n;
          f[9 + s] = static_cast<float>(std::sqrt(std::max(0.0, static_cast<double>(sum[4]) / n - mean * mean)));
        }
      }
      const cv::Rect r = layout.rect(bx, by);
      f[14] = (static_cast<float>(r.x) + 0.5f * static_cast<float>(r.width - 1)) * invW;
      f[15] = (static_cast<float>(r.y) + 0.5f * static_cast<float>(r.height - 1)) * invH;
      const float p = prior.empty() ? 0.5f : prior.at<float>(by, bx);
      f[16] = std::isfinite(p) ? p : 0.5f;
    }
  return out;
}

struct ReferenceForest {
  std::vector<std::int32_t> roots, feature, left;
  std::vector<float> threshold, value;

  explicit ReferenceForest(const RandomForest& forest) {
    std::string bytes;
    forest.serialise(bytes);
    std::size_t pos = 0;
    binary_io::get<std::int32_t>(bytes, pos);  // feature count
    const std::int32_t trees = binary_io::get<std::int32_t>(bytes, pos), nodes = binary_io::get<std::int32_t>(bytes, pos);
    for (std::int32_t t = 0; t < trees; ++t) roots.push_back(binary_io::get<std::int32_t>(bytes, pos));
    for (std::int32_t i = 0; i < nodes; ++i) {
      feature.push_back(binary_io::get<std::int32_t>(bytes, pos));
      threshold.push_back(binary_io::get<float>(bytes, pos));
      left.push_back(binary_io::get<std::int32_t>(bytes, pos));
      value.push_back(binary_io::get<float>(bytes, pos));
    }
  }
  float predict(const float* row) const {
    float sum = 0;
    for (std::int32_t n : roots) {
      while (feature[static_cast<std::size_t>(n)] >= 0) {
        const std::size_t i = static_cast<std::size_t>(n);
        n = left[i] + (row[feature[i]] > threshold[i] ? 1 : 0);
      }
      sum += value[static_cast<std::size_t>(n)];
    }
    return sum / static_cast<float>(roots.size());
  }
};

cv::Mat noisyScene(cv::Size size, unsigned seed) {
  std::mt19937 rng(seed);
  cv::Mat m(size, CV_8UC3);
  for (int y = 0; y < m.rows; ++y)
    for (int x = 0; x < m.cols; ++x) {
      const int road = (x + y / 2) % 97 < 50;
      const int v = road ? 80 + static_cast<int>(rng() % 40) : 30 + static_cast<int>(rng() % 200);
      m.at<cv::Vec3b>(y, x) = road ? cv::Vec3b(static_cast<unsigned char>(v), static_cast<unsigned char>(v), static_cast<unsigned char>(v + 5))
                                   : cv::Vec3b(static_cast<unsigned char>(v / 3), static_cast<unsigned char>(v), static_cast<unsigned char>(rng() % 256));
    }
  return m;
}

TEST(AppearancePrediction, IsBitIdenticalToTheReferenceComputation) {
  const cv::Size size(322, 243);  // partial blocks on the right and at the bottom
  // Labels that disagree with the texture in places, so the trees grow deep.
  std::vector<AppearanceTrainingFrame> frames;
  for (unsigned s = 0; s < 2; ++s) {
    AppearanceTrainingFrame f;
    f.bgr = noisyScene(size, 11 + s);
    f.mask = cv::Mat(size, CV_8UC1, cv::Scalar(kUnsafe));
    std::mt19937 rng(40 + s);
    for (int y = 0; y < size.height; y += 5)
      for (int x = 0; x < size.width; x += 5)
        if (((x + y / 2) % 97 < 50) != (rng() % 9 == 0)) f.mask(cv::Rect(x, y, 5, 5) & cv::Rect({}, size)).setTo(kSafe);
    f.mask(cv::Rect(0, 0, 40, 40)).setTo(kUnannotated);
    f.cls = static_cast<MovementClass>(s);
    frames.push_back(f);
  }
  AppearanceOptions o;  // 24 trees, depth 12, the prior; the classic features, the raw vote share
  o.features = FeatureSet::classic();
  o.smoothRadius = 0;
  o.calibrate = false;
  const AppearanceModel model = trainAppearance(frames, o);
  ASSERT_TRUE(model.hasPrior());
  const ReferenceForest forest(model.forest());
  EXPECT_GT(forest.value.size(), 24u * 100u);  // real trees, not stumps

  const cv::Mat frame = noisyScene(size, 99);
  for (MovementClass c : {0, 1, -4}) {
    const cv::Mat features = BlockFeatures::compute(frame, o.block, model.prior(c));
    const cv::Mat reference = referenceFeatures(frame, o.block, model.prior(c));
    ASSERT_EQ(features.size(), reference.size());
    EXPECT_EQ(std::memcmp(features.ptr<float>(), reference.ptr<float>(), features.total() * sizeof(float)), 0) << "class " << c;

    const cv::Mat p = model.predict(frame, c);
    const CellLayout layout{size, o.block};
    ASSERT_EQ(p.rows, layout.rows());
    ASSERT_EQ(p.cols, layout.cols());
    int differing = 0;
    for (int i = 0; i < reference.rows; ++i) {
      const float want = forest.predict(reference.ptr<float>(i));
      differing += std::memcmp(&want, &p.ptr<float>()[i], sizeof(float)) != 0;
    }
    EXPECT_EQ(differing, 0) << "class " << c;

    // Odd inputs walk the same way: NaN and huge features, a batch not a multiple of the walk's.
    cv::Mat odd = reference.rowRange(0, 77).clone();
    for (int i = 0; i < odd.rows; ++i) odd.at<float>(i, (i * 7) % BlockFeatures::kCount) = i % 2 ? std::nanf("") : 1e30f;
    std::vector<float> rows(static_cast<std::size_t>(odd.rows));
    model.forest().predictRows(odd.ptr<float>(), rows.size(), BlockFeatures::kCount, rows.data());
    for (int i = 0; i < odd.rows; ++i) {
      const float want = forest.predict(odd.ptr<float>(i)), one = model.forest().predict(odd.ptr<float>(i));
      EXPECT_EQ(std::memcmp(&want, &rows[static_cast<std::size_t>(i)], sizeof(float)), 0) << i;
      EXPECT_EQ(std::memcmp(&want, &one, sizeof(float)), 0) << i;
    }

    // The mask and the confidence image follow from the same confidences.
    const AppearanceFrameAnnotation a = annotateFrame(model, frame, c, ThresholdRule(0.8));
    EXPECT_EQ(cv::countNonZero(a.mask != expandBlocks(classifyConfidence(p, ThresholdRule(0.8)), layout)), 0);
    cv::Mat conf8;
    p.convertTo(conf8, CV_8U, 255.0);
    EXPECT_EQ(cv::countNonZero(a.confidenceImage != expandBlocks(conf8, layout)), 0);
  }
}

}  // namespace
}  // namespace digihead
