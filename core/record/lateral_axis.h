#pragma once

#include <array>
#include <string>

namespace digihead {

struct SensorLog;

/// Which of a logger's axes is the vehicle's lateral one, and its sign.
struct LateralAxis {
  int axis = 0;   ///< 0 = x, 1 = y, 2 = z
  int sign = 1;   ///< +1: the axis points to the vehicle's right; −1: to its left
  bool estimated = false;
  int gravityAxis = -1;  ///< the axis that carries gravity (|mean| > 0.5 g), or −1
  /// Variance (m²/s⁴) of each axis after removing its mean (gravity) and
  /// smoothing over about a second (turns last seconds; road vibration does not).
  std::array<double, 3> turnVariance{0, 0, 0};

  std::string name() const;  ///< "x", "-y", …
};

/// `spec` is "x", "y", "z", "-x", "-y", "-z" or "auto". Auto picks the axis
/// with the largest turnVariance among those not carrying gravity, with sign
/// +1 (the sign of a phone's axis cannot be told from the data: check it, a
/// left turn must give negative lateral values). With braking as hard as the
/// turns, the forward axis can win: pass the axis explicitly then.
/// @throws std::invalid_argument for an unknown spec
LateralAxis chooseLateralAxis(const SensorLog& log, const std::string& spec);

}  // namespace digihead
