#include "appearance/appearance_annotation.h"

#include <cmath>
#include <cstring>
#include <stdexcept>

#include <opencv2/core.hpp>

namespace digihead {

cv::Mat classifyConfidence(const cv::Mat& confidence, const ThresholdRule& rule) {
  if (confidence.type() != CV_32FC1) throw std::invalid_argument("confidence must be CV_32FC1");
  cv::Mat out(confidence.size(), CV_8UC1);
  for (int y = 0; y < confidence.rows; ++y) {
    const float* c = confidence.ptr<float>(y);
    unsigned char* o = out.ptr<unsigned char>(y);
    for (int x = 0; x < confidence.cols; ++x) {
      if (!std::isfinite(c[x])) {
        o[x] = kUnannotated;
        continue;
      }
      const GridWide num = std::llround(std::clamp(static_cast<double>(c[x]), 0.0, 1.0) * ThresholdRule::kScale);
      o[x] = static_cast<unsigned char>(rule.classify(num, 1));
    }
  }
  return out;
}

cv::Mat expandBlocks(const cv::Mat& blocks, const CellLayout& layout) {
  if (blocks.rows != layout.rows() || blocks.cols != layout.cols() || blocks.channels() != 1)
    throw std::invalid_argument("block map does not match the layout");
  cv::Mat out(layout.frame, blocks.type());
  const std::size_t es = blocks.elemSize();
  for (int y = 0; y < out.rows; ++y) {
    unsigned char* o = out.ptr<unsigned char>(y);
    if (y % layout.cell != 0) {
      std::memcpy(o, out.ptr<unsigned char>(y - 1), out.cols * es);
      continue;
    }
    const unsigned char* b = blocks.ptr<unsigned char>(y / layout.cell);
    if (es == 1) {  // masks: a run of each block's byte
      for (int bx = 0; bx < blocks.cols; ++bx) {
        const int x0 = bx * layout.cell;
        std::memset(o + x0, b[bx], static_cast<std::size_t>(std::min(layout.cell, out.cols - x0)));
      }
      continue;
    }
    for (int x = 0; x < out.cols; ++x) std::memcpy(o + static_cast<std::size_t>(x) * es, b + static_cast<std::size_t>(x / layout.cell) * es, es);
  }
  return out;
}

AppearanceFrameAnnotation annotateFrame(const AppearanceModel& model, const cv::Mat& bgr, MovementClass cls,
                                        const ThresholdRule& rule, ConfidenceBlend blend, const cv::Mat& gridValues,
                                        bool confidenceImage) {
  AppearanceFrameAnnotation a;
  if (blend == ConfidenceBlend::MeanWithGrid) a.confidence = model.predictBoth(bgr, cls, gridValues).combined;
  else a.confidence = model.predict(bgr, cls);
  const CellLayout layout{bgr.size(), model.block()};
  a.mask = expandBlocks(classifyConfidence(a.confidence, rule), layout);
  if (!confidenceImage) return a;
  cv::Mat conf8;
  a.confidence.convertTo(conf8, CV_8U, 255.0);  // rounds to nearest, saturates
  a.confidenceImage = expandBlocks(conf8, layout);
  return a;
}

}  // namespace digihead
