#include "pgrid/probability_grid.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

namespace digihead {

namespace {

std::int64_t toMillionths(double v, const char* what) {
  if (!(v >= 0 && v <= 1)) throw std::invalid_argument(std::string(what) + " must lie in [0, 1]");
  return std::llround(v * 1e6);
}

std::string sizeText(cv::Size s) { return std::to_string(s.width) + "x" + std::to_string(s.height); }

}  // namespace

GridWeights GridWeights::fromDecimals(double safe, double unsafe, double unannotated, bool countUnannotated) {
  GridWeights w;
  w.safe = toMillionths(safe, "safe weight");
  w.unsafe = toMillionths(unsafe, "unsafe weight");
  w.unannotated = toMillionths(unannotated, "unannotated weight");
  w.countUnannotated = countUnannotated;
  return w;
}

ThresholdRule::ThresholdRule(double threshold) {
  if (!(threshold >= 0.5 && threshold < 1))
    throw std::invalid_argument("threshold " + std::to_string(threshold) + " is outside [0.5, 1)");
  m_millionths = std::llround(threshold * kScale);
  if (m_millionths >= kScale) throw std::invalid_argument("threshold rounds to 1");
}

GridWide weightedNumerator(const CellCounts& c, const GridWeights& w) {
  GridWide n = static_cast<GridWide>(c.safe) * w.safe + static_cast<GridWide>(c.unsafe) * w.unsafe;
  if (w.countUnannotated) n += static_cast<GridWide>(c.unannotated) * w.unannotated;
  return n;
}

GridWide weightedTotal(const CellCounts& c, const GridWeights& w) {
  return static_cast<GridWide>(c.safe) + c.unsafe + (w.countUnannotated ? c.unannotated : 0);
}

CellClass ThresholdRule::classify(GridWide numerator, GridWide total) const {
  if (total == 0) return CellClass::Unsure;
  // value = numerator / (kScale·total); see the header for the exact form.
  const GridWide lhs = numerator * kScale;
  const GridWide den = total * GridWeights::kScale;
  if (lhs >= static_cast<GridWide>(m_millionths) * den) return CellClass::Safe;
  if (lhs <= static_cast<GridWide>(kScale - m_millionths) * den) return CellClass::Unsafe;
  return CellClass::Unsure;
}

CellClass ThresholdRule::classify(const CellCounts& c, const GridWeights& w) const {
  return classify(weightedNumerator(c, w), weightedTotal(c, w));
}

double cellValue(const CellCounts& c, const GridWeights& w) {
  const GridWide t = weightedTotal(c, w);
  if (t == 0) return std::numeric_limits<double>::quiet_NaN();
  return static_cast<double>(weightedNumerator(c, w)) / (static_cast<double>(t) * GridWeights::kScale);
}

cv::Rect CellLayout::rect(int cx, int cy) const {
  const int x = cx * cell, y = cy * cell;
  return {x, y, std::min(cell, frame.width - x), std::min(cell, frame.height - y)};
}

ProbabilityGrid::ProbabilityGrid(cv::Size size) : m_size(size) {
  if (size.width <= 0 || size.height <= 0) throw std::invalid_argument("a grid needs a positive size");
  m_safe = cv::Mat::zeros(size, CV_32SC1);
  m_unsafe = cv::Mat::zeros(size, CV_32SC1);
}

void ProbabilityGrid::add(const cv::Mat& mask) {
  if (mask.type() != CV_8UC1) throw std::invalid_argument("an annotation must be an 8-bit single-channel mask");
  if (m_safe.empty()) *this = ProbabilityGrid(mask.size());
  if (mask.size() != m_size)
    throw std::invalid_argument("annotation is " + sizeText(mask.size()) + " but the grid is " + sizeText(m_size) +
                                ": every annotation of a grid must have the size of the first");
  if (m_annotations == std::numeric_limits<std::uint32_t>::max()) throw std::overflow_error("grid is full");
  for (int y = 0; y < m_size.height; ++y) {
    const unsigned char* m = mask.ptr<unsigned char>(y);
    auto* s = reinterpret_cast<std::uint32_t*>(m_safe.ptr<int>(y));
    auto* u = reinterpret_cast<std::uint32_t*>(m_unsafe.ptr<int>(y));
    for (int x = 0; x < m_size.width; ++x) {
      if (m[x] > 2)
        throw std::invalid_argument("annotation value " + std::to_string(m[x]) + " at (" + std::to_string(x) + ", " +
                                    std::to_string(y) + ") is not 0, 1 or 2");
      s[x] += m[x] == 1;
      u[x] += m[x] == 2;
    }
  }
  ++m_annotations;
}

void ProbabilityGrid::merge(const ProbabilityGrid& other) {
  if (other.empty()) return;
  if (m_safe.empty()) *this = ProbabilityGrid(other.m_size);
  if (other.m_size != m_size)
    throw std::invalid_argument("cannot merge a " + sizeText(other.m_size) + " grid into a " + sizeText(m_size) + " grid");
  for (int y = 0; y < m_size.height; ++y) {
    auto* s = reinterpret_cast<std::uint32_t*>(m_safe.ptr<int>(y));
    auto* u = reinterpret_cast<std::uint32_t*>(m_unsafe.ptr<int>(y));
    const auto* os = reinterpret_cast<const std::uint32_t*>(other.m_safe.ptr<int>(y));
    const auto* ou = reinterpret_cast<const std::uint32_t*>(other.m_unsafe.ptr<int>(y));
    for (int x = 0; x < m_size.width; ++x) {
      s[x] += os[x];
      u[x] += ou[x];
    }
  }
  m_annotations += other.m_annotations;
}

CellCounts ProbabilityGrid::pixel(int x, int y) const {
  CellCounts c;
  if (m_safe.empty()) return c;
  c.safe = static_cast<std::uint32_t>(m_safe.at<int>(y, x));
  c.unsafe = static_cast<std::uint32_t>(m_unsafe.at<int>(y, x));
  c.unannotated = m_annotations - c.safe - c.unsafe;
  return c;
}

CellCounts ProbabilityGrid::cell(int cx, int cy, int cellSize) const {
  const cv::Rect r = CellLayout{m_size, cellSize}.rect(cx, cy);
  CellCounts c;
  for (int y = r.y; y < r.y + r.height; ++y)
    for (int x = r.x; x < r.x + r.width; ++x) c += pixel(x, y);
  return c;
}

std::vector<CellCounts> ProbabilityGrid::cellCounts(int cellSize) const {
  if (cellSize <= 0) throw std::invalid_argument("cell size must be positive");
  const CellLayout layout{m_size, cellSize};
  std::vector<CellCounts> out(static_cast<std::size_t>(layout.count()));
  if (m_safe.empty()) return out;
  const int cols = layout.cols();
  for (int y = 0; y < m_size.height; ++y) {
    const auto* s = reinterpret_cast<const std::uint32_t*>(m_safe.ptr<int>(y));
    const auto* u = reinterpret_cast<const std::uint32_t*>(m_unsafe.ptr<int>(y));
    CellCounts* row = out.data() + static_cast<std::size_t>(y / cellSize) * cols;
    for (int x = 0; x < m_size.width; ++x) {
      CellCounts& c = row[x / cellSize];
      c.safe += s[x];
      c.unsafe += u[x];
      c.unannotated += m_annotations - s[x] - u[x];
    }
  }
  return out;
}

void ProbabilityGrid::setCounts(cv::Size size, std::uint32_t annotations, cv::Mat safe, cv::Mat unsafe) {
  if (safe.size() != size || unsafe.size() != size || safe.type() != CV_32SC1 || unsafe.type() != CV_32SC1)
    throw std::invalid_argument("grid counts have the wrong size or type");
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      const std::uint64_t s = static_cast<std::uint32_t>(safe.at<int>(y, x));
      const std::uint64_t u = static_cast<std::uint32_t>(unsafe.at<int>(y, x));
      if (s + u > annotations)
        throw std::invalid_argument("pixel (" + std::to_string(x) + ", " + std::to_string(y) +
                                    ") has more safe + unsafe counts than annotations");
    }
  m_size = size;
  m_annotations = annotations;
  m_safe = std::move(safe);
  m_unsafe = std::move(unsafe);
}

cv::Mat cellValues(const std::vector<CellCounts>& cells, const CellLayout& layout, const GridWeights& w) {
  cv::Mat out(layout.rows(), layout.cols(), CV_64FC1);
  for (int i = 0; i < layout.count(); ++i) out.at<double>(i / layout.cols(), i % layout.cols()) = cellValue(cells[static_cast<std::size_t>(i)], w);
  return out;
}

cv::Mat classifyCells(const std::vector<CellCounts>& cells, const CellLayout& layout, const ThresholdRule& rule,
                      const GridWeights& w) {
  cv::Mat out(layout.rows(), layout.cols(), CV_8UC1);
  for (int i = 0; i < layout.count(); ++i)
    out.at<unsigned char>(i / layout.cols(), i % layout.cols()) =
        static_cast<unsigned char>(rule.classify(cells[static_cast<std::size_t>(i)], w));
  return out;
}

cv::Mat expandCells(const cv::Mat& cellImage, const CellLayout& layout) {
  // Nearest-neighbour remap on integer maps: exact, and partial edge cells come out right.
  cv::Mat mapX(layout.frame, CV_32FC1), mapY(layout.frame, CV_32FC1);
  for (int y = 0; y < layout.frame.height; ++y)
    for (int x = 0; x < layout.frame.width; ++x) {
      mapX.at<float>(y, x) = static_cast<float>(x / layout.cell);
      mapY.at<float>(y, x) = static_cast<float>(y / layout.cell);
    }
  cv::Mat out;
  cv::remap(cellImage, out, mapX, mapY, cv::INTER_NEAREST);
  return out;
}

}  // namespace digihead
