#include "pgrid/frame_subsample.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace digihead {

std::size_t subsampleSize(std::size_t count, double rate) {
  if (!(rate > 0 && rate <= 1)) throw std::invalid_argument("sub-sample rate must lie in (0, 1]");
  if (count == 0) return 0;
  const auto n = static_cast<std::size_t>(std::ceil(rate * static_cast<double>(count) - 1e-9));
  return std::clamp<std::size_t>(n, 1, count);
}

std::map<MovementClass, std::vector<std::size_t>> subsampleByClass(
    const std::map<MovementClass, std::vector<std::size_t>>& byClass, double rate, std::uint64_t seed) {
  std::map<MovementClass, std::vector<std::size_t>> out;
  for (const auto& [cls, items] : byClass) {
    const std::size_t n = subsampleSize(items.size(), rate);
    std::mt19937_64 rng(seed ^ (0x9E3779B97F4A7C15ull * static_cast<std::uint64_t>(cls + 1000)));
    std::vector<std::size_t> v = items;
    // Partial Fisher–Yates: the first n positions become a uniform draw.
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t j = i + static_cast<std::size_t>(rng() % (v.size() - i));
      std::swap(v[i], v[j]);
    }
    v.resize(n);
    std::sort(v.begin(), v.end());
    out[cls] = std::move(v);
  }
  return out;
}

}  // namespace digihead
