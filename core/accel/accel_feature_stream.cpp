#include "accel/accel_feature_stream.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace digihead {

std::vector<double> smoothTrailing(std::span<const double> x, int w, int blockSize) {
  if (w < 0) throw std::invalid_argument("smoothing window must not be negative");
  std::vector<double> out(x.size(), std::numeric_limits<double>::quiet_NaN());
  Tids t(blockSize);
  t.reserve(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    t.append(x[i]);
    if (i >= static_cast<std::size_t>(w)) {
      const auto a = static_cast<std::int64_t>(i);
      out[i] = t.sum(a - w, a) / (w + 1);
    }
  }
  return out;
}

AccelFeatureStream::AccelFeatureStream(const PerFrameAccel& perFrame, AccelFeatureOptions o)
    : m_o(o), m_features(AccelFeatures::Options{o.wide}), m_tids(o.blockSize) {
  std::size_t first = 0;
  while (first < perFrame.lateral.size() && std::isnan(perFrame.lateral[first])) ++first;
  const std::span<const double> valid(perFrame.lateral.data() + first, perFrame.lateral.size() - first);
  m_streamFirstFrame = perFrame.firstFrame + static_cast<int>(first);
  m_tids.reserve(valid.size());
  if (o.smoothWindow > 0) {
    const std::vector<double> s = smoothTrailing(valid, o.smoothWindow, o.blockSize);
    for (std::size_t i = static_cast<std::size_t>(o.smoothWindow); i < s.size(); ++i) m_tids.append(s[i]);
    m_streamFirstFrame += o.smoothWindow;
  } else {
    m_tids.append(valid);
  }
}

std::optional<int> AccelFeatureStream::firstReadyFrame() const {
  const int f = m_streamFirstFrame + m_features.maxBack() - 1;
  if (!ready(f)) return std::nullopt;
  return f;
}

bool AccelFeatureStream::ready(int frame) const {
  const std::int64_t t = static_cast<std::int64_t>(frame) - m_streamFirstFrame;
  return t >= m_features.maxBack() - 1 && t < m_tids.size();
}

std::vector<double> AccelFeatureStream::row(int frame) const {
  std::vector<double> r(m_features.count());
  row(frame, r);
  return r;
}

void AccelFeatureStream::row(int frame, std::span<double> out) const {
  if (!ready(frame))
    throw std::out_of_range("frame " + std::to_string(frame) + " has no accelerometer feature row (needs " +
                            std::to_string(m_features.maxBack()) + " frames of accelerometer data up to it)");
  if (out.size() < m_features.count()) throw std::invalid_argument("AccelFeatureStream::row: output too small");
  m_features.compute(m_tids, static_cast<std::int64_t>(frame) - m_streamFirstFrame, out);
}

}  // namespace digihead
