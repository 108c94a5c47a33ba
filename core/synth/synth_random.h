#pragma once

#include <cmath>
#include <cstdint>

namespace digihead {

/// SplitMix64 finaliser: a good 64-bit mixing function, used to derive
/// independent seeds from (seed, stream, index) so that every frame (and
/// every purpose within a frame) has its own random stream. Nothing in the
/// generator shares a random stream across threads; output therefore does
/// not depend on how frames are scheduled.
inline std::uint64_t mixBits(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}
inline std::uint64_t hashSeed(std::uint64_t a, std::uint64_t b) { return mixBits(a ^ mixBits(b + 0x632be59bd9b4e019ULL)); }
inline std::uint64_t hashSeed(std::uint64_t a, std::uint64_t b, std::uint64_t c) { return hashSeed(hashSeed(a, b), c); }

/// A small, portable random stream (SplitMix64). The standard library's
/// distributions are implementation-defined, so uniform and normal variates
/// are computed here from the raw bits: the same seed gives the same drive on
/// every standard library.
class SynthRandom {
 public:
  explicit SynthRandom(std::uint64_t seed) : m_state(mixBits(seed)) {}
  SynthRandom(std::uint64_t seed, std::uint64_t stream, std::uint64_t index = 0)
      : m_state(hashSeed(seed, stream, index)) {}

  std::uint64_t next() {
    m_state += 0x9e3779b97f4a7c15ULL;
    std::uint64_t z = m_state;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Integer in [lo, hi] inclusive.
  int integer(int lo, int hi) { return lo + static_cast<int>(uniform() * (hi - lo + 1)); }
  bool chance(double p) { return uniform() < p; }
  /// Standard normal (Box–Muller, one value per call).
  double normal() {
    const double u1 = 1.0 - uniform();  // (0, 1]
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }
  double normal(double mean, double sigma) { return mean + sigma * normal(); }

 private:
  std::uint64_t m_state;
};

/// Lattice value noise in [0, 1), periodic with period `period` lattice cells
/// (period ≤ 0: not periodic), smoothly interpolated. For texture synthesis.
inline double latticeValue(std::uint64_t seed, long long ix, long long iy) {
  return static_cast<double>(hashSeed(seed, static_cast<std::uint64_t>(ix) * 0x9E3779B1ULL ^ static_cast<std::uint64_t>(iy)) >> 11) *
         0x1.0p-53;
}
inline double valueNoise(std::uint64_t seed, double x, double y, long long period = 0) {
  const double fx = std::floor(x), fy = std::floor(y);
  long long x0 = static_cast<long long>(fx), y0 = static_cast<long long>(fy);
  long long x1 = x0 + 1, y1 = y0 + 1;
  if (period > 0) {
    auto wrap = [period](long long v) { return ((v % period) + period) % period; };
    x0 = wrap(x0); x1 = wrap(x1); y0 = wrap(y0); y1 = wrap(y1);
  }
  double tx = x - fx, ty = y - fy;
  tx = tx * tx * (3 - 2 * tx);
  ty = ty * ty * (3 - 2 * ty);
  const double a = latticeValue(seed, x0, y0), b = latticeValue(seed, x1, y0);
  const double c = latticeValue(seed, x0, y1), d = latticeValue(seed, x1, y1);
  return (a + (b - a) * tx) + ((c + (d - c) * tx) - (a + (b - a) * tx)) * ty;
}
/// Fractal sum of `octaves` value-noise layers, result roughly in [0, 1).
inline double fractalNoise(std::uint64_t seed, double x, double y, int octaves, long long period = 0) {
  double sum = 0, amp = 0.5, norm = 0;
  for (int o = 0; o < octaves; ++o) {
    sum += amp * valueNoise(seed + static_cast<std::uint64_t>(o) * 7919, x, y, period);
    norm += amp;
    x *= 2; y *= 2; amp *= 0.5;
    if (period > 0) period *= 2;
  }
  return sum / norm;
}
/// 1-D smooth noise in [0, 1) (for profiles along a road or an azimuth).
inline double valueNoise1(std::uint64_t seed, double x, long long period = 0) { return valueNoise(seed, x, 0.5, period); }

}  // namespace digihead
