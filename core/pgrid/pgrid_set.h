#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "movement/movement_classifier.h"
#include "pgrid/probability_grid.h"

namespace digihead {

/// How a class's grid is formed from the training annotations.
///  - Thesis: each class's own annotations only (thesis 5.1); a class with none
///    borrows the grid of the nearest class that has some (ties: the one nearer
///    Center, then the left one).
///  - Single: one grid over all training annotations, whatever their class (baseline).
///  - Shrink: each class's counts shrunk toward the pooled grid by a prior worth
///    k frames: counts_c + k·pooled/n_pooled (computed as n_pooled·counts_c +
///    k·pooled so it stays integer). k = 0 is Thesis; a class with no frames
///    gets the pooled grid; k → ∞ tends to Single. k is chosen by
///    cross-validation on the training drive (see chooseShrinkFrames in eval/sweep.h).
enum class GridMode { Thesis, Single, Shrink };

std::string gridModeName(GridMode m);
/// @throws std::invalid_argument for an unknown name ("thesis", "single", "shrink")
GridMode gridModeFromName(const std::string& name);

/// The effective cell counts of one class under a mode, from its own cell
/// counts (ownFrames annotations) and the pooled ones (pooledFrames
/// annotations). Used by PGridSet and by the sweep, so both agree exactly.
/// Thesis mode returns `own` unchanged (the fallback is the caller's).
std::vector<CellCounts> combineCells(const std::vector<CellCounts>& own, std::uint32_t ownFrames,
                                     const std::vector<CellCounts>& pooled, std::uint32_t pooledFrames, GridMode mode,
                                     std::uint32_t shrinkFrames);

/// In Thesis mode, which class's grid serves class `c`, given which classes
/// have annotations (indexed by classifier index): `c` itself if it has any,
/// else the nearest class that has (ties: nearer Center, then left). Empty if no class has any.
std::optional<MovementClass> servingClass(MovementClass c, const std::vector<bool>& hasFrames,
                                          const MovementClassifier& classifier);

/// One Probability Grid per Discrete Movement Class, plus the pooled grid of
/// all of them, all of one pixel size.
class PGridSet {
 public:
  static constexpr int kFormatVersion = 1;
  static constexpr const char* kFormatName = "digihead-pgrids";

  explicit PGridSet(MovementClassifier::Options classes = {});

  /// Adds a hand annotation of a frame of class `c` (to that class's grid and the pooled one).
  /// @throws std::invalid_argument for a size mismatch or an unknown class
  void add(MovementClass c, const cv::Mat& mask);
  /// Adds a whole grid's counts to class `c` (and the pooled grid).
  void addGrid(MovementClass c, const ProbabilityGrid& g);

  const MovementClassifier& classifier() const { return m_classifier; }
  const ProbabilityGrid& grid(MovementClass c) const;
  const ProbabilityGrid& pooled() const { return m_pooled; }
  cv::Size size() const { return m_pooled.size(); }
  bool empty() const { return m_pooled.empty(); }

  GridMode mode() const { return m_mode; }
  std::uint32_t shrinkFrames() const { return m_shrinkFrames; }
  void setMode(GridMode m, std::uint32_t shrinkFrames = 0) {
    m_mode = m;
    m_shrinkFrames = shrinkFrames;
  }

  /// The cell counts used for class `c` under the set's mode, fallback included
  /// (all zero — every cell unsure — if the set is empty).
  std::vector<CellCounts> effectiveCells(MovementClass c, int cell) const;
  /// Which class's own annotations stand in for `c` in Thesis mode (see servingClass()).
  std::optional<MovementClass> servingClass(MovementClass c) const;

  /// Saves counts, mode and class bands. Format in docs/formats.md ("Probability grid set").
  void save(const std::filesystem::path& path) const;
  /// @throws InputError naming the file for a bad header, version or payload
  static PGridSet load(const std::filesystem::path& path);

 private:
  MovementClassifier m_classifier;
  std::vector<ProbabilityGrid> m_grids;  // by classifier index
  ProbabilityGrid m_pooled;
  GridMode m_mode = GridMode::Thesis;
  std::uint32_t m_shrinkFrames = 0;
};

/// Figure 36's colours for cell values (CV_64FC1): red (0) → purple (0.5) →
/// blue (1) as BGR (255·v, 0, 255·(1 − v)); cells without counts are black.
/// The result is CV_8UC3 of the value image's size (expand with expandCells()).
cv::Mat renderValues(const cv::Mat& values);
/// Values as an 8-bit confidence image (round(255·v); 0 where undefined).
cv::Mat confidenceImage(const cv::Mat& values);

}  // namespace digihead
