#include "appearance/block_features.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace digihead {

const std::array<std::string, BlockFeatures::kCount>& BlockFeatures::names() {
  static const std::array<std::string, kCount> n{"L0", "a0", "b0", "L2", "a2", "b2", "L6", "a6", "b6", "grey_std0",
                                                 "grey_std2", "grad0", "grad2", "grad6", "x", "y", "prior"};
  return n;
}

namespace {

// Gradient energy of pixels 1 … cols−2 of a row (rows above, at, below),
// rounding in integers: v / 8 rounded half to even, as cvRound rounds.
// A function of its own so that __restrict holds and the compiler vectorises it.
void gradientInterior(const unsigned char* __restrict pm, const unsigned char* __restrict p0, const unsigned char* __restrict pp,
                      unsigned char* __restrict out, int cols) {
  for (int x = 1; x < cols - 1; ++x) {
    const int gx = (pm[x + 1] + 2 * p0[x + 1] + pp[x + 1]) - (pm[x - 1] + 2 * p0[x - 1] + pp[x - 1]);
    const int gy = (pp[x - 1] + 2 * pp[x] + pp[x + 1]) - (pm[x - 1] + 2 * pm[x] + pm[x + 1]);
    const int v = std::abs(gx) + std::abs(gy);  // ≤ 2040, so v / 8 ≤ 255
    const int q = v >> 3, r = v & 7;
    out[x] = static_cast<unsigned char>(q + ((r + (q & 1)) > 4 ? 1 : 0));
  }
}

// Adds one pixel row to the per-column sums: L*a*b* interleaved as the
// pixels are (3·cols), then grey, grey² and gradient (cols each).
void addColumnSums(const unsigned char* __restrict lab, const unsigned char* __restrict grey, const unsigned char* __restrict grad,
                   std::int32_t* __restrict cLab, std::int32_t* __restrict cg, std::int32_t* __restrict cq,
                   std::int32_t* __restrict cd, int cols) {
  for (int i = 0; i < 3 * cols; ++i) cLab[i] += lab[i];
  for (int x = 0; x < cols; ++x) {
    cg[x] += grey[x];
    cq[x] += grey[x] * grey[x];
    cd[x] += grad[x];
  }
}

}  // namespace

BlockFeatures::Channels BlockFeatures::channels(const cv::Mat& bgr) {
  Channels c;
  cv::cvtColor(bgr, c.lab, cv::COLOR_BGR2Lab);
  cv::cvtColor(bgr, c.grey, cv::COLOR_BGR2GRAY);
  // 3×3 Sobel magnitude in one pass (OpenCV's Sobel + abs + add + convert took
  // ~25 ms per 640×480 frame here); borders reflect like cv::Sobel's default
  // (BORDER_REFLECT_101), rounding like convertTo (cvRound).
  const cv::Mat& g = c.grey;
  c.gradient.create(g.size(), CV_8UC1);
  const auto reflect = [](int i, int n) { return n == 1 ? 0 : i < 0 ? -i : i >= n ? 2 * n - 2 - i : i; };
  for (int y = 0; y < g.rows; ++y) {
    const unsigned char* pm = g.ptr<unsigned char>(reflect(y - 1, g.rows));
    const unsigned char* p0 = g.ptr<unsigned char>(y);
    const unsigned char* pp = g.ptr<unsigned char>(reflect(y + 1, g.rows));
    unsigned char* out = c.gradient.ptr<unsigned char>(y);
    const auto at = [&](int x, int xm, int xp) {
      const int gx = (pm[xp] + 2 * p0[xp] + pp[xp]) - (pm[xm] + 2 * p0[xm] + pp[xm]);
      const int gy = (pp[xm] + 2 * pp[x] + pp[xp]) - (pm[xm] + 2 * pm[x] + pm[xp]);
      out[x] = cv::saturate_cast<unsigned char>(cvRound((std::abs(gx) + std::abs(gy)) * 0.125));
    };
    at(0, reflect(-1, g.cols), reflect(1, g.cols));
    gradientInterior(pm, p0, pp, out, g.cols);
    if (g.cols > 1) at(g.cols - 1, g.cols - 2, reflect(g.cols, g.cols));
  }
  return c;
}

cv::Rect BlockFeatures::window(const CellLayout& layout, int bx, int by, int rho) {
  const int b = layout.cell;
  const cv::Rect r(bx * b - rho * b, by * b - rho * b, (2 * rho + 1) * b, (2 * rho + 1) * b);
  return r & cv::Rect(0, 0, layout.frame.width, layout.frame.height);
}

cv::Mat BlockFeatures::compute(const cv::Mat& bgr, int block, const cv::Mat& prior) {
  if (bgr.empty() || bgr.type() != CV_8UC3) throw std::invalid_argument("block features need a CV_8UC3 frame");
  if (block < 1 || block > 64) throw std::invalid_argument("block size must be 1-64");
  const CellLayout layout{bgr.size(), block};
  const int rows = layout.rows(), cols = layout.cols();
  if (!prior.empty() && (prior.type() != CV_32FC1 || prior.rows != rows || prior.cols != cols))
    throw std::invalid_argument("prior must be CV_32FC1 of the block layout's size");
  const Channels ch = channels(bgr);

  // Every window is a union of whole blocks (clipped to the frame), so the
  // integral images are taken over per-block sums: one pass over the pixels,
  // then O(1) per window on a (rows+1)×(cols+1) table. (cv::integral over the
  // full frame took 50+ ms per frame here.) Sums are integers — accumulated
  // in 64-bit integers, held in doubles — so they are exact, and any order of
  // summing gives the same bits.
  constexpr int kSums = 7;  // L, a, b, grey, grey², gradient, pixel count
  const int stride = cols + 1;
  const std::size_t plane = static_cast<std::size_t>(rows + 1) * static_cast<std::size_t>(stride);
  std::vector<double> integral(static_cast<std::size_t>(kSums) * plane, 0.0);
  // Column sums over one block row (per pixel column), then per block.
  std::vector<std::int32_t> colSum(static_cast<std::size_t>(6) * static_cast<std::size_t>(bgr.cols));
  for (int by = 0; by < rows; ++by) {
    std::fill(colSum.begin(), colSum.end(), 0);
    std::int32_t* cLab = colSum.data();
    std::int32_t* cg = cLab + 3 * bgr.cols;
    std::int32_t* cq = cg + bgr.cols;
    std::int32_t* cd = cq + bgr.cols;
    const int y0 = by * block, y1 = std::min(bgr.rows, y0 + block);
    for (int y = y0; y < y1; ++y)
      addColumnSums(ch.lab.ptr<unsigned char>(y), ch.grey.ptr<unsigned char>(y), ch.gradient.ptr<unsigned char>(y), cLab, cg, cq,
                    cd, bgr.cols);
    const std::size_t rowBase = static_cast<std::size_t>(by + 1) * static_cast<std::size_t>(stride);
    for (int bx = 0; bx < cols; ++bx) {
      const int x0 = bx * block, x1 = std::min(bgr.cols, x0 + block);
      std::int64_t s[6] = {0, 0, 0, 0, 0, 0};
      for (int x = x0; x < x1; ++x) {
        s[0] += cLab[3 * x];
        s[1] += cLab[3 * x + 1];
        s[2] += cLab[3 * x + 2];
        s[3] += cg[x];
        s[4] += cq[x];
        s[5] += cd[x];
      }
      const std::size_t i = rowBase + static_cast<std::size_t>(bx + 1);
      for (int k = 0; k < 6; ++k) integral[static_cast<std::size_t>(k) * plane + i] = static_cast<double>(s[k]);
      integral[6 * plane + i] = static_cast<double>((x1 - x0) * (y1 - y0));
    }
  }
  for (int k = 0; k < kSums; ++k) {
    double* t = integral.data() + static_cast<std::size_t>(k) * plane;
    for (int by = 1; by <= rows; ++by) {
      double* row = t + static_cast<std::size_t>(by) * static_cast<std::size_t>(stride);
      const double* above = row - stride;
      for (int bx = 1; bx <= cols; ++bx) row[bx] += above[bx] + row[bx - 1] - above[bx - 1];
    }
  }

  cv::Mat out(rows * cols, kCount, CV_32FC1);
  const float invW = 1.0f / static_cast<float>(bgr.cols), invH = 1.0f / static_cast<float>(bgr.rows);
  for (int by = 0; by < rows; ++by) {
    for (int bx = 0; bx < cols; ++bx) {
      float* f = out.ptr<float>(by * cols + bx);
      const int rhos[3] = {0, 2, 6};
      double sum[3][kSums];
      for (int s = 0; s < 3; ++s) {
        const int x0 = std::max(0, bx - rhos[s]), x1 = std::min(cols, bx + rhos[s] + 1);
        const int y0 = std::max(0, by - rhos[s]), y1 = std::min(rows, by + rhos[s] + 1);
        const std::size_t i11 = static_cast<std::size_t>(y1) * static_cast<std::size_t>(stride) + static_cast<std::size_t>(x1);
        const std::size_t i01 = static_cast<std::size_t>(y0) * static_cast<std::size_t>(stride) + static_cast<std::size_t>(x1);
        const std::size_t i10 = static_cast<std::size_t>(y1) * static_cast<std::size_t>(stride) + static_cast<std::size_t>(x0);
        const std::size_t i00 = static_cast<std::size_t>(y0) * static_cast<std::size_t>(stride) + static_cast<std::size_t>(x0);
        for (int k = 0; k < kSums; ++k) {
          const double* t = integral.data() + static_cast<std::size_t>(k) * plane;
          sum[s][k] = t[i11] - t[i01] - t[i10] + t[i00];
        }
        const double n = sum[s][6];
        for (int c = 0; c < 3; ++c) f[3 * s + c] = static_cast<float>(sum[s][c] / n);
        f[11 + s] = static_cast<float>(sum[s][5] / n);
      }
      for (int s = 0; s < 2; ++s) {
        const double n = sum[s][6], mean = sum[s][3] / n;
        f[9 + s] = static_cast<float>(std::sqrt(std::max(0.0, sum[s][4] / n - mean * mean)));
      }
      const cv::Rect r = layout.rect(bx, by);
      f[14] = (static_cast<float>(r.x) + 0.5f * static_cast<float>(r.width - 1)) * invW;
      f[15] = (static_cast<float>(r.y) + 0.5f * static_cast<float>(r.height - 1)) * invH;
      const float p = prior.empty() ? 0.5f : prior.at<float>(by, bx);
      f[16] = std::isfinite(p) ? p : 0.5f;
    }
  }
  return out;
}

}  // namespace digihead
