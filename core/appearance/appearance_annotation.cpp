#include "appearance/appearance_annotation.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <optional>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/global_control.h>

#include "drive/annotation_store.h"
#include "common/parallel_items.h"
#include "drive/atomic_file.h"
#include "drive/frame_file_name.h"
#include "pgrid/drive_annotation.h"

namespace fs = std::filesystem;

namespace digihead {

std::string annotatorName(Annotator a) {
  switch (a) {
    case Annotator::Grid: return "grid";
    case Annotator::Classifier: return "classifier";
    case Annotator::Combined: return "combined";
  }
  return "?";
}

Annotator annotatorFromName(const std::string& name) {
  if (name == "grid") return Annotator::Grid;
  if (name == "classifier") return Annotator::Classifier;
  if (name == "combined") return Annotator::Combined;
  throw std::invalid_argument("unknown annotator '" + name + "' (grid, classifier, combined)");
}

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
                                        const ThresholdRule& rule, Annotator annotator, const cv::Mat& gridValues,
                                        bool confidenceImage) {
  if (annotator == Annotator::Grid) throw std::invalid_argument("the grid annotator is the probability-grid path, not the model's");
  AppearanceFrameAnnotation a;
  a.confidence = model.predict(bgr, cls);
  if (annotator == Annotator::Combined) {
    const cv::Mat grid = gridValues.empty() ? model.prior(cls) : gridValues;
    if (!grid.empty()) {
      if (grid.type() != CV_32FC1 || grid.size() != a.confidence.size())
        throw std::invalid_argument("grid values must be CV_32FC1 of the model's block layout");
      for (int y = 0; y < grid.rows; ++y)
        for (int x = 0; x < grid.cols; ++x) {
          const float g = grid.at<float>(y, x);
          float& c = a.confidence.at<float>(y, x);
          if (std::isfinite(g)) c = 0.5f * (c + g);
        }
    }
  }
  const CellLayout layout{bgr.size(), model.block()};
  a.mask = expandBlocks(classifyConfidence(a.confidence, rule), layout);
  if (!confidenceImage) return a;
  cv::Mat conf8;
  a.confidence.convertTo(conf8, CV_8U, 255.0);  // rounds to nearest, saturates
  a.confidenceImage = expandBlocks(conf8, layout);
  return a;
}

AppearanceDriveResult annotateDriveWithAppearance(const Drive& drive, const AppearanceModel& model, const FrameShifts& shifts,
                                                  const fs::path& out, const AppearanceDriveOptions& options,
                                                  const JobControl& job) {
  const auto t0 = std::chrono::steady_clock::now();
  if (model.empty()) throw std::invalid_argument("the appearance model is not trained");
  const std::unique_ptr<FrameSource> source = drive.openFrames();
  const cv::Size size = source->frameSize();
  if (model.hasPrior() && model.frameSize() != size)
    throw std::invalid_argument("the model was trained on " + std::to_string(model.frameSize().width) + "x" +
                                std::to_string(model.frameSize().height) + " frames but the drive's are " +
                                std::to_string(size.width) + "x" + std::to_string(size.height));
  const ThresholdRule rule(options.threshold);
  const MovementClassifier& classifier = model.classifier();
  const std::vector<int> frames = source->presentFrames();
  AppearanceDriveResult result;
  result.frames = frames.size();
  std::vector<MovementClass> classes(frames.size(), 0);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    auto it = shifts.find(frames[k]);
    if (it == shifts.end()) ++result.framesWithoutClass;
    else classes[k] = classifier.classify(it->second, size.width);
  }
  fs::create_directories(out / "regions");
  if (options.confidence) fs::create_directories(out / "confidence");
  if (options.overlay) fs::create_directories(out / "overlay");

  std::optional<tbb::global_control> limit;
  if (options.workers > 0) limit.emplace(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(options.workers));
  const std::vector<int> pngParams =
      options.pngCompression >= 0 ? std::vector<int>{cv::IMWRITE_PNG_COMPRESSION, options.pngCompression} : std::vector<int>{};
  tbb::enumerable_thread_specific<std::unique_ptr<FrameSource>> readers([&] { return source->clone(); });
  forEachItemInParallel(frames.size(), job, [&](std::size_t k) {
    const cv::Mat bgr = readers.local()->read(frames[k], FrameMode::Color);
    const AppearanceFrameAnnotation a = annotateFrame(model, bgr, classes[k], rule, options.annotator, {}, options.confidence);
    std::vector<unsigned char> png;
    cv::imencode(".png", a.mask, png, pngParams);
    writeFileAtomically(out / "regions" / frameFileName(frames[k], "png"), png, WriteDurability::Deferred);
    if (options.confidence) {
      cv::imencode(".png", a.confidenceImage, png, pngParams);
      writeFileAtomically(out / "confidence" / frameFileName(frames[k], "png"), png, WriteDurability::Deferred);
    }
    if (options.overlay)  // the same preview as annotateDrive's
      writeFileAtomically(out / "overlay" / frameFileName(frames[k], "jpg"), encodeRegionOverlay(bgr, a.mask),
                          WriteDurability::Deferred);
  });
  syncOutputs(out);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace digihead
