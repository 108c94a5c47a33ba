#include "appearance/block_features.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace digihead {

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
  return compute(bgr, block, prior, FeatureSet::classic());
}

void BlockFeatures::orientation(const cv::Mat& grey, cv::Mat& gradX, cv::Mat& gradY) {
  // |Sobel_x| / 4 and |Sobel_y| / 4 (each ≤ 1020, so ≤ 255), borders reflected like channels()'s.
  gradX.create(grey.size(), CV_8UC1);
  gradY.create(grey.size(), CV_8UC1);
  const auto reflect = [](int i, int n) { return n == 1 ? 0 : i < 0 ? -i : i >= n ? 2 * n - 2 - i : i; };
  for (int y = 0; y < grey.rows; ++y) {
    const unsigned char* pm = grey.ptr<unsigned char>(reflect(y - 1, grey.rows));
    const unsigned char* p0 = grey.ptr<unsigned char>(y);
    const unsigned char* pp = grey.ptr<unsigned char>(reflect(y + 1, grey.rows));
    unsigned char* ox = gradX.ptr<unsigned char>(y);
    unsigned char* oy = gradY.ptr<unsigned char>(y);
    for (int x = 0; x < grey.cols; ++x) {
      const int xm = reflect(x - 1, grey.cols), xp = reflect(x + 1, grey.cols);
      const int gx = (pm[xp] + 2 * p0[xp] + pp[xp]) - (pm[xm] + 2 * p0[xm] + pp[xm]);
      const int gy = (pp[xm] + 2 * pp[x] + pp[xp]) - (pm[xm] + 2 * pm[x] + pm[xp]);
      ox[x] = static_cast<unsigned char>((std::abs(gx) + 2) >> 2 > 255 ? 255 : (std::abs(gx) + 2) >> 2);
      oy[x] = static_cast<unsigned char>((std::abs(gy) + 2) >> 2 > 255 ? 255 : (std::abs(gy) + 2) >> 2);
    }
  }
}

cv::Mat BlockFeatures::compute(const cv::Mat& bgr, int block, const cv::Mat& prior, const FeatureSet& set) {
  if (bgr.empty() || bgr.type() != CV_8UC3) throw std::invalid_argument("block features need a CV_8UC3 frame");
  if (block < 1 || block > 64) throw std::invalid_argument("block size must be 1-64");
  if (set.size() == 0) throw std::invalid_argument("block features need a non-empty feature set");
  const CellLayout layout{bgr.size(), block};
  const int rows = layout.rows(), cols = layout.cols();
  if (!prior.empty() && (prior.type() != CV_32FC1 || prior.rows != rows || prior.cols != cols))
    throw std::invalid_argument("prior must be CV_32FC1 of the block layout's size");
  using C = FeatureColumn;
  const bool wantLStd = set.contains(C::LStd0) || set.contains(C::LStd1);
  const bool wantOrientation =
      set.contains(C::GradX0) || set.contains(C::GradY0) || set.contains(C::GradX2) || set.contains(C::GradY2);
  const Channels ch = channels(bgr);
  cv::Mat gradX, gradY;
  if (wantOrientation) orientation(ch.grey, gradX, gradY);

  // Every window is a union of whole blocks (clipped to the frame), so the
  // integral images are taken over per-block sums: one pass over the pixels,
  // then O(1) per window on a (rows+1)×(cols+1) table. (cv::integral over the
  // full frame took 50+ ms per frame here.) Sums are integers — accumulated
  // in 64-bit integers, held in doubles — so they are exact, and any order of
  // summing gives the same bits.
  enum Sum { kL, kA, kB, kGrey, kGrey2, kGrad, kPixels, kL2, kGradX, kGradY, kSums };
  const int stride = cols + 1;
  const std::size_t plane = static_cast<std::size_t>(rows + 1) * static_cast<std::size_t>(stride);
  std::vector<double> integral(static_cast<std::size_t>(kSums) * plane, 0.0);
  // Column sums over one block row (per pixel column), then per block.
  const std::size_t w = static_cast<std::size_t>(bgr.cols);
  std::vector<std::int32_t> colSum(9 * w);
  for (int by = 0; by < rows; ++by) {
    std::fill(colSum.begin(), colSum.end(), 0);
    std::int32_t* cLab = colSum.data();
    std::int32_t* cg = cLab + 3 * w;
    std::int32_t* cq = cg + w;
    std::int32_t* cd = cq + w;
    std::int32_t* cl2 = cd + w;
    std::int32_t* cx = cl2 + w;
    std::int32_t* cy = cx + w;
    const int y0 = by * block, y1 = std::min(bgr.rows, y0 + block);
    for (int y = y0; y < y1; ++y) {
      const unsigned char* lab = ch.lab.ptr<unsigned char>(y);
      addColumnSums(lab, ch.grey.ptr<unsigned char>(y), ch.gradient.ptr<unsigned char>(y), cLab, cg, cq, cd, bgr.cols);
      if (wantLStd)
        for (int x = 0; x < bgr.cols; ++x) cl2[x] += lab[3 * x] * lab[3 * x];
      if (wantOrientation) {
        const unsigned char* gx = gradX.ptr<unsigned char>(y);
        const unsigned char* gy = gradY.ptr<unsigned char>(y);
        for (int x = 0; x < bgr.cols; ++x) {
          cx[x] += gx[x];
          cy[x] += gy[x];
        }
      }
    }
    const std::size_t rowBase = static_cast<std::size_t>(by + 1) * static_cast<std::size_t>(stride);
    for (int bx = 0; bx < cols; ++bx) {
      const int x0 = bx * block, x1 = std::min(bgr.cols, x0 + block);
      std::int64_t s[kSums] = {};
      for (int x = x0; x < x1; ++x) {
        s[kL] += cLab[3 * x];
        s[kA] += cLab[3 * x + 1];
        s[kB] += cLab[3 * x + 2];
        s[kGrey] += cg[x];
        s[kGrey2] += cq[x];
        s[kGrad] += cd[x];
        s[kL2] += cl2[x];
        s[kGradX] += cx[x];
        s[kGradY] += cy[x];
      }
      s[kPixels] = (x1 - x0) * (y1 - y0);
      const std::size_t i = rowBase + static_cast<std::size_t>(bx + 1);
      for (int k = 0; k < kSums; ++k) integral[static_cast<std::size_t>(k) * plane + i] = static_cast<double>(s[k]);
    }
  }
  for (int k = 0; k < kSums; ++k) {
    if ((k == kL2 && !wantLStd) || ((k == kGradX || k == kGradY) && !wantOrientation)) continue;
    double* t = integral.data() + static_cast<std::size_t>(k) * plane;
    for (int by = 1; by <= rows; ++by) {
      double* row = t + static_cast<std::size_t>(by) * static_cast<std::size_t>(stride);
      const double* above = row - stride;
      for (int bx = 1; bx <= cols; ++bx) row[bx] += above[bx] + row[bx - 1] - above[bx - 1];
    }
  }

  // The window radii the set reads (index into kRhos).
  constexpr int kRhos[4] = {0, 1, 2, 6};
  bool wantRho[4] = {false, false, false, false};
  for (C c : set.columns()) switch (c) {
      case C::L0: case C::A0: case C::B0: case C::GreyStd0: case C::Grad0: case C::LStd0: case C::GradX0: case C::GradY0:
        wantRho[0] = true; break;
      case C::L1: case C::A1: case C::B1: case C::Grad1: case C::LStd1: wantRho[1] = true; break;
      case C::L2: case C::A2: case C::B2: case C::GreyStd2: case C::Grad2: case C::GradX2: case C::GradY2:
        wantRho[2] = true; break;
      case C::L6: case C::A6: case C::B6: case C::Grad6: wantRho[3] = true; break;
      default: break;
    }

  const int n = set.size();
  cv::Mat out(rows * cols, n, CV_32FC1);
  const float invW = 1.0f / static_cast<float>(bgr.cols), invH = 1.0f / static_cast<float>(bgr.rows);
  double sum[4][kSums] = {};
  for (int by = 0; by < rows; ++by) {
    for (int bx = 0; bx < cols; ++bx) {
      for (int s = 0; s < 4; ++s) {
        if (!wantRho[s]) continue;
        const int rho = kRhos[s];
        const int x0 = std::max(0, bx - rho), x1 = std::min(cols, bx + rho + 1);
        const int y0 = std::max(0, by - rho), y1 = std::min(rows, by + rho + 1);
        const std::size_t i11 = static_cast<std::size_t>(y1) * static_cast<std::size_t>(stride) + static_cast<std::size_t>(x1);
        const std::size_t i01 = static_cast<std::size_t>(y0) * static_cast<std::size_t>(stride) + static_cast<std::size_t>(x1);
        const std::size_t i10 = static_cast<std::size_t>(y1) * static_cast<std::size_t>(stride) + static_cast<std::size_t>(x0);
        const std::size_t i00 = static_cast<std::size_t>(y0) * static_cast<std::size_t>(stride) + static_cast<std::size_t>(x0);
        for (int k = 0; k < kSums; ++k) {
          const double* t = integral.data() + static_cast<std::size_t>(k) * plane;
          sum[s][k] = t[i11] - t[i01] - t[i10] + t[i00];
        }
      }
      const auto mean = [&](int s, int k) { return static_cast<float>(sum[s][k] / sum[s][kPixels]); };
      const auto stdev = [&](int s, int k, int k2) {
        const double m = sum[s][k] / sum[s][kPixels];
        return static_cast<float>(std::sqrt(std::max(0.0, sum[s][k2] / sum[s][kPixels] - m * m)));
      };
      const cv::Rect r = layout.rect(bx, by);
      const cv::Vec3b centre = ch.lab.at<cv::Vec3b>(r.y + (r.height - 1) / 2, r.x + (r.width - 1) / 2);
      float* f = out.ptr<float>(by * cols + bx);
      for (int j = 0; j < n; ++j) {
        float v = 0;
        switch (set.columns()[static_cast<std::size_t>(j)]) {
          case C::L0: v = mean(0, kL); break;
          case C::A0: v = mean(0, kA); break;
          case C::B0: v = mean(0, kB); break;
          case C::L1: v = mean(1, kL); break;
          case C::A1: v = mean(1, kA); break;
          case C::B1: v = mean(1, kB); break;
          case C::L2: v = mean(2, kL); break;
          case C::A2: v = mean(2, kA); break;
          case C::B2: v = mean(2, kB); break;
          case C::L6: v = mean(3, kL); break;
          case C::A6: v = mean(3, kA); break;
          case C::B6: v = mean(3, kB); break;
          case C::GreyStd0: v = stdev(0, kGrey, kGrey2); break;
          case C::GreyStd2: v = stdev(2, kGrey, kGrey2); break;
          case C::LStd0: v = stdev(0, kL, kL2); break;
          case C::LStd1: v = stdev(1, kL, kL2); break;
          case C::Grad0: v = mean(0, kGrad); break;
          case C::Grad1: v = mean(1, kGrad); break;
          case C::Grad2: v = mean(2, kGrad); break;
          case C::Grad6: v = mean(3, kGrad); break;
          case C::GradX0: v = mean(0, kGradX); break;
          case C::GradY0: v = mean(0, kGradY); break;
          case C::GradX2: v = mean(2, kGradX); break;
          case C::GradY2: v = mean(2, kGradY); break;
          case C::Lc: v = centre[0]; break;
          case C::Ac: v = centre[1]; break;
          case C::Bc: v = centre[2]; break;
          case C::X: v = (static_cast<float>(r.x) + 0.5f * static_cast<float>(r.width - 1)) * invW; break;
          case C::Y: v = (static_cast<float>(r.y) + 0.5f * static_cast<float>(r.height - 1)) * invH; break;
          case C::Prior: {
            const float p = prior.empty() ? 0.5f : prior.at<float>(by, bx);
            v = std::isfinite(p) ? p : 0.5f;
            break;
          }
          case C::Count: break;
        }
        f[j] = v;
      }
    }
  }
  return out;
}

}  // namespace digihead
