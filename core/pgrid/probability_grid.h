#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core/mat.hpp>

namespace digihead {

/// 128-bit integer for exact threshold comparisons (GCC/Clang extension).
__extension__ typedef __int128 GridWide;

/// Weights of the weighted average (thesis Figure 39), in millionths so that
/// every comparison stays exact on integers: safe 1, unsafe 0, unannotated 0.5
/// by default. `countUnannotated = false` leaves unannotated pixels out of the
/// average altogether (the thesis's 0.714 example in 5.1.2).
struct GridWeights {
  static constexpr std::int64_t kScale = 1'000'000;
  std::int64_t safe = kScale;
  std::int64_t unsafe = 0;
  std::int64_t unannotated = kScale / 2;
  bool countUnannotated = true;

  /// Weights given as decimals (rounded to millionths); each must lie in [0, 1].
  static GridWeights fromDecimals(double safe, double unsafe, double unannotated, bool countUnannotated = true);
};

/// Safe / unsafe / unannotated totals of one cell (or pixel), summed over the
/// annotations added and the pixels the cell covers.
struct CellCounts {
  std::uint64_t safe = 0;
  std::uint64_t unsafe = 0;
  std::uint64_t unannotated = 0;

  std::uint64_t total() const { return safe + unsafe + unannotated; }
  CellCounts& operator+=(const CellCounts& o) {
    safe += o.safe;
    unsafe += o.unsafe;
    unannotated += o.unannotated;
    return *this;
  }
};

/// Class of a cell after thresholding; same numbers as RegionLabel.
enum class CellClass : unsigned char { Unsure = 0, Safe = 1, Unsafe = 2 };

/// The thesis's threshold rule (reading note 10) with T ∈ [0.5, 1): value ≥ T
/// is safe, else value ≤ 1 − T is unsafe, else unsure — so at T = 0.5 every
/// cell is classified and a cell at exactly 0.5 is safe.
///
/// Exactness: T is held in millionths (Tm = round(T·10⁶)) and a cell's value is
/// the rational num/den with num = Σ countᵢ·weightᵢ (weights in millionths) and
/// den = 10⁶·total. "value ≥ T" is tested as num·10⁶ ≥ Tm·den, "value ≤ 1 − T"
/// as num·10⁶ ≤ (10⁶ − Tm)·den, in 128-bit integers: no rounding anywhere, so
/// 0.98 and 0.02 behave as the decimals they are.
class ThresholdRule {
 public:
  static constexpr std::int64_t kScale = 1'000'000;
  /// @throws std::invalid_argument unless 0.5 ≤ T < 1
  explicit ThresholdRule(double threshold);
  double threshold() const { return static_cast<double>(m_millionths) / kScale; }
  std::int64_t millionths() const { return m_millionths; }

  /// Class of a cell with these counts; a cell with no counts (total 0) is unsure.
  CellClass classify(const CellCounts& c, const GridWeights& w) const;
  /// Same, given the weighted numerator (Σ countᵢ·weightᵢ) and the count total.
  CellClass classify(GridWide numerator, GridWide total) const;

 private:
  std::int64_t m_millionths;
};

/// Weighted numerator Σ countᵢ·weightᵢ and denominator total of a cell.
GridWide weightedNumerator(const CellCounts& c, const GridWeights& w);
GridWide weightedTotal(const CellCounts& c, const GridWeights& w);
/// The cell value in [0, 1] as a double (for display and confidence images);
/// decisions use ThresholdRule, never this. NaN when the cell has no counts.
double cellValue(const CellCounts& c, const GridWeights& w);

/// Cell layout: c×c-pixel cells over a W×H frame, ⌈W/c⌉ × ⌈H/c⌉ of them; the
/// last column/row of cells is partial when c does not divide the size.
struct CellLayout {
  cv::Size frame;
  int cell = 1;

  int cols() const { return (frame.width + cell - 1) / cell; }
  int rows() const { return (frame.height + cell - 1) / cell; }
  int count() const { return cols() * rows(); }
  /// Pixel rectangle of cell (cx, cy), clipped to the frame.
  cv::Rect rect(int cx, int cy) const;
};

/// A Probability Grid (thesis 5.1): per pixel, how many of the annotations
/// added marked it safe, unsafe, or left it unannotated. Pixel coordinates are
/// those of the annotation masks (frame pixels, origin top left).
class ProbabilityGrid {
 public:
  ProbabilityGrid() = default;
  /// An empty grid of a given pixel size (as if its first annotation had that size).
  explicit ProbabilityGrid(cv::Size size);

  /// Adds one annotation (a CV_8UC1 RegionLabel mask: 0 unannotated, 1 safe,
  /// 2 unsafe). The first one fixes the grid's pixel size.
  /// @throws std::invalid_argument if the mask has another size than the grid
  ///         (e.g. 4×4 into a 3×3 grid), another type, or a value above 2
  void add(const cv::Mat& mask);
  /// Adds another grid's counts (same size).
  void merge(const ProbabilityGrid& other);

  bool empty() const { return m_annotations == 0; }
  cv::Size size() const { return m_size; }
  /// Number of annotations added.
  std::uint32_t annotations() const { return m_annotations; }

  /// Totals of one pixel.
  CellCounts pixel(int x, int y) const;
  /// Totals of every cell of the layout (row-major, layout.count() entries).
  std::vector<CellCounts> cellCounts(int cell) const;
  /// Totals of one c×c cell (partial at the edges).
  CellCounts cell(int cx, int cy, int cellSize) const;

  /// Per-pixel counts: safe and unsafe (CV_32SC1, values as uint32); the
  /// unannotated count is annotations() − safe − unsafe.
  const cv::Mat& safeCounts() const { return m_safe; }
  const cv::Mat& unsafeCounts() const { return m_unsafe; }
  /// Replaces the counts (loading a saved grid). @throws std::invalid_argument if inconsistent
  void setCounts(cv::Size size, std::uint32_t annotations, cv::Mat safe, cv::Mat unsafe);

 private:
  cv::Size m_size;
  std::uint32_t m_annotations = 0;
  // uint32 counts (CV_32S storage read as unsigned): 4·10⁹ annotations.
  cv::Mat m_safe, m_unsafe;
};

/// Cell values (CV_64FC1, rows() × cols() of the layout, NaN where a cell has no counts).
cv::Mat cellValues(const std::vector<CellCounts>& cells, const CellLayout& layout, const GridWeights& w);
/// Cell classes (CV_8UC1 RegionLabel values, rows() × cols()).
cv::Mat classifyCells(const std::vector<CellCounts>& cells, const CellLayout& layout, const ThresholdRule& rule,
                      const GridWeights& w);
/// Expands a rows()×cols() cell image to the frame size (each cell's value over its pixels).
cv::Mat expandCells(const cv::Mat& cellImage, const CellLayout& layout);

}  // namespace digihead
