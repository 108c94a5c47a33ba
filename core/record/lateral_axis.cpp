#include "record/lateral_axis.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "record/sensor_log.h"

namespace digihead {

std::string LateralAxis::name() const { return std::string(sign < 0 ? "-" : "") + static_cast<char>('x' + axis); }

LateralAxis chooseLateralAxis(const SensorLog& log, const std::string& spec) {
  LateralAxis out;
  const std::size_t n = log.size();
  // Smoothing window: the samples in about one second (at least one).
  const double span = n > 1 ? log.timeS.back() - log.timeS.front() : 0;
  const double rate = span > 0 ? static_cast<double>(n - 1) / span : 1;
  const auto half = static_cast<std::size_t>(rate / 2);
  double bestGravity = 0.5 * 9.80665;  // an axis must carry at least half of g to be "the gravity axis"
  for (int a = 0; a < 3; ++a) {
    const std::vector<double>& v = log.axis[static_cast<std::size_t>(a)];
    double mean = 0;
    for (double x : v) mean += x;
    mean /= static_cast<double>(std::max<std::size_t>(n, 1));
    if (std::abs(mean) > bestGravity) {
      bestGravity = std::abs(mean);
      out.gravityAxis = a;
    }
    // Centred moving average (through prefix sums) of the mean-free signal.
    std::vector<double> prefix(n + 1, 0);
    for (std::size_t i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + (v[i] - mean);
    double var = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t lo = i >= half ? i - half : 0, hi = std::min(n, i + half + 1);
      const double s = (prefix[hi] - prefix[lo]) / static_cast<double>(hi - lo);
      var += s * s;
    }
    out.turnVariance[static_cast<std::size_t>(a)] = n ? var / static_cast<double>(n) : 0;
  }
  if (spec == "auto") {
    out.estimated = true;
    int best = -1;
    for (int a = 0; a < 3; ++a) {
      if (a == out.gravityAxis) continue;
      if (best < 0 || out.turnVariance[static_cast<std::size_t>(a)] > out.turnVariance[static_cast<std::size_t>(best)]) best = a;
    }
    out.axis = best;
    out.sign = 1;
    return out;
  }
  std::string s = spec;
  if (!s.empty() && (s[0] == '-' || s[0] == '+')) {
    out.sign = s[0] == '-' ? -1 : 1;
    s.erase(0, 1);
  }
  if (s.size() != 1 || s[0] < 'x' || s[0] > 'z')
    throw std::invalid_argument("lateral axis must be x, y, z, -x, -y, -z or auto, not '" + spec + "'");
  out.axis = s[0] - 'x';
  return out;
}

}  // namespace digihead
