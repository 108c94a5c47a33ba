#include "appearance/appearance_samples.h"

#include <algorithm>
#include <stdexcept>

#include "drive/annotation_store.h"

namespace digihead {

AppearanceSamples::AppearanceSamples(int featureCount, std::size_t capPerLabel, std::uint64_t seed)
    : m_featureCount(featureCount), m_cap(capPerLabel), m_rng(seed) {
  if (featureCount < 1 || capPerLabel < 1) throw std::invalid_argument("samples: bad feature count or cap");
}

void AppearanceSamples::add(const float* row, int label) {
  std::vector<float>& rows = m_rows[label ? 1 : 0];
  std::size_t& seen = m_offered[label ? 1 : 0];
  const std::size_t f = static_cast<std::size_t>(m_featureCount);
  ++seen;
  if (rows.size() / f < m_cap) {
    rows.insert(rows.end(), row, row + f);
    return;
  }
  const std::size_t j = m_rng() % seen;  // Algorithm R
  if (j < m_cap) std::copy(row, row + f, rows.begin() + static_cast<std::ptrdiff_t>(j * f));
}

void AppearanceSamples::addFrame(const cv::Mat& features, const cv::Mat& blockLabels) {
  if (features.type() != CV_32FC1 || features.cols != m_featureCount || blockLabels.type() != CV_8UC1 ||
      static_cast<int>(blockLabels.total()) != features.rows)
    throw std::invalid_argument("samples: features and block labels do not match");
  const cv::Mat labels = blockLabels.isContinuous() ? blockLabels : blockLabels.clone();
  const unsigned char* l = labels.ptr<unsigned char>();
  for (int r = 0; r < features.rows; ++r) {
    if (l[r] == kSafe) add(features.ptr<float>(r), 1);
    else if (l[r] == kUnsafe) add(features.ptr<float>(r), 0);
  }
}

cv::Mat AppearanceSamples::matrix() const {
  cv::Mat m(static_cast<int>(size()), m_featureCount, CV_32FC1);
  float* p = m.ptr<float>();
  p = std::copy(m_rows[0].begin(), m_rows[0].end(), p);
  std::copy(m_rows[1].begin(), m_rows[1].end(), p);
  return m;
}

std::vector<std::uint8_t> AppearanceSamples::labels() const {
  std::vector<std::uint8_t> l(unsafeCount(), 0);
  l.resize(size(), 1);
  return l;
}

}  // namespace digihead
