#pragma once

#include <string>
#include <utility>

namespace digihead {

/// A Discrete Movement Class: −bands … −1 = Left<bands> … Left1, 0 = Center,
/// 1 … bands = Right1 … Right<bands>. The sign follows the shift's sign (see
/// MovementEstimate): negative shifts are Left.
using MovementClass = int;

/// Quantises horizontal shifts into Discrete Movement Classes (thesis 4.2,
/// Figure 12): a centre band `centreWidth` px wide (|shift| < centreWidth/2),
/// then `bandsPerSide` bands of `sideWidth` px on each side, the outermost
/// open-ended. Widths are given for frames `referenceWidth` px wide and scale
/// in proportion to the actual frame width (a 1280-px frame has a 40-px centre
/// band), so a class means the same angle of yaw whatever the resolution.
class MovementClassifier {
 public:
  struct Options {
    double centreWidth = 20;
    double sideWidth = 10;
    int bandsPerSide = 6;
    double referenceWidth = 640;
  };

  MovementClassifier() : MovementClassifier(Options{}) {}
  explicit MovementClassifier(Options o);

  /// Class of a shift measured on a frame `frameWidth` px wide.
  MovementClass classify(double shiftX, int frameWidth) const;
  /// The shifts of class `c` on a frame `frameWidth` px wide, as [low, high)
  /// ((low, high] on the left side); ±infinity for the outermost bands.
  std::pair<double, double> bounds(MovementClass c, int frameWidth) const;
  /// The chance that a shift estimated as `shiftX` with a normal error of
  /// `sigmaPx` (> 0) truly lies in the class of `shiftX`.
  double classProbability(double shiftX, double sigmaPx, int frameWidth) const;
  /// "Left6" … "Left1", "Center", "Right1" … "Right6".
  std::string name(MovementClass c) const;
  /// Inverse of name(); throws std::invalid_argument for an unknown name.
  MovementClass fromName(const std::string& name) const;
  /// Index 0 … 2·bands for arrays indexed by class (0 = Left<bands>).
  int index(MovementClass c) const { return c + m_o.bandsPerSide; }
  MovementClass fromIndex(int i) const { return i - m_o.bandsPerSide; }
  int classCount() const { return 2 * m_o.bandsPerSide + 1; }
  int bandsPerSide() const { return m_o.bandsPerSide; }
  const Options& options() const { return m_o; }

  /// The thesis's success tolerance: classes equal or neighbours.
  static bool adjacent(MovementClass a, MovementClass b) { return a - b <= 1 && b - a <= 1; }

 private:
  Options m_o;
};

}  // namespace digihead
