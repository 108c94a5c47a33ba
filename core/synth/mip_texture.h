#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace digihead {

/// A tileable texture with a mip pyramid (box-filtered halvings), float
/// values, 1…4 channels interleaved. Coordinates are in texels of level 0 and
/// wrap around; `level` picks how blurred the lookup is (footprint ≈ 2^level
/// texels), which is how the renderer avoids aliasing and imitates motion blur.
class MipTexture {
 public:
  MipTexture() = default;
  /// `data` holds size·size·channels values of level 0 (size a power of two).
  MipTexture(int size, int channels, std::vector<float> data, double texelMetres);

  int size() const { return m_size; }
  int channels() const { return m_channels; }
  int levels() const { return m_levelCount; }
  /// Metres (or radians, for sky textures) per level-0 texel.
  double texel() const { return m_texel; }
  /// Smallest and largest value of level 0, over all channels: every lookup
  /// lies within them (to float rounding), at any level.
  float minValue() const { return m_min; }
  float maxValue() const { return m_max; }

  /// Bilinear lookup at level-0 texel coordinates (u, v), into out[0..channels).
  void sample(double u, double v, int level, float* out) const {
    level = std::clamp(level, 0, levels() - 1);
    const int n = m_size >> level;
    const double scale = m_scale[static_cast<std::size_t>(level)];  // 2^-level, exactly
    const double x = u * scale - 0.5, y = v * scale - 0.5;
    // floor() by truncation and a correction: the same integer for any |x| < 2^63.
    long long ix = static_cast<long long>(x), iy = static_cast<long long>(y);
    ix -= static_cast<double>(ix) > x;
    iy -= static_cast<double>(iy) > y;
    const float tx = static_cast<float>(x - static_cast<double>(ix)), ty = static_cast<float>(y - static_cast<double>(iy));
    const int mask = n - 1;
    const int x0 = static_cast<int>(ix & mask), y0 = static_cast<int>(iy & mask);
    const int x1 = (x0 + 1) & mask, y1 = (y0 + 1) & mask;
    const float* base = m_data.data() + m_offset[static_cast<std::size_t>(level)];
    const float* a = base + (static_cast<std::size_t>(y0) * n + x0) * m_channels;
    const float* b = base + (static_cast<std::size_t>(y0) * n + x1) * m_channels;
    const float* c = base + (static_cast<std::size_t>(y1) * n + x0) * m_channels;
    const float* d = base + (static_cast<std::size_t>(y1) * n + x1) * m_channels;
    for (int k = 0; k < m_channels; ++k) {
      const float top = a[k] + (b[k] - a[k]) * tx, bottom = c[k] + (d[k] - c[k]) * tx;
      out[k] = top + (bottom - top) * ty;
    }
  }
  /// Mip level for a footprint of `metres` per pixel: round(log2(metres / texel)),
  /// capped to the pyramid; levelByFormula() is the definition. The level is a
  /// non-decreasing step function of `metres`, so it is read off the exact
  /// steps found once at construction: no division on the renderer's path.
  int levelFor(double metres) const {
    int level = 0;
    while (level + 1 < levels() && metres >= m_levelStart[static_cast<std::size_t>(level + 1)]) ++level;
    return level;
  }
  int levelByFormula(double metres) const {
    const double t = metres / m_texel;
    if (t <= 1.4142) return 0;
    return std::min(levels() - 1, std::ilogb(t * 1.4142135623730951));
  }

 private:
  int m_size = 0, m_channels = 0;
  double m_texel = 1;
  float m_min = 0, m_max = 0;
  // All levels in one buffer, level 0 first; per level its start and 2^-level.
  // (Fixed tables, not a vector per level: a lookup is on every pixel's path.)
  static constexpr int kMaxLevels = 32;
  int m_levelCount = 0;
  std::vector<float> m_data;
  std::array<std::size_t, kMaxLevels> m_offset{};
  std::array<double, kMaxLevels> m_scale{};
  std::vector<double> m_levelStart;  // smallest footprint of each level by levelByFormula()
};

}  // namespace digihead
