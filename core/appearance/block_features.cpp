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
    for (int x = 1; x + 1 < g.cols; ++x) at(x, x - 1, x + 1);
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
  // full frame took 50+ ms per frame here.) Sums are integers held in
  // doubles, so they are exact.
  constexpr int kSums = 7;  // L, a, b, grey, grey², gradient, pixel count
  const int stride = cols + 1;
  std::vector<double> integral(static_cast<std::size_t>(kSums) * static_cast<std::size_t>((rows + 1) * stride), 0.0);
  const auto at = [&](int k, int by, int bx) -> double& {
    return integral[(static_cast<std::size_t>(k) * static_cast<std::size_t>(rows + 1) + static_cast<std::size_t>(by)) *
                        static_cast<std::size_t>(stride) + static_cast<std::size_t>(bx)];
  };
  for (int y = 0; y < bgr.rows; ++y) {
    const unsigned char* lab = ch.lab.ptr<unsigned char>(y);
    const unsigned char* grey = ch.grey.ptr<unsigned char>(y);
    const unsigned char* grad = ch.gradient.ptr<unsigned char>(y);
    const int by = y / block + 1;
    for (int bx = 0; bx < cols; ++bx) {
      const int x0 = bx * block, x1 = std::min(bgr.cols, x0 + block);
      long sl = 0, sa = 0, sb = 0, sg = 0, sq = 0, sd = 0;
      for (int x = x0; x < x1; ++x) {
        sl += lab[3 * x];
        sa += lab[3 * x + 1];
        sb += lab[3 * x + 2];
        sg += grey[x];
        sq += grey[x] * grey[x];
        sd += grad[x];
      }
      at(0, by, bx + 1) += static_cast<double>(sl);
      at(1, by, bx + 1) += static_cast<double>(sa);
      at(2, by, bx + 1) += static_cast<double>(sb);
      at(3, by, bx + 1) += static_cast<double>(sg);
      at(4, by, bx + 1) += static_cast<double>(sq);
      at(5, by, bx + 1) += static_cast<double>(sd);
      at(6, by, bx + 1) += x1 - x0;
    }
  }
  for (int k = 0; k < kSums; ++k)
    for (int by = 1; by <= rows; ++by)
      for (int bx = 1; bx <= cols; ++bx) at(k, by, bx) += at(k, by - 1, bx) + at(k, by, bx - 1) - at(k, by - 1, bx - 1);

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
        for (int k = 0; k < kSums; ++k) sum[s][k] = at(k, y1, x1) - at(k, y0, x1) - at(k, y1, x0) + at(k, y0, x0);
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
