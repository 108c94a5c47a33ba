#include "synth/mip_texture.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

namespace digihead {

MipTexture::MipTexture(int size, int channels, std::vector<float> data, double texelMetres)
    : m_size(size), m_channels(channels), m_texel(texelMetres) {
  if (size < 1 || (size & (size - 1)) != 0 || data.size() != static_cast<std::size_t>(size) * size * channels)
    throw std::invalid_argument("MipTexture: size must be a power of two and match the data");
  const auto range = std::minmax_element(data.begin(), data.end());
  m_min = *range.first;
  m_max = *range.second;
  std::vector<std::vector<float>> levels;
  levels.push_back(std::move(data));
  for (int n = size / 2; n >= 1; n /= 2) {
    const std::vector<float>& src = levels.back();
    std::vector<float> dst(static_cast<std::size_t>(n) * n * channels);
    const int m = n * 2;
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x)
        for (int k = 0; k < channels; ++k) {
          auto at = [&](int yy, int xx) { return src[(static_cast<std::size_t>(yy) * m + xx) * channels + k]; };
          dst[(static_cast<std::size_t>(y) * n + x) * channels + k] =
              0.25f * (at(2 * y, 2 * x) + at(2 * y, 2 * x + 1) + at(2 * y + 1, 2 * x) + at(2 * y + 1, 2 * x + 1));
        }
    levels.push_back(std::move(dst));
  }
  m_levelCount = static_cast<int>(levels.size());
  if (m_levelCount > kMaxLevels) throw std::invalid_argument("MipTexture: too large");
  for (std::size_t level = 0; level < levels.size(); ++level) {
    m_offset[level] = m_data.size();
    m_scale[level] = std::ldexp(1.0, -static_cast<int>(level));
    m_data.insert(m_data.end(), levels[level].begin(), levels[level].end());
  }
  // Positive doubles order like their bit patterns, so each step is found by
  // bisection over the integers: the exact first value levelByFormula() maps
  // to that level (or above).
  m_levelStart.assign(levels.size(), 0.0);
  for (std::size_t level = 1; level < levels.size(); ++level) {
    std::uint64_t lo = 0, hi = std::bit_cast<std::uint64_t>(std::numeric_limits<double>::infinity());
    while (hi - lo > 1) {
      const std::uint64_t mid = lo + (hi - lo) / 2;
      if (levelByFormula(std::bit_cast<double>(mid)) >= static_cast<int>(level)) hi = mid;
      else lo = mid;
    }
    m_levelStart[level] = std::bit_cast<double>(hi);
  }
}

}  // namespace digihead
