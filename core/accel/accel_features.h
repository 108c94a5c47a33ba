#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "accel/tids.h"

namespace digihead {

/// "back B, length L" at sample t: x[t−B+1] + … + x[t−B+L] (reading note 5).
/// "back 30, length 30" is the last 30 samples including t; "back 30,
/// length 15" is x[t−29] … x[t−15]. Requires 1 ≤ L ≤ B.
struct AccelWindow {
  int back = 0;
  int length = 0;
  bool operator==(const AccelWindow&) const = default;
};

/// One feature of Figure 19, in the figure's own words.
struct AccelFeatureDef {
  enum class Kind {
    Sum,                ///< S(a)
    Squared,            ///< S(a)²
    Cubed,              ///< S(a)³
    Divided,            ///< S(a) / divA              ("(back 45, length 45) /5")
    DifferenceOfMeans,  ///< S(a)/divA − S(b)/divB    ("(back 20, length 20)/20 - (back 10, length 10)/10")
  };
  std::string name;  ///< the text of Figure 19, e.g. "(back 10, length 5) squared"
  Kind kind = Kind::Sum;
  AccelWindow a;
  double divA = 1;
  AccelWindow b;  ///< DifferenceOfMeans only
  double divB = 1;

  /// Parses Figure 19's wording (the forms above).
  /// @throws std::invalid_argument for any other text or a window with L > B or L < 1
  static AccelFeatureDef parse(const std::string& text);
  /// Earliest sample the feature reads, as samples back from t (= max back).
  int reach() const { return kind == Kind::DifferenceOfMeans && b.back > a.back ? b.back : a.back; }
  /// The value from the two window sums (sumB ignored unless DifferenceOfMeans).
  double combine(double sumA, double sumB) const;
};

/// The feature set fed to the learners: the 74 features of Figure 19 in the
/// figure's order (left column top to bottom, then the right column), plus,
/// with `wide`, the "wider" features of section 4.5.
///
/// Frames too early for a window: a feature row exists only for samples t with
/// at least maxBack() samples behind and including them (t ≥ maxBack() − 1 in
/// the stream's own indexing). Earlier frames get no row at all — they are
/// left out of training and get no accelerometer estimate (kNoEstimate) —
/// rather than a row computed from zero-padding, which would be a different
/// feature that the learner would be trained on as if it were the real one.
class AccelFeatures {
 public:
  struct Options {
    bool wide = false;  ///< add wideFeatureNames()
  };

  /// Figure 19's 74 texts, in order.
  static const std::vector<std::string>& thesisFeatureNames();
  /// Section 4.5's wider features ("back 100, length 50", "back 200, length 200", …).
  static const std::vector<std::string>& wideFeatureNames();

  AccelFeatures() : AccelFeatures(Options{}) {}
  explicit AccelFeatures(Options o);

  std::size_t count() const { return m_defs.size(); }
  const std::vector<AccelFeatureDef>& definitions() const { return m_defs; }
  std::vector<std::string> names() const;
  const Options& options() const { return m_o; }
  /// Samples a row needs, t included (the largest back of any feature).
  int maxBack() const { return m_maxBack; }

  /// Writes count() values for sample t of `tids` to `out`. O(1) per feature:
  /// each distinct window is summed once from the TIDS. Precondition (unchecked,
  /// hot path): maxBack() − 1 ≤ t < tids.size(), out.size() ≥ count().
  void compute(const Tids& tids, std::int64_t t, std::span<double> out) const;

 private:
  static constexpr std::size_t kMaxWindows = 256;  // compute() keeps the sums on the stack

  Options m_o;
  std::vector<AccelFeatureDef> m_defs;
  int m_maxBack = 0;
  // Distinct windows, and for each feature the indices of its windows in them.
  std::vector<AccelWindow> m_windows;
  std::vector<int> m_windowA, m_windowB;
};

}  // namespace digihead
