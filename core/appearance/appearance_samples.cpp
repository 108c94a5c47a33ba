#include "appearance/appearance_samples.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "drive/annotation_store.h"

namespace digihead {

AppearanceSamples::AppearanceSamples(int featureCount, std::size_t capPerLabel, std::uint64_t seed)
    : m_featureCount(featureCount), m_cap(capPerLabel), m_rng(seed) {
  if (featureCount < 1 || capPerLabel < 1) throw std::invalid_argument("samples: bad feature count or cap");
}

void AppearanceSamples::add(const float* row, int label, int group, float prior) {
  const int k = label ? 1 : 0;
  std::vector<float>& rows = m_rows[k];
  std::size_t& seen = m_offered[k];
  const std::size_t f = static_cast<std::size_t>(m_featureCount);
  ++seen;
  if (rows.size() / f < m_cap) {
    rows.insert(rows.end(), row, row + f);
    m_groups[k].push_back(group);
    m_priors[k].push_back(prior);
    return;
  }
  const std::size_t j = m_rng() % seen;  // Algorithm R
  if (j < m_cap) {
    std::copy(row, row + f, rows.begin() + static_cast<std::ptrdiff_t>(j * f));
    m_groups[k][j] = group;
    m_priors[k][j] = prior;
  }
}

void AppearanceSamples::addFrame(const cv::Mat& features, const cv::Mat& blockLabels, int group, const cv::Mat& prior) {
  if (features.type() != CV_32FC1 || features.cols != m_featureCount || blockLabels.type() != CV_8UC1 ||
      static_cast<int>(blockLabels.total()) != features.rows)
    throw std::invalid_argument("samples: features and block labels do not match");
  if (!prior.empty() && (prior.type() != CV_32FC1 || static_cast<int>(prior.total()) != features.rows))
    throw std::invalid_argument("samples: the prior map does not match the blocks");
  const cv::Mat pm = prior.empty() || prior.isContinuous() ? prior : prior.clone();
  const auto priorAt = [&](int r) {
    const float v = pm.empty() ? 0.5f : pm.ptr<float>()[r];
    return std::isfinite(v) ? v : 0.5f;
  };
  const cv::Mat labels = blockLabels.isContinuous() ? blockLabels : blockLabels.clone();
  const unsigned char* l = labels.ptr<unsigned char>();
  for (int r = 0; r < features.rows; ++r) {
    if (l[r] == kSafe) add(features.ptr<float>(r), 1, group, priorAt(r));
    else if (l[r] == kUnsafe) add(features.ptr<float>(r), 0, group, priorAt(r));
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

std::vector<int> AppearanceSamples::groups() const {
  std::vector<int> g(m_groups[0]);
  g.insert(g.end(), m_groups[1].begin(), m_groups[1].end());
  return g;
}

std::vector<float> AppearanceSamples::priors() const {
  std::vector<float> p(m_priors[0]);
  p.insert(p.end(), m_priors[1].begin(), m_priors[1].end());
  return p;
}

}  // namespace digihead
