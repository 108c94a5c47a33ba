#include "eval/region_evaluation.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace digihead {

namespace {
double ratio(std::uint64_t a, std::uint64_t b) {
  return b == 0 ? std::numeric_limits<double>::quiet_NaN() : static_cast<double>(a) / static_cast<double>(b);
}
}  // namespace

double RegionScore::completeness() const { return ratio(classified, goldPixels); }
double RegionScore::accuracy() const { return ratio(correct, classified); }
double RegionScore::silentAnnotatedShare() const { return ratio(silentAnnotated, silentPixels); }

RegionScore& RegionScore::operator+=(const RegionScore& o) {
  roiPixels += o.roiPixels;
  goldPixels += o.goldPixels;
  classified += o.classified;
  correct += o.correct;
  silentPixels += o.silentPixels;
  silentAnnotated += o.silentAnnotated;
  return *this;
}

RegionScore evaluateRegions(const cv::Mat& predicted, const cv::Mat& gold, const RegionOfInterest& roi) {
  if (predicted.type() != CV_8UC1 || gold.type() != CV_8UC1) throw std::invalid_argument("region masks must be CV_8UC1");
  if (predicted.size() != gold.size()) throw std::invalid_argument("predicted and gold masks differ in size");
  const cv::Rect r = roi.rect(gold.size());
  RegionScore s;
  for (int y = r.y; y < r.y + r.height; ++y) {
    const unsigned char* p = predicted.ptr<unsigned char>(y);
    const unsigned char* g = gold.ptr<unsigned char>(y);
    for (int x = r.x; x < r.x + r.width; ++x) {
      ++s.roiPixels;
      const bool annotated = p[x] == 1 || p[x] == 2;
      if (g[x] == 1 || g[x] == 2) {
        ++s.goldPixels;
        s.classified += annotated;
        s.correct += annotated && p[x] == g[x];
      } else {
        ++s.silentPixels;
        s.silentAnnotated += annotated;
      }
    }
  }
  return s;
}

}  // namespace digihead
