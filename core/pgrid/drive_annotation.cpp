#include "pgrid/drive_annotation.h"

#include <chrono>
#include <cstdio>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/global_control.h>

#include "common/parallel_items.h"
#include "drive/atomic_file.h"
#include "drive/frame_file_name.h"

namespace fs = std::filesystem;

namespace digihead {

cv::Mat regionOverlay(const cv::Mat& bgr, const cv::Mat& labels) {
  cv::Mat tint(bgr.size(), CV_8UC3, cv::Scalar(0, 0, 0));
  tint.setTo(cv::Scalar(255, 0, 0), labels == 1);
  tint.setTo(cv::Scalar(0, 0, 255), labels == 2);
  cv::Mat blended;
  cv::addWeighted(bgr, 0.6, tint, 0.4, 0, blended);
  bgr.copyTo(blended, labels == 0);
  return blended;
}

std::vector<unsigned char> encodeRegionOverlay(const cv::Mat& bgr, const cv::Mat& labels) {
  std::vector<unsigned char> jpg;
  cv::imencode(".jpg", regionOverlay(bgr, labels), jpg, {cv::IMWRITE_JPEG_QUALITY, 85});
  return jpg;
}

DriveAnnotationResult annotateDrive(const Drive& drive, const PGridSet& set, const FrameShifts& shifts, const fs::path& out,
                                    const DriveAnnotationOptions& options, const JobControl& job) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::unique_ptr<FrameSource> source = drive.openFrames();
  const cv::Size size = source->frameSize();
  if (set.empty()) throw std::invalid_argument("the grid set is empty: no hand-annotated frame with a class to build it from");
  if (set.size() != size)
    throw std::invalid_argument("the grids are " + std::to_string(set.size().width) + "x" + std::to_string(set.size().height) +
                                " but the drive's frames are " + std::to_string(size.width) + "x" + std::to_string(size.height));
  const ThresholdRule rule(options.threshold);
  const CellLayout layout{size, options.cell};
  const MovementClassifier& classifier = set.classifier();
  const int nc = classifier.classCount();

  // Each class's mask (and confidence image) is encoded once.
  std::vector<std::vector<unsigned char>> maskPng(static_cast<std::size_t>(nc)), confPng(static_cast<std::size_t>(nc));
  std::vector<cv::Mat> labels(static_cast<std::size_t>(nc));
  for (int i = 0; i < nc; ++i) {
    const auto cells = set.effectiveCells(classifier.fromIndex(i), options.cell);
    labels[static_cast<std::size_t>(i)] = expandCells(classifyCells(cells, layout, rule, options.weights), layout);
    cv::imencode(".png", labels[static_cast<std::size_t>(i)], maskPng[static_cast<std::size_t>(i)],
                 {cv::IMWRITE_PNG_COMPRESSION, options.pngCompression});
    if (options.confidence)
      cv::imencode(".png", expandCells(confidenceImage(cellValues(cells, layout, options.weights)), layout),
                   confPng[static_cast<std::size_t>(i)], {cv::IMWRITE_PNG_COMPRESSION, options.pngCompression});
  }
  fs::create_directories(out / "regions");
  if (options.confidence) fs::create_directories(out / "confidence");
  if (options.overlay) fs::create_directories(out / "overlay");

  std::vector<int> frames = source->presentFrames();
  std::erase_if(frames, [&](int f) { return f < options.rangeBegin || f >= options.rangeEnd; });
  DriveAnnotationResult result;
  result.frames = frames.size();
  std::vector<int> classIndex(frames.size());
  for (std::size_t k = 0; k < frames.size(); ++k) {
    auto it = shifts.find(frames[k]);
    MovementClass c = 0;
    if (it == shifts.end()) ++result.framesWithoutClass;
    else c = classifier.classify(it->second, size.width);
    classIndex[k] = classifier.index(c);
    ++result.framesPerClass[c];
  }

  std::optional<tbb::global_control> limit;
  if (options.workers > 0) limit.emplace(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(options.workers));
  // Frame readers for the overlays, one per worker thread.
  tbb::enumerable_thread_specific<std::unique_ptr<FrameSource>> readers([&] { return source->clone(); });
  forEachItemInParallel(frames.size(), job, [&](std::size_t k) {
    const std::size_t ci = static_cast<std::size_t>(classIndex[k]);
    // Regenerable bulk output: no fsync per file (it capped throughput at
    // ~150 frames/s), one flush when the run is complete.
    const auto deferred = WriteDurability::Deferred;
    writeFileAtomically(out / "regions" / frameFileName(frames[k], "png"), maskPng[ci], deferred);
    if (options.confidence) writeFileAtomically(out / "confidence" / frameFileName(frames[k], "png"), confPng[ci], deferred);
    if (options.overlay) {
      FrameSource& reader = *readers.local();
      cv::Mat img = options.unreadable ? options.unreadable->read(reader, frames[k], FrameMode::Color)
                                       : reader.read(frames[k], FrameMode::Color);
      if (img.empty()) return;  // unreadable and skipped: the mask is written, the preview is not
      writeFileAtomically(out / "overlay" / frameFileName(frames[k], "jpg"), encodeRegionOverlay(img, labels[ci]), deferred);
    }
  }, 64);
  syncOutputs(out);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace digihead
