#include "appearance/appearance_prior.h"

#include <stdexcept>

#include <opencv2/core.hpp>

#include "appearance/block_labels.h"
#include "pgrid/probability_grid.h"

namespace digihead {

namespace {

// Σ safe + 0.5·unannotated per block of one mask.
cv::Mat maskNumerator(const cv::Mat& mask, int block, const cv::Mat& area) {
  const BlockLabelCounts c = BlockLabelCounts::of(mask, block);
  cv::Mat s, u;
  c.safe.convertTo(s, CV_64F);
  c.unsafe.convertTo(u, CV_64F);
  return s + 0.5 * (area - s - u);
}

}  // namespace

AppearancePrior::AppearancePrior(cv::Size frame, int block, MovementClassifier::Options classes, double shrinkFrames)
    : m_frame(frame), m_block(block), m_classifier(classes), m_k(shrinkFrames) {
  if (block < 1 || frame.width < 1 || frame.height < 1 || shrinkFrames < 0) throw std::invalid_argument("bad prior layout");
  const CellLayout layout{frame, block};
  m_area.create(layout.rows(), layout.cols(), CV_64F);
  for (int by = 0; by < layout.rows(); ++by)
    for (int bx = 0; bx < layout.cols(); ++bx) m_area.at<double>(by, bx) = layout.rect(bx, by).area();
  // One buffer per class (assigning copies of one Mat would share its data).
  for (int i = 0; i < m_classifier.classCount(); ++i) m_num.emplace_back(m_area.size(), CV_64F, cv::Scalar(0));
  m_frames.assign(m_num.size(), 0);
  m_pooledNum = cv::Mat(m_area.size(), CV_64F, cv::Scalar(0));
}

void AppearancePrior::add(MovementClass c, const cv::Mat& mask) {
  if (m_area.empty()) throw std::invalid_argument("prior has no layout");
  if (mask.size() != m_frame) throw std::invalid_argument("prior: mask size differs from the frame size");
  const int i = m_classifier.index(c);
  if (i < 0 || i >= m_classifier.classCount()) throw std::invalid_argument("prior: unknown class");
  const cv::Mat n = maskNumerator(mask, m_block, m_area);
  m_num[static_cast<std::size_t>(i)] += n;
  m_frames[static_cast<std::size_t>(i)] += 1;
  m_pooledNum += n;
  m_pooledFrames += 1;
}

cv::Mat AppearancePrior::compute(int i, const cv::Mat* without) const {
  if (m_area.empty()) return {};
  if (i < 0 || i >= m_classifier.classCount()) throw std::invalid_argument("prior: unknown class");
  cv::Mat num = m_num[static_cast<std::size_t>(i)].clone(), pooled = m_pooledNum.clone();
  double n = m_frames[static_cast<std::size_t>(i)], np = m_pooledFrames;
  if (without) {
    const cv::Mat w = maskNumerator(*without, m_block, m_area);
    num -= w;
    pooled -= w;
    n -= 1;
    np -= 1;
    if (n < 0 || np < 0) throw std::invalid_argument("prior: taking out a mask that was never added");
  }
  cv::Mat out(m_area.size(), CV_32FC1);
  for (int y = 0; y < out.rows; ++y)
    for (int x = 0; x < out.cols; ++x) {
      const double a = m_area.at<double>(y, x);
      double top = num.at<double>(y, x), den = a * n;
      if (np > 0) {
        top += m_k * pooled.at<double>(y, x) / np;
        den += m_k * a;
      }
      out.at<float>(y, x) = den > 0 ? static_cast<float>(top / den) : 0.5f;
    }
  return out;
}

cv::Mat AppearancePrior::values(MovementClass c) const { return compute(m_classifier.index(c), nullptr); }

cv::Mat AppearancePrior::valuesWithout(MovementClass c, const cv::Mat& mask) const {
  return compute(m_classifier.index(c), &mask);
}

}  // namespace digihead
