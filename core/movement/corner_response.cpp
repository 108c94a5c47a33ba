#include "movement/corner_response.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace digihead {
namespace {

// BORDER_REFLECT_101 for at most one step outside [0, n).
inline int reflect(int i, int n) { return i < 0 ? 1 : i >= n ? n - 2 : i; }

}  // namespace

float minEigenvalueResponse(const cv::Mat& grey, cv::Mat& eig) {
  if (grey.type() != CV_8UC1 || grey.rows < 2 || grey.cols < 2)
    throw std::invalid_argument("minEigenvalueResponse: needs an 8-bit greyscale image of at least 2x2");
  const int W = grey.cols, H = grey.rows;
  const std::size_t w = static_cast<std::size_t>(W);
  eig.create(H, W, CV_32FC1);
  // Integers held in floats, so that the loops vectorise: pixels, gradients
  // (|g| ≤ 4·255), their products and 3×3 sums (≤ 9·1020² < 2²⁴) are all exact.
  std::vector<float> pad(3 * (w + 2));  // rows r−1, r, r+1 (slots mod 3), one reflected column either side
  std::vector<float> sums(9 * w);       // ring (slots mod 3): row sums over x−1 … x+1 of gx², gx·gy, gy²
  std::vector<float> gx(w + 2), gy(w + 2);
  // OpenCV's scale for an 8-bit image, 3×3 Sobel and 3×3 block, on both
  // gradients: the covariance scales by its square.
  constexpr double kScale = 1.0 / (4.0 * 3.0 * 255.0);
  constexpr double kCovScale = kScale * kScale;

  auto padRow = [&](int r) { return pad.data() + static_cast<std::size_t>(((r % 3) + 3) % 3) * (w + 2); };
  auto sumRow = [&](int r) { return sums.data() + static_cast<std::size_t>(reflect(r, H) % 3) * 3 * w; };
  auto loadRow = [&](int r) {
    const unsigned char* p = grey.ptr<unsigned char>(reflect(r, H));
    float* d = padRow(r);
    for (int x = 0; x < W; ++x) d[x + 1] = p[x];
    d[0] = p[1];
    d[W + 1] = p[W - 2];
  };
  // Row r's products, summed over x−1 … x+1 (reflected), into its ring slot.
  auto productRow = [&](int r) {
    const float* a = padRow(r - 1);
    const float* b = padRow(r);
    const float* c = padRow(r + 1);
    for (int x = 1; x <= W; ++x) {
      gx[static_cast<std::size_t>(x)] = (a[x + 1] - a[x - 1]) + 2 * (b[x + 1] - b[x - 1]) + (c[x + 1] - c[x - 1]);
      gy[static_cast<std::size_t>(x)] = (c[x - 1] + 2 * c[x] + c[x + 1]) - (a[x - 1] + 2 * a[x] + a[x + 1]);
    }
    gx[0] = gx[2];
    gy[0] = gy[2];
    gx[w + 1] = gx[w - 1];
    gy[w + 1] = gy[w - 1];
    float* sxx = sums.data() + static_cast<std::size_t>(r % 3) * 3 * w;
    float* sxy = sxx + w;
    float* syy = sxy + w;
    const float* x0 = gx.data();
    const float* y0 = gy.data();
    for (std::size_t x = 0; x < w; ++x) {
      sxx[x] = x0[x] * x0[x] + x0[x + 1] * x0[x + 1] + x0[x + 2] * x0[x + 2];
      sxy[x] = x0[x] * y0[x] + x0[x + 1] * y0[x + 1] + x0[x + 2] * y0[x + 2];
      syy[x] = y0[x] * y0[x] + y0[x + 1] * y0[x + 1] + y0[x + 2] * y0[x + 2];
    }
  };

  loadRow(-1);
  loadRow(0);
  loadRow(1);
  productRow(0);
  float lanes[4] = {0, 0, 0, 0};
  for (int r = 0; r < H; ++r) {
    if (r + 1 < H) {
      loadRow(r + 2);  // slot of row r−1, no longer needed
      productRow(r + 1);
    }
    // Rows −1 and H of the products are rows 1 and H−2 (reflected).
    const float* p0 = sumRow(r - 1);
    const float* p1 = sumRow(r);
    const float* p2 = sumRow(r + 1);
    float* out = eig.ptr<float>(r);
    for (std::size_t x = 0; x < w; ++x) {
      const double A = p0[x] + p1[x] + p2[x];
      const double B = p0[x + w] + p1[x + w] + p2[x + w];
      const double C = p0[x + 2 * w] + p1[x + 2 * w] + p2[x + 2 * w];
      // In doubles the cancellation of λmin = (A+C)/2 − √(((A−C)/2)² + B²)
      // costs ~1e-16 of λmax, far below the float result's precision.
      const double h = 0.5 * (A - C);
      out[x] = static_cast<float>((0.5 * (A + C) - std::sqrt(h * h + B * B)) * kCovScale);
    }
    // Four running maxima, so that the loop vectorises.
    std::size_t x = 0;
    for (; x + 4 <= w; x += 4)
      for (std::size_t k = 0; k < 4; ++k) lanes[k] = out[x + k] > lanes[k] ? out[x + k] : lanes[k];
    for (; x < w; ++x) lanes[0] = std::max(lanes[0], out[x]);
  }
  return std::max(std::max(lanes[0], lanes[1]), std::max(lanes[2], lanes[3]));
}

}  // namespace digihead
