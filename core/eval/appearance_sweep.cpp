#include "eval/appearance_sweep.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <optional>
#include <stdexcept>
#include <tuple>

#include "eval/appearance_evaluation.h"
#include "eval/sweep_drives.h"

namespace digihead {

SweepResult runAppearanceSweep(const SweepData& data, const std::vector<SweepTrainDrive>& train,
                               const std::vector<SweepTestDrive>& test, const SweepOptions& options,
                               const AppearanceSweepOptions& appearance, const JobControl& job) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<Annotator> annotators;
  for (Annotator a : appearance.annotators)
    if (a != Annotator::Grid && std::find(annotators.begin(), annotators.end(), a) == annotators.end()) annotators.push_back(a);
  const AppearanceModel* fixed = appearance.model;
  if (fixed) {
    if (fixed->empty()) throw std::invalid_argument("the appearance model is not trained");
    if (fixed->block() != options.cell)
      throw std::invalid_argument("the model's block size (" + std::to_string(fixed->block()) + " px) differs from the sweep's cell size (" +
                                  std::to_string(options.cell) + " px)");
    if (fixed->hasPrior() && fixed->frameSize() != data.frameSize())
      throw std::invalid_argument("the model was trained on " + std::to_string(fixed->frameSize().width) + "x" +
                                  std::to_string(fixed->frameSize().height) + " frames but the drives' are " +
                                  std::to_string(data.frameSize().width) + "x" + std::to_string(data.frameSize().height));
  } else if (!annotators.empty() && appearance.appearance.block != options.cell) {
    throw std::invalid_argument("the sweep cell size and the appearance block size must agree");
  }

  SweepResult result = runSweep(data, options, job);
  if (annotators.empty()) return result;

  const bool overlap = data.overlap();
  const std::vector<std::string> protocols = fixed ? (overlap ? std::vector<std::string>{"thesis", "honest"}
                                                              : std::vector<std::string>{"thesis"})
                                                   : std::vector<std::string>{overlap ? "honest" : "thesis"};
  std::vector<ThresholdRule> rules;
  for (double t : options.thresholds) rules.emplace_back(t);
  std::optional<AppearanceScores> all;  // the fixed model's scores of every test frame (positions = indices)
  if (fixed) {
    std::vector<std::size_t> every(data.testFrames().size());
    for (std::size_t k = 0; k < every.size(); ++k) every[k] = k;
    all = scoreAppearanceBlocks(*fixed, data, test, every, options.roi, job);
  }

  const SweepEvaluator ev(data, options);
  // Keyed by (annotator, protocol, subsample index, threshold/level index); NaNs (n/a) left out.
  using Key = std::tuple<std::size_t, std::size_t, std::size_t, std::size_t>;
  std::map<Key, std::vector<double>> acc, comp, silent, eqc;
  const auto add = [](std::vector<double>& v, double x) {
    if (!std::isnan(x)) v.push_back(x);
  };
  const std::size_t total = options.subsamples.size() * static_cast<std::size_t>(options.repeats);
  std::size_t done = 0;
  for (std::size_t si = 0; si < options.subsamples.size(); ++si) {
    for (int rep = 0; rep < options.repeats; ++rep) {
      if (job.stopRequested()) throw JobCancelled{};
      const std::vector<std::size_t> chosen = sweepDraw(ev, options.subsamples[si], options.seed, rep);
      const std::vector<std::size_t> heldOut = heldOutTestFrames(data, chosen);
      std::optional<AppearanceScores> trained;
      if (!fixed && !heldOut.empty()) {
        const AppearanceModel model = trainSweepDrawModel(data, train, chosen, appearance.appearance, rep, options.classes, job);
        trained = scoreAppearanceBlocks(model, data, test, heldOut, options.roi, job);
      }
      for (std::size_t pi = 0; pi < protocols.size(); ++pi) {
        const AppearanceScores* scores = fixed ? &*all : trained ? &*trained : nullptr;
        // Fixed model, honest protocol: only the frames not drawn (positions into `all` are test indices).
        const std::vector<std::size_t>* frames = fixed && protocols[pi] == "honest" ? &heldOut : nullptr;
        if (!scores || (frames ? frames->empty() : scores->testFrames.empty())) continue;  // n/a
        for (std::size_t ai = 0; ai < annotators.size(); ++ai) {
          for (std::size_t ti = 0; ti < rules.size(); ++ti) {
            const SweepTally t = scores->tally(annotators[ai], rules[ti], frames);
            const Key key{ai, pi, si, ti};
            add(acc[key], t.accuracy());
            add(comp[key], t.completeness());
            add(silent[key], t.silent > 0 ? t.silentAnnotated / t.silent : std::nan(""));
          }
          const AccuracyCurve cv = scores->curve(annotators[ai], frames);
          for (std::size_t li = 0; li < options.completenessLevels.size(); ++li)
            add(eqc[Key{ai, pi, si, li}], cv.accuracyAt(options.completenessLevels[li]));
        }
      }
      job.report(++done, total);
    }
  }
  for (std::size_t ai = 0; ai < annotators.size(); ++ai)
    for (std::size_t pi = 0; pi < protocols.size(); ++pi)
      for (std::size_t si = 0; si < options.subsamples.size(); ++si) {
        for (std::size_t ti = 0; ti < rules.size(); ++ti) {
          SweepPoint p;
          p.annotator = annotatorName(annotators[ai]);
          p.protocol = protocols[pi];
          p.subsample = options.subsamples[si];
          p.threshold = options.thresholds[ti];
          const Key key{ai, pi, si, ti};
          p.accuracy = SweepStat::of(acc[key]);
          p.completeness = SweepStat::of(comp[key]);
          p.silentAnnotated = SweepStat::of(silent[key]);
          result.points.push_back(p);
        }
        for (std::size_t li = 0; li < options.completenessLevels.size(); ++li) {
          EqualCompletenessPoint e;
          e.annotator = annotatorName(annotators[ai]);
          e.protocol = protocols[pi];
          e.subsample = options.subsamples[si];
          e.completeness = options.completenessLevels[li];
          e.accuracy = SweepStat::of(eqc[Key{ai, pi, si, li}]);
          result.equalCompleteness.push_back(e);
        }
      }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace digihead
