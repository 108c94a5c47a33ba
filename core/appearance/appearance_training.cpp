#include "appearance/appearance_training.h"

#include <chrono>
#include <memory>
#include <stdexcept>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "appearance/block_features.h"
#include "appearance/block_labels.h"
#include "drive/annotation_store.h"
#include "drive/drive.h"

namespace digihead {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct Featurised {
  cv::Mat features, labels, prior;  // prior: the leave-one-out grid values the frame saw (calibration)
};

Featurised featurise(const cv::Mat& bgr, const cv::Mat& mask, MovementClass cls, const AppearancePrior& prior,
                     const AppearanceOptions& o) {
  if (bgr.size() != mask.size()) throw std::invalid_argument("appearance: frame and mask sizes differ");
  const cv::Mat p = o.usePrior ? prior.valuesWithout(cls, mask) : cv::Mat();
  return {BlockFeatures::compute(bgr, o.block, p, o.features), blockTrainingLabels(mask, o.block), p};
}

AppearanceModel finish(const AppearanceSamples& samples, const AppearancePrior& prior, const AppearanceOptions& o,
                       const JobControl& job, AppearanceTrainingStats* stats, std::size_t frames, Clock::time_point t0) {
  const double featureSeconds = since(t0);
  const auto t1 = Clock::now();
  AppearanceModel m = AppearanceModel::train(samples, prior, o, job);
  if (stats) {
    stats->frames = frames;
    stats->safeOffered = samples.offered(1);
    stats->unsafeOffered = samples.offered(0);
    stats->safeKept = samples.safeCount();
    stats->unsafeKept = samples.unsafeCount();
    stats->featureSeconds = featureSeconds;
    stats->forestSeconds = since(t1);
  }
  return m;
}

}  // namespace

AppearanceModel trainAppearance(const std::vector<AppearanceTrainingFrame>& frames, const AppearanceOptions& o,
                                const JobControl& job, AppearanceTrainingStats* stats,
                                const MovementClassifier::Options& classes) {
  if (frames.empty()) throw std::invalid_argument("appearance: no painted frame to train from");
  const auto t0 = Clock::now();
  AppearancePrior prior(frames.front().mask.size(), o.block, classes, o.priorShrinkFrames);
  for (const auto& f : frames) prior.add(f.cls, f.mask);
  std::vector<Featurised> feats(frames.size());
  tbb::parallel_for(std::size_t{0}, frames.size(), [&](std::size_t i) {
    if (job.stopRequested()) return;
    feats[i] = featurise(frames[i].bgr, frames[i].mask, frames[i].cls, prior, o);
  });
  if (job.stopRequested()) throw JobCancelled{};
  AppearanceSamples samples(o.features.size(), o.capPerLabel, o.forest.seed);
  for (std::size_t i = 0; i < feats.size(); ++i)
    samples.addFrame(feats[i].features, feats[i].labels, static_cast<int>(i), feats[i].prior);
  return finish(samples, prior, o, job, stats, frames.size(), t0);
}

AppearanceModel trainAppearance(const std::vector<AppearanceTrainingDrive>& drives, const AppearanceOptions& o,
                                const JobControl& job, AppearanceTrainingStats* stats,
                                const MovementClassifier::Options& classes) {
  const auto t0 = Clock::now();
  struct Item {
    std::size_t drive;
    AppearanceDriveFrame f;
  };
  std::vector<Item> items;
  std::vector<Drive> opened;
  for (std::size_t d = 0; d < drives.size(); ++d) {
    opened.push_back(Drive::open(drives[d].drive));
    for (const auto& f : drives[d].frames) items.push_back({d, f});
  }
  if (items.empty()) throw std::invalid_argument("appearance: no painted frame to train from");
  std::vector<std::unique_ptr<FrameSource>> sources;
  for (const Drive& d : opened) sources.push_back(d.openFrames());
  const cv::Size size = sources.front()->frameSize();
  for (std::size_t d = 0; d < sources.size(); ++d)
    if (sources[d]->frameSize() != size) throw std::invalid_argument("appearance: training drives differ in frame size");

  // Pass 1: the priors (masks only, small).
  std::vector<cv::Mat> masks(items.size());
  tbb::parallel_for(std::size_t{0}, items.size(), [&](std::size_t i) {
    if (job.stopRequested()) return;
    masks[i] = AnnotationStore(drives[items[i].drive].store).readMask(items[i].f.frame, size);
  });
  if (job.stopRequested()) throw JobCancelled{};
  AppearancePrior prior(size, o.block, classes, o.priorShrinkFrames);
  for (std::size_t i = 0; i < items.size(); ++i) prior.add(items[i].f.cls, masks[i]);

  // Pass 2: frames in ordered chunks (deterministic reservoir order).
  AppearanceSamples samples(o.features.size(), o.capPerLabel, o.forest.seed);
  using Readers = std::vector<std::unique_ptr<FrameSource>>;
  tbb::enumerable_thread_specific<Readers> readers([&] {
    Readers r;
    for (const auto& s : sources) r.push_back(s->clone());
    return r;
  });
  constexpr std::size_t kChunk = 16;
  std::vector<Featurised> feats(kChunk);
  for (std::size_t c0 = 0; c0 < items.size(); c0 += kChunk) {
    const std::size_t c1 = std::min(items.size(), c0 + kChunk);
    tbb::parallel_for(c0, c1, [&](std::size_t i) {
      if (job.stopRequested()) return;
      Readers& r = readers.local();
      const cv::Mat bgr = r[items[i].drive]->read(items[i].f.frame, FrameMode::Color);
      feats[i - c0] = featurise(bgr, masks[i], items[i].f.cls, prior, o);
      masks[i].release();
    });
    if (job.stopRequested()) throw JobCancelled{};
    for (std::size_t i = c0; i < c1; ++i)
      samples.addFrame(feats[i - c0].features, feats[i - c0].labels, static_cast<int>(i), feats[i - c0].prior);
    job.report(c1, items.size() * 2);
  }
  return finish(samples, prior, o, job, stats, items.size(), t0);
}

}  // namespace digihead
