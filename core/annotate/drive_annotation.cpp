#include "annotate/drive_annotation.h"

#include <atomic>
#include <chrono>
#include <optional>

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

namespace {

// An annotation and its encoded PNGs.
struct EncodedAnnotation {
  FrameAnnotation annotation;
  std::vector<unsigned char> maskPng, confidencePng;
};

EncodedAnnotation encode(FrameAnnotation a, const std::vector<int>& params) {
  EncodedAnnotation e{std::move(a), {}, {}};
  cv::imencode(".png", e.annotation.mask, e.maskPng, params);
  if (!e.annotation.confidence.empty()) cv::imencode(".png", e.annotation.confidence, e.confidencePng, params);
  return e;
}

}  // namespace

DriveAnnotationResult annotateDrive(const Drive& drive, const FrameAnnotator& annotator, const FrameShifts& shifts,
                                    const fs::path& out, const DriveAnnotationOptions& options, const JobControl& job) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::unique_ptr<FrameSource> source = drive.openFrames();
  const cv::Size size = source->frameSize();
  annotator.checkFrameSize(size);
  const MovementClassifier& classifier = annotator.classifier();

  const std::vector<int> frames = source->presentFrames(options.range);
  DriveAnnotationResult result;
  result.frames = frames.size();
  std::vector<MovementClass> classes(frames.size(), 0);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    if (const auto it = shifts.find(frames[k]); it != shifts.end()) classes[k] = classifier.classify(it->second, size.width);
    else ++result.framesWithoutClass;
    ++result.framesPerClass[classes[k]];
  }

  const std::vector<int> pngParams =
      options.pngCompression >= 0 ? std::vector<int>{cv::IMWRITE_PNG_COMPRESSION, options.pngCompression} : std::vector<int>{};
  // An annotator blind to pixels gives one annotation per class: made and encoded once.
  std::vector<std::optional<EncodedAnnotation>> byClass(static_cast<std::size_t>(classifier.classCount()));
  if (!annotator.readsPixels())
    for (const auto& [c, n] : result.framesPerClass)
      byClass[static_cast<std::size_t>(classifier.index(c))] = encode(annotator.annotate({}, c, options.confidence), pngParams);

  fs::create_directories(out / "regions");
  if (options.confidence) fs::create_directories(out / "confidence");
  if (options.overlay) fs::create_directories(out / "overlay");
  const bool decode = annotator.readsPixels() || options.overlay;
  std::optional<tbb::global_control> limit;
  if (options.workers > 0) limit.emplace(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(options.workers));
  tbb::enumerable_thread_specific<std::unique_ptr<FrameSource>> readers([&] { return source->clone(); });
  std::atomic<std::size_t> unreadable{0};
  forEachItemInParallel(frames.size(), job, [&](std::size_t k) {
    const int frame = frames[k];
    cv::Mat bgr;
    if (decode) {
      FrameSource& reader = *readers.local();
      bgr = options.unreadable ? options.unreadable->read(reader, frame, FrameMode::Color) : reader.read(frame, FrameMode::Color);
      if (bgr.empty()) ++unreadable;  // recorded by the policy
    }
    if (annotator.readsPixels() && bgr.empty()) return;  // nothing to annotate from
    const std::optional<EncodedAnnotation>& shared = byClass[static_cast<std::size_t>(classifier.index(classes[k]))];
    const EncodedAnnotation own = shared ? EncodedAnnotation{} : encode(annotator.annotate(bgr, classes[k], options.confidence), pngParams);
    const EncodedAnnotation& a = shared ? *shared : own;
    // Regenerable bulk output: no fsync per file (it capped throughput at
    // ~150 frames/s), one flush when the run is complete.
    const auto deferred = WriteDurability::Deferred;
    writeFileAtomically(out / "regions" / frameFileName(frame, "png"), a.maskPng, deferred);
    if (options.confidence) writeFileAtomically(out / "confidence" / frameFileName(frame, "png"), a.confidencePng, deferred);
    if (options.overlay && !bgr.empty())  // an unreadable frame gets its mask, not a preview
      writeFileAtomically(out / "overlay" / frameFileName(frame, "jpg"), encodeRegionOverlay(bgr, a.annotation.mask), deferred);
  }, decode ? 1 : 64);  // writing a ready PNG is quick: hand those out in batches
  syncOutputs(out);
  result.framesUnreadable = unreadable;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace digihead
