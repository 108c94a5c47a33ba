#include "interop/coco_rle.h"

#include <stdexcept>

#include <opencv2/core.hpp>

namespace digihead {

CocoRle encodeCocoRleTransposed(const cv::Mat& maskT, unsigned char value) {
  CV_Assert(maskT.type() == CV_8UC1);
  CocoRle rle;
  rle.height = maskT.cols;
  rle.width = maskT.rows;
  bool inside = false;  // the first run counts 0s
  std::uint32_t run = 0;
  for (int r = 0; r < maskT.rows; ++r) {
    const unsigned char* p = maskT.ptr<unsigned char>(r);
    for (int c = 0; c < maskT.cols; ++c) {
      if ((p[c] == value) != inside) {
        rle.counts.push_back(run);
        run = 0;
        inside = !inside;
      }
      ++run;
    }
  }
  rle.counts.push_back(run);
  return rle;
}

CocoRle encodeCocoRle(const cv::Mat& mask, unsigned char value) {
  CV_Assert(mask.type() == CV_8UC1);
  cv::Mat t;
  cv::transpose(mask, t);
  return encodeCocoRleTransposed(t, value);
}

cv::Mat decodeCocoRle(const CocoRle& rle) {
  if (rle.height < 0 || rle.width < 0) throw std::invalid_argument("RLE size is negative");
  const std::uint64_t total = static_cast<std::uint64_t>(rle.height) * static_cast<std::uint64_t>(rle.width);
  std::uint64_t sum = 0;
  for (std::uint32_t c : rle.counts) sum += c;
  if (sum != total)
    throw std::invalid_argument("RLE counts sum to " + std::to_string(sum) + ", not height × width = " + std::to_string(total));
  // Fill the transposed mask row-major (= the mask column-major), then turn it.
  cv::Mat t(rle.width, rle.height, CV_8UC1, cv::Scalar(0));
  unsigned char* p = t.ptr<unsigned char>(0);  // continuous: freshly allocated
  std::uint64_t at = 0;
  bool inside = false;
  for (std::uint32_t c : rle.counts) {
    if (inside) std::fill(p + at, p + at + c, static_cast<unsigned char>(1));
    at += c;
    inside = !inside;
  }
  cv::Mat mask;
  cv::transpose(t, mask);
  return mask;
}

std::string cocoRleToString(const std::vector<std::uint32_t>& counts) {
  std::string s;
  s.reserve(counts.size() * 2);
  for (std::size_t i = 0; i < counts.size(); ++i) {
    long long x = counts[i];
    if (i > 2) x -= counts[i - 2];
    bool more = true;
    while (more) {
      long long c = x & 0x1f;
      x >>= 5;  // arithmetic shift: a negative difference keeps its sign bits
      more = (c & 0x10) ? x != -1 : x != 0;
      if (more) c |= 0x20;
      s.push_back(static_cast<char>(c + 48));
    }
  }
  return s;
}

std::vector<std::uint32_t> cocoRleFromString(std::string_view text) {
  std::vector<std::uint32_t> counts;
  std::size_t p = 0;
  while (p < text.size()) {
    long long x = 0;
    int k = 0;
    bool more = true;
    while (more) {
      if (p >= text.size()) throw std::invalid_argument("RLE string ends inside a count (character " + std::to_string(p) + ")");
      const int c = static_cast<unsigned char>(text[p]) - 48;
      if (c < 0 || c > 0x3f)
        throw std::invalid_argument("RLE string has '" + std::string(1, text[p]) + "' at character " + std::to_string(p) +
                                    " (only '0' to 'o' occur)");
      if (k >= 12) throw std::invalid_argument("RLE count too long at character " + std::to_string(p));
      x |= static_cast<long long>(c & 0x1f) << (5 * k);
      more = (c & 0x20) != 0;
      ++p;
      ++k;
      if (!more && (c & 0x10)) x -= 1LL << (5 * k);  // sign-extend
    }
    if (counts.size() > 2) x += counts[counts.size() - 2];
    if (x < 0 || x > 0xffffffffLL)
      throw std::invalid_argument("RLE count " + std::to_string(counts.size()) + " decodes to " + std::to_string(x));
    counts.push_back(static_cast<std::uint32_t>(x));
  }
  return counts;
}

}  // namespace digihead
