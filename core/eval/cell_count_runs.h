#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace digihead {

/// One frame's safe and unsafe pixel counts per ROI cell, run-length encoded
/// in row-major cell order. A mask is a few large uniform regions, so a
/// 640×480 frame's 6,144 lower-half cells take a few hundred runs (≈ 2 kB)
/// instead of 24 kB of counts: what keeps a sweep over an hour of frames
/// (108,000) in a few hundred MB. Immutable; copies share the runs.
class CellCountRuns {
 public:
  CellCountRuns() = default;
  /// Encodes `cells` counts of each label.
  CellCountRuns(const std::uint16_t* safe, const std::uint16_t* unsafe, std::size_t cells);

  std::size_t cells() const;
  std::size_t runs() const;
  /// Adds the counts of cells [begin, end) to safe[0 … end − begin) and unsafe[0 … end − begin).
  void addTo(std::size_t begin, std::size_t end, std::uint64_t* safe, std::uint64_t* unsafe) const;
  /// Safe and unsafe pixels over all cells.
  std::uint64_t totalSafe() const;
  std::uint64_t totalUnsafe() const;
  /// Memory held (shared runs counted in full by every copy).
  std::size_t bytes() const;
  /// Whether this and `other` are copies of one encoding (hold the same runs).
  bool sharesRunsWith(const CellCountRuns& other) const { return m_runs && m_runs == other.m_runs; }

 private:
  struct Runs {
    std::vector<std::uint16_t> lengths;  ///< cells per run (a longer stretch is split)
    /// Per run its safe and unsafe count: interleaved bytes when every count
    /// fits 8 bits (cells up to 15×15 px), else interleaved 16-bit counts.
    std::vector<std::uint8_t> narrow;
    std::vector<std::uint16_t> wide;
    std::uint64_t totalSafe = 0, totalUnsafe = 0;
    std::size_t cells = 0;
  };
  std::shared_ptr<const Runs> m_runs;
};

}  // namespace digihead
