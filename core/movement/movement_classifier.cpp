#include "movement/movement_classifier.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace digihead {

MovementClassifier::MovementClassifier(Options o) : m_o(o) {
  if (!(m_o.centreWidth > 0) || !(m_o.sideWidth > 0) || m_o.bandsPerSide < 1 || !(m_o.referenceWidth > 0))
    throw std::invalid_argument("MovementClassifier: band widths and count must be positive");
}

MovementClass MovementClassifier::classify(double shiftX, int frameWidth) const {
  if (std::isnan(shiftX)) throw std::invalid_argument("MovementClassifier::classify: shift is NaN");
  const double scale = frameWidth > 0 ? frameWidth / m_o.referenceWidth : 1.0;
  const double half = m_o.centreWidth / 2 * scale;
  const double a = std::abs(shiftX);
  if (a < half) return 0;
  // Band k (1-based) covers [half + (k−1)·side, half + k·side).
  const int k = 1 + static_cast<int>(std::floor((a - half) / (m_o.sideWidth * scale)));
  const int band = k > m_o.bandsPerSide ? m_o.bandsPerSide : k;
  return shiftX < 0 ? -band : band;
}

std::pair<double, double> MovementClassifier::bounds(MovementClass c, int frameWidth) const {
  const double scale = frameWidth > 0 ? frameWidth / m_o.referenceWidth : 1.0;
  const double half = m_o.centreWidth / 2 * scale, side = m_o.sideWidth * scale;
  const double inf = std::numeric_limits<double>::infinity();
  if (c == 0) return {-half, half};
  const int k = c < 0 ? -c : c;
  const double inner = half + (k - 1) * side, outer = k >= m_o.bandsPerSide ? inf : half + k * side;
  return c > 0 ? std::make_pair(inner, outer) : std::make_pair(-outer, -inner);
}

double MovementClassifier::classProbability(double shiftX, double sigmaPx, int frameWidth) const {
  const auto [low, high] = bounds(classify(shiftX, frameWidth), frameWidth);
  auto below = [&](double x) { return 0.5 * std::erfc(-(x - shiftX) / (sigmaPx * std::sqrt(2.0))); };  // normal CDF
  return below(high) - below(low);
}

std::string MovementClassifier::name(MovementClass c) const {
  if (c == 0) return "Center";
  return (c < 0 ? "Left" : "Right") + std::to_string(c < 0 ? -c : c);
}

MovementClass MovementClassifier::fromName(const std::string& n) const {
  if (n == "Center") return 0;
  for (int b = 1; b <= m_o.bandsPerSide; ++b) {
    if (n == "Left" + std::to_string(b)) return -b;
    if (n == "Right" + std::to_string(b)) return b;
  }
  throw std::invalid_argument("unknown movement class '" + n + "'");
}

}  // namespace digihead
