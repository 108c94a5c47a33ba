#pragma once

#include <string>
#include <vector>

namespace digihead {

/// One per-block feature the appearance classifier can use (BlockFeatures
/// computes any subset). ρ is a window radius in blocks: ρ = 0 is the block
/// (5 px at the default block size), ρ = 1 three blocks (15 px), ρ = 2 five,
/// ρ = 6 thirteen. The first 17 are the original set ("classic"), in its order.
enum class FeatureColumn {
  L0, A0, B0, L2, A2, B2, L6, A6, B6,  ///< CIE L*a*b* means over ρ = 0, 2, 6
  GreyStd0, GreyStd2,                  ///< grey standard deviation over ρ = 0, 2
  Grad0, Grad2, Grad6,                 ///< gradient energy means over ρ = 0, 2, 6
  X, Y,                                ///< block centre / frame width, height
  Prior,                               ///< the grid value of the frame's class (0.5 where none)
  Lc, Ac, Bc,                          ///< L*a*b* of the block's centre pixel (1 px)
  L1, A1, B1,                          ///< L*a*b* means over ρ = 1
  LStd0, LStd1,                        ///< L* standard deviation over ρ = 0, 1
  Grad1,                               ///< gradient energy mean over ρ = 1
  GradX0, GradY0, GradX2, GradY2,      ///< horizontal / vertical Sobel energy over ρ = 0, 2 (edge orientation)
  Count
};

/// An ordered set of feature columns, named so that a model file says what it
/// computes and the ablation can say what it measured.
///
/// A spec is a preset or group name, or several joined by '+' (union) and
/// '-' (removal), read left to right, e.g. "plain+texture-prior":
///   presets  rich     every column but position (x, y): the default, measured best across drives
///            classic  the original 17 (Lab ρ 0/2/6, grey std, gradient, x, y, prior)
///            plain    the baseline of issue 24: Lab over 1, 5, 15 px, L* std over 5, 15 px, x, y, prior
///            full     every column
///   groups   colour (Lab ρ 0), colour_fine (1 px, ρ 1), colour_wide (ρ 2, 6), lstd, grey_std,
///            texture (gradient ρ 0, 1, 2, 6), orientation, position (x, y), prior
/// Composed sets are in FeatureColumn order; a preset keeps its own order.
class FeatureSet {
 public:
  FeatureSet() = default;
  explicit FeatureSet(std::vector<FeatureColumn> columns) : m_columns(std::move(columns)) {}

  static FeatureSet classic();
  static FeatureSet rich();
  /// @throws std::invalid_argument naming the unknown part, or for an empty result
  static FeatureSet parse(const std::string& spec);
  /// From column names as a model file stores them.
  /// @throws std::invalid_argument naming an unknown column
  static FeatureSet fromNames(const std::vector<std::string>& names);

  const std::vector<FeatureColumn>& columns() const { return m_columns; }
  int size() const { return static_cast<int>(m_columns.size()); }
  bool contains(FeatureColumn c) const;
  /// Position of `c` in the set, or −1.
  int indexOf(FeatureColumn c) const;
  std::vector<std::string> names() const;

  static const std::string& name(FeatureColumn c);
  /// The preset and group names parse() accepts (for help texts and errors).
  static std::vector<std::string> specWords();

  bool operator==(const FeatureSet& o) const { return m_columns == o.m_columns; }

 private:
  std::vector<FeatureColumn> m_columns;
};

}  // namespace digihead
