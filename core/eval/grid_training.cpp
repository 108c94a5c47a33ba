#include "eval/grid_training.h"

#include <algorithm>

#include <tbb/combinable.h>

#include "common/parallel_items.h"
#include "drive/annotation_store.h"
#include "eval/sweep.h"
#include "pgrid/frame_subsample.h"

namespace digihead {

GridTrainingResult trainPGridSet(const std::vector<GridTrainingDrive>& drives, const GridTrainingOptions& options,
                                 const JobControl& job) {
  const MovementClassifier classifier(options.classes);
  struct Item {
    std::size_t drive;
    int frame;
    MovementClass cls;
  };
  std::vector<Item> items;
  GridTrainingResult result{PGridSet(options.classes), 0, 0, {}};
  std::optional<cv::Size> size;
  for (std::size_t d = 0; d < drives.size(); ++d) {
    const AnnotationStore store(drives[d].store);
    const std::vector<int> frames = store.maskFrames();
    if (frames.empty()) continue;
    if (!size) size = store.readMask(frames.front()).size();
    std::size_t missing = 0;
    for (const ClassifiedFrame& f :
         classifyFrames(frames, drives[d].classShifts, drives[d].fallbackShifts, classifier, size->width, &missing))
      items.push_back({d, f.frame, f.cls});
    result.framesWithoutClass += missing;
  }
  std::map<MovementClass, std::vector<std::size_t>> byClass;
  for (std::size_t i = 0; i < items.size(); ++i) byClass[items[i].cls].push_back(i);
  std::vector<std::size_t> chosen;
  for (const auto& [c, v] : subsampleByClass(byClass, options.subsample, options.seed)) {
    chosen.insert(chosen.end(), v.begin(), v.end());
    result.framesPerClass[c] = v.size();
  }
  std::sort(chosen.begin(), chosen.end());
  result.framesUsed = chosen.size();

  // Each worker accumulates its own per-class grids; they are merged at the end.
  const std::size_t nc = static_cast<std::size_t>(classifier.classCount());
  tbb::combinable<std::vector<ProbabilityGrid>> local([nc] { return std::vector<ProbabilityGrid>(nc); });
  forEachItemInParallel(chosen.size(), job, [&](std::size_t k) {
    const Item& it = items[chosen[k]];
    const cv::Mat mask = AnnotationStore(drives[it.drive].store).readMask(it.frame, *size);
    local.local()[static_cast<std::size_t>(classifier.index(it.cls))].add(mask);
  });
  local.combine_each([&](const std::vector<ProbabilityGrid>& grids) {
    for (std::size_t c = 0; c < nc; ++c) result.set.addGrid(classifier.fromIndex(static_cast<int>(c)), grids[c]);
  });

  std::uint32_t k = 0;
  if (options.mode == GridMode::Shrink && !chosen.empty()) {
    SweepOptions so;
    so.cell = options.cell;
    so.roi = options.roi;
    so.weights = options.weights;
    so.classes = options.classes;
    const SweepData data = SweepData::load(drives, {}, so, job);
    // SweepData lists the same classified frames in the same order as `items`.
    const SweepEvaluator ev(data, so);
    k = ev.chooseShrinkFrames(chosen);
  }
  result.set.setMode(options.mode, k);
  return result;
}

}  // namespace digihead
