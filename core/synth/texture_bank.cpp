#include "synth/texture_bank.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "synth/synth_random.h"

namespace digihead {
namespace {

using Image = std::vector<float>;

void splat(Image& img, int n, int ch, int cx, int cy, double radius, const float* colour, float alpha = 1.f) {
  const int r = static_cast<int>(std::ceil(radius));
  for (int y = -r; y <= r; ++y)
    for (int x = -r; x <= r; ++x) {
      if (x * x + y * y > radius * radius) continue;
      const int xx = ((cx + x) % n + n) % n, yy = ((cy + y) % n + n) % n;
      float* p = &img[(static_cast<std::size_t>(yy) * n + xx) * ch];
      for (int k = 0; k < ch; ++k) p[k] += (colour[k] - p[k]) * alpha;
    }
}

void stroke(Image& img, int n, int ch, double x, double y, double dx, double dy, int len, const float* colour, float alpha) {
  for (int i = 0; i < len; ++i) {
    const int xx = ((static_cast<int>(std::floor(x + dx * i)) % n) + n) % n;
    const int yy = ((static_cast<int>(std::floor(y + dy * i)) % n) + n) % n;
    float* p = &img[(static_cast<std::size_t>(yy) * n + xx) * ch];
    for (int k = 0; k < ch; ++k) p[k] += (colour[k] - p[k]) * alpha;
  }
}

MipTexture makeAsphalt(std::uint64_t seed) {
  const int n = 512;
  Image img(static_cast<std::size_t>(n) * n);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x)
      img[static_cast<std::size_t>(y) * n + x] =
          static_cast<float>(0.78 + 0.4 * (fractalNoise(seed, x / 8.0, y / 8.0, 4, n / 8) - 0.5));
  SynthRandom rng(seed, 1);
  for (int i = 0; i < 26000; ++i) {  // aggregate stones, light and dark
    const float v = static_cast<float>(rng.chance(0.5) ? rng.uniform(1.05, 1.45) : rng.uniform(0.35, 0.65));
    splat(img, n, 1, rng.integer(0, n - 1), rng.integer(0, n - 1), rng.uniform(0.6, 2.2), &v, 0.8f);
  }
  for (int i = 0; i < 6; ++i) {  // hairline cracks
    double x = rng.uniform(0, n), y = rng.uniform(0, n), a = rng.uniform(0, 2 * M_PI);
    const float v = 0.3f;
    for (int k = 0; k < 160; ++k) {
      a += rng.normal(0, 0.25);
      stroke(img, n, 1, x, y, std::cos(a), std::sin(a), 3, &v, 0.7f);
      x += 3 * std::cos(a);
      y += 3 * std::sin(a);
    }
  }
  return MipTexture(n, 1, std::move(img), 0.012);
}

MipTexture makeGrey(std::uint64_t seed, int n, double scale, double contrast, double texel, int octaves = 5) {
  Image img(static_cast<std::size_t>(n) * n);
  const long long period = std::max<long long>(1, static_cast<long long>(n / scale));
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x)
      img[static_cast<std::size_t>(y) * n + x] =
          static_cast<float>(1.0 + contrast * (fractalNoise(seed, x / scale, y / scale, octaves, period) - 0.5) * 2);
  return MipTexture(n, 1, std::move(img), texel);
}

MipTexture makeGrass(std::uint64_t seed) {
  const int n = 512;
  Image img(static_cast<std::size_t>(n) * n * 3);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const double m = fractalNoise(seed, x / 32.0, y / 32.0, 4, n / 32);
      const double dry = fractalNoise(seed + 5, x / 64.0, y / 64.0, 3, n / 64);
      float* p = &img[(static_cast<std::size_t>(y) * n + x) * 3];
      p[0] = static_cast<float>(0.05 + 0.10 * dry);       // B
      p[1] = static_cast<float>(0.16 + 0.12 * m);         // G
      p[2] = static_cast<float>(0.07 + 0.14 * dry);       // R
    }
  SynthRandom rng(seed, 2);
  for (int i = 0; i < 60000; ++i) {
    const double a = rng.uniform(-0.6, 0.6) - M_PI / 2;
    const double g = rng.uniform(0.10, 0.42);
    const float c[3] = {static_cast<float>(g * rng.uniform(0.2, 0.5)), static_cast<float>(g), static_cast<float>(g * rng.uniform(0.4, 0.9))};
    stroke(img, n, 3, rng.uniform(0, n), rng.uniform(0, n), std::cos(a), std::sin(a), rng.integer(3, 9), c, 0.8f);
  }
  for (int i = 0; i < 500; ++i) {  // bare earth and a few flowers
    const bool flower = rng.chance(0.3);
    const float c[3] = {flower ? 0.5f : 0.10f, flower ? 0.55f : 0.17f, flower ? 0.6f : 0.24f};
    splat(img, n, 3, rng.integer(0, n - 1), rng.integer(0, n - 1), flower ? 1.2 : rng.uniform(2, 6), c, 0.9f);
  }
  return MipTexture(n, 3, std::move(img), 0.02);
}

MipTexture makeGravel(std::uint64_t seed) {
  const int n = 256;
  Image img(static_cast<std::size_t>(n) * n * 3);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const double m = fractalNoise(seed, x / 16.0, y / 16.0, 4, n / 16);
      float* p = &img[(static_cast<std::size_t>(y) * n + x) * 3];
      p[0] = static_cast<float>(0.20 + 0.10 * m);
      p[1] = static_cast<float>(0.27 + 0.12 * m);
      p[2] = static_cast<float>(0.32 + 0.14 * m);
    }
  SynthRandom rng(seed, 3);
  for (int i = 0; i < 9000; ++i) {
    const double g = rng.uniform(0.12, 0.6);
    const float c[3] = {static_cast<float>(g * 0.85), static_cast<float>(g * 0.95), static_cast<float>(g)};
    splat(img, n, 3, rng.integer(0, n - 1), rng.integer(0, n - 1), rng.uniform(0.7, 2.5), c, 0.9f);
  }
  return MipTexture(n, 3, std::move(img), 0.015);
}

// Splits an RGBA image into an RGB texture and a grey one (cheaper lookups).
void splitAlpha(const Image& rgba, int n, double texel, MipTexture& rgb, MipTexture& alpha) {
  Image c(static_cast<std::size_t>(n) * n * 3), a(static_cast<std::size_t>(n) * n);
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (int k = 0; k < 3; ++k) c[i * 3 + static_cast<std::size_t>(k)] = rgba[i * 4 + static_cast<std::size_t>(k)];
    a[i] = rgba[i * 4 + 3];
  }
  rgb = MipTexture(n, 3, std::move(c), texel);
  alpha = MipTexture(n, 1, std::move(a), texel);
}

Image makeFoliage(std::uint64_t seed) {
  const int n = 256;
  Image img(static_cast<std::size_t>(n) * n * 4);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      float* p = &img[(static_cast<std::size_t>(y) * n + x) * 4];
      p[0] = 0.02f; p[1] = 0.05f; p[2] = 0.03f;  // deep shadow between leaves
    }
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x)
      img[(static_cast<std::size_t>(y) * n + x) * 4 + 3] = static_cast<float>(fractalNoise(seed, x / 32.0, y / 32.0, 4, n / 32));
  SynthRandom rng(seed, 4);
  for (int i = 0; i < 9000; ++i) {
    const double g = rng.uniform(0.06, 0.30);
    const float c[4] = {static_cast<float>(g * rng.uniform(0.2, 0.45)), static_cast<float>(g),
                        static_cast<float>(g * rng.uniform(0.35, 0.8)), 0};
    const int cx = rng.integer(0, n - 1), cy = rng.integer(0, n - 1);
    const double r = rng.uniform(0.8, 2.6);
    // leave alpha untouched: splat only the colour channels
    const int rr = static_cast<int>(std::ceil(r));
    for (int y = -rr; y <= rr; ++y)
      for (int x = -rr; x <= rr; ++x) {
        if (x * x + y * y > r * r) continue;
        float* p = &img[(static_cast<std::size_t>(((cy + y) % n + n) % n) * n + ((cx + x) % n + n) % n) * 4];
        for (int k = 0; k < 3; ++k) p[k] = c[k];
      }
  }
  return img;
}

Image makeTallGrass(std::uint64_t seed) {
  const int n = 256;
  Image img(static_cast<std::size_t>(n) * n * 4, 0.f);
  for (std::size_t i = 0; i < img.size(); i += 4) {
    img[i] = 0.03f; img[i + 1] = 0.07f; img[i + 2] = 0.05f; img[i + 3] = 0.f;
  }
  SynthRandom rng(seed, 5);
  for (int i = 0; i < 5000; ++i) {
    const double a = -M_PI / 2 + rng.normal(0, 0.12);
    const double g = rng.uniform(0.12, 0.5);
    const float c[4] = {static_cast<float>(g * rng.uniform(0.15, 0.4)), static_cast<float>(g),
                        static_cast<float>(g * rng.uniform(0.5, 1.0)), 1.f};
    stroke(img, n, 4, rng.uniform(0, n), rng.uniform(0, n), std::cos(a), std::sin(a), rng.integer(20, 70), c, 0.9f);
  }
  return img;
}

MipTexture makeClouds(std::uint64_t seed) {
  const int n = 512;
  Image img(static_cast<std::size_t>(n) * n);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const double v = fractalNoise(seed, x / 32.0, y / 16.0, 5, n / 32);
      img[static_cast<std::size_t>(y) * n + x] = static_cast<float>(std::clamp((v - 0.48) * 3.0, 0.0, 1.0));
    }
  return MipTexture(n, 1, std::move(img), 2 * M_PI / n);
}

}  // namespace

TextureBank TextureBank::generate(std::uint64_t seed) {
  TextureBank t;
  t.asphalt = makeAsphalt(hashSeed(seed, 11));
  t.stains = makeGrey(hashSeed(seed, 12), 256, 16, 0.22, 0.35);
  t.grass = makeGrass(hashSeed(seed, 13));
  t.gravel = makeGravel(hashSeed(seed, 14));
  splitAlpha(makeFoliage(hashSeed(seed, 15)), 256, 0.035, t.foliage, t.foliageAlpha);
  splitAlpha(makeTallGrass(hashSeed(seed, 16)), 256, 0.012, t.tallGrass, t.tallGrassAlpha);
  t.wall = makeGrey(hashSeed(seed, 17), 256, 4, 0.12, 0.02, 4);
  t.dapple = makeGrey(hashSeed(seed, 18), 256, 8, 1.0, 0.12, 3);
  t.clouds = makeClouds(hashSeed(seed, 19));
  return t;
}

}  // namespace digihead
