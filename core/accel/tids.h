#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace digihead {

/// A Temporal Integral Data Stream (thesis 4.4.1, Figures 15–18): the 1-D
/// analogue of an integral image. Samples are indexed from 0 (Figure 15's
/// "Time" row, reading note 4) and cut into blocks of n samples; entry a holds
/// x[⌊a/n⌋·n] + … + x[a], the sum from the start of a's block through a.
///
/// Window sums [j, a] (inclusive) in constant time:
///  - same block (Figure 17):            TIDS_a − TIDS_{j−1}  (TIDS_{j−1} := 0 if j starts the block)
///  - two consecutive blocks (Figure 18): TIDS_a + TIDS_b − TIDS_{j−1}, b the last entry of j's block
///  - any number of blocks: as Figure 18, with the totals of the whole blocks
///    strictly between taken from a prefix over block totals, P_k = total of
///    blocks 0 … k−1, kept in double-double (hi + lo, error-free two-sum). The
///    sum is TIDS_a + (P_{blk(a)} − P_{blk(j)}) − TIDS_{j−1}: four look-ups,
///    O(1) whatever the length. There is one P entry per block, so it costs
///    1/n of the stream's memory.
///
/// Precision (entry type double): an entry never holds more than n samples, so
/// |TIDS_a| ≤ n·max|x| whatever the stream's length, and the rounding error of a
/// window sum inside ≤ 2 blocks is bounded by about 2·n·max|x|·2⁻⁵³ — for
/// n = 1024 and |x| ≤ 100 m/s², ~2·10⁻¹¹, on a 10-minute or a 10-hour stream
/// alike. An unblocked prefix sum's entries grow with the stream (10 h at
/// 100 Hz of a 9.81 m/s² bias reach 3.5·10⁷, where one ulp is 7·10⁻⁹, and the
/// error of every window grows with them; in float it would be useless). The
/// long-range P is double-double for the same reason. Integer entries would be
/// exact but force a fixed-point quantisation of the m/s² readings; with the
/// block bound, double is already far below the sensor's own resolution.
class Tids {
 public:
  static constexpr int kDefaultBlockSize = 1024;

  /// @param blockSize n ≥ 1 (std::invalid_argument otherwise)
  explicit Tids(int blockSize = kDefaultBlockSize);

  /// Appends one sample (as a live recorder would); it gets index size().
  void append(double x);
  /// Appends every sample of `xs`.
  void append(std::span<const double> xs);
  void reserve(std::size_t n);
  void clear();

  std::int64_t size() const { return static_cast<std::int64_t>(m_entries.size()); }
  int blockSize() const { return m_n; }
  /// The entry at index a (0 ≤ a < size()).
  double entry(std::int64_t a) const { return m_entries[static_cast<std::size_t>(a)]; }
  const std::vector<double>& entries() const { return m_entries; }

  /// x[j] + … + x[a] for 0 ≤ j ≤ a < size() (unchecked: a hot path). O(1).
  double sum(std::int64_t j, std::int64_t a) const {
    const std::int64_t bj = j / m_n;
    const std::int64_t ba = a / m_n;
    const double before = (j % m_n == 0) ? 0.0 : m_entries[static_cast<std::size_t>(j - 1)];
    if (bj == ba) return m_entries[static_cast<std::size_t>(a)] - before;  // Figure 17
    if (ba == bj + 1)                                                       // Figure 18
      return m_entries[static_cast<std::size_t>(a)] + m_entries[static_cast<std::size_t>(ba * m_n - 1)] - before;
    return sumAcrossBlocks(bj, ba, a, before);
  }
  /// Checked form of sum(): std::out_of_range unless 0 ≤ j ≤ a < size().
  double sumChecked(std::int64_t j, std::int64_t a) const;

 private:
  double sumAcrossBlocks(std::int64_t bj, std::int64_t ba, std::int64_t a, double before) const;

  int m_n;
  std::vector<double> m_entries;
  // Prefix of whole-block totals in double-double: m_prefixHi[k] + m_prefixLo[k]
  // is the total of blocks 0 … k−1 (index 0 = 0).
  std::vector<double> m_prefixHi{0.0};
  std::vector<double> m_prefixLo{0.0};
};

}  // namespace digihead
