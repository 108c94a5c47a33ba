#include "eval/appearance_evaluation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <tuple>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "appearance/appearance_annotation.h"
#include "appearance/appearance_training.h"
#include "appearance/block_labels.h"
#include "drive/annotation_store.h"
#include "drive/drive.h"
#include "eval/sweep_drives.h"

namespace digihead {

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Entry {
  std::int32_t p;  // confidence in millionths
  std::uint32_t safe, unsafe;
};

AccuracyCurve curveOf(std::vector<Entry>& entries, double gold) {
  const auto conf = [](const Entry& e) { return std::max<std::int64_t>(e.p, ThresholdRule::kScale - e.p); };
  std::sort(entries.begin(), entries.end(), [&](const Entry& a, const Entry& b) { return conf(a) > conf(b); });
  AccuracyCurve out;
  out.gold = gold;
  double cl = 0, co = 0;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    cl += entries[i].safe + entries[i].unsafe;
    // Safe iff p ≥ 0.5 whatever the threshold (the rule of ThresholdRule).
    co += entries[i].p * 2 >= ThresholdRule::kScale ? entries[i].safe : entries[i].unsafe;
    if (i + 1 == entries.size() || conf(entries[i + 1]) != conf(entries[i]))
      out.points.push_back({static_cast<double>(conf(entries[i])) / ThresholdRule::kScale, cl, co});
  }
  return out;
}

struct Acc {
  std::vector<double> v;
  void add(double x) {
    if (!std::isnan(x)) v.push_back(x);
  }
  SweepStat stat() const { return SweepStat::of(v); }
};

std::int32_t millionths(float p) {
  return static_cast<std::int32_t>(std::llround(std::clamp(static_cast<double>(p), 0.0, 1.0) * ThresholdRule::kScale));
}

}  // namespace

namespace {

// Calls f(blocks of entry j) for the chosen entries (all when null).
template <class F>
void forFrames(const std::vector<std::vector<AppearanceBlockScore>>& perFrame, const std::vector<std::size_t>* frames, F&& f) {
  if (!frames) {
    for (const auto& blocks : perFrame) f(blocks);
    return;
  }
  for (std::size_t j : *frames) f(perFrame.at(j));
}

}  // namespace

AccuracyCurve AppearanceScores::curve(Annotator annotator, const std::vector<std::size_t>* frames) const {
  if (annotator == Annotator::Grid) throw std::invalid_argument("appearance scores hold the classifier and combined annotators");
  std::vector<Entry> entries;
  double gold = 0;
  forFrames(annotator == Annotator::Classifier ? classifier : combined, frames, [&](const std::vector<AppearanceBlockScore>& blocks) {
    for (const AppearanceBlockScore& b : blocks) {
      if (b.safe + b.unsafe == 0) continue;
      gold += b.safe + b.unsafe;
      entries.push_back({b.confidence, b.safe, b.unsafe});
    }
  });
  return curveOf(entries, gold);
}

SweepTally AppearanceScores::tally(Annotator annotator, const ThresholdRule& rule, const std::vector<std::size_t>* frames) const {
  if (annotator == Annotator::Grid) throw std::invalid_argument("appearance scores hold the classifier and combined annotators");
  // Integer sums, as SweepEvaluator::evaluate() keeps them, converted once.
  std::uint64_t g = 0, cl = 0, co = 0, si = 0, sa = 0;
  forFrames(annotator == Annotator::Classifier ? classifier : combined, frames, [&](const std::vector<AppearanceBlockScore>& blocks) {
    for (const AppearanceBlockScore& b : blocks) {
      g += b.safe + b.unsafe;
      si += b.silent;
      const CellClass k = rule.classify(b.confidence, 1);
      if (k == CellClass::Unsure) continue;
      cl += b.safe + b.unsafe;
      co += k == CellClass::Safe ? b.safe : b.unsafe;
      sa += b.silent;
    }
  });
  SweepTally t;
  t.gold = static_cast<double>(g);
  t.classified = static_cast<double>(cl);
  t.correct = static_cast<double>(co);
  t.silent = static_cast<double>(si);
  t.silentAnnotated = static_cast<double>(sa);
  return t;
}

AppearanceScores scoreAppearanceBlocks(const AppearanceModel& model, const SweepData& data,
                                       const std::vector<SweepTestDrive>& test, const std::vector<std::size_t>& scored,
                                       const RegionOfInterest& roiSpec, const JobControl& job) {
  const CellLayout layout{data.frameSize(), model.block()};
  if (data.cellArea.empty() || data.c1 > layout.cols() || data.r1 > layout.rows() ||
      data.cellArea.front() != static_cast<std::uint32_t>(layout.rect(data.c0, data.r0).area()))
    throw std::invalid_argument("the model's block size (" + std::to_string(model.block()) + " px) differs from the sweep's cell size");
  AppearanceScores out;
  out.testFrames = scored;
  out.classifier.resize(scored.size());
  out.combined.resize(scored.size());
  std::vector<std::unique_ptr<FrameSource>> sources;
  for (const SweepTestDrive& t : test) sources.push_back(Drive::open(t.drive).openFrames());
  using Readers = std::vector<std::unique_ptr<FrameSource>>;
  tbb::enumerable_thread_specific<Readers> readers([&] {
    Readers r;
    for (const auto& src : sources) r.push_back(src->clone());
    return r;
  });
  const cv::Rect roi = roiSpec.rect(data.frameSize());
  const int cols = data.c1 - data.c0;
  const auto tp = Clock::now();
  tbb::parallel_for(std::size_t{0}, scored.size(), [&](std::size_t j) {
    if (job.stopRequested()) return;
    const SweepData::TestFrame& tf = data.testFrames().at(scored[j]);
    const std::size_t d = static_cast<std::size_t>(tf.drive);
    // A test drive of another camera is scored in the reference geometry (SweepData::testAlignment()).
    const FrameAlignment& alignment = data.testAlignment(tf.drive);
    const cv::Mat own = readers.local().at(d)->read(tf.frame, FrameMode::Color);
    const cv::Mat bgr = alignment.frameToReference(own);
    const cv::Mat gold = alignment.maskToReference(AnnotationStore(test[d].gold).readMask(tf.frame, own.size()));
    const BlockLabelCounts g = BlockLabelCounts::of(gold, model.block(), roi);
    const AppearanceModel::Confidences both = model.predictBoth(bgr, tf.cls);
    const cv::Mat& pc = both.classifier;
    // ROI blocks are the sweep's ROI cells (block = cell size), whose ROI areas it holds.
    for (int y = data.r0; y < data.r1; ++y)
      for (int x = data.c0; x < data.c1; ++x) {
        const std::uint32_t s = static_cast<std::uint32_t>(g.safe.at<int>(y, x)), u = static_cast<std::uint32_t>(g.unsafe.at<int>(y, x));
        const std::uint32_t area = data.roiArea[static_cast<std::size_t>((y - data.r0) * cols + (x - data.c0))];
        const std::uint32_t silent = area - s - u;
        if (s + u + silent == 0) continue;
        const float c = pc.at<float>(y, x);
        const auto u16 = [](std::uint32_t v) { return static_cast<std::uint16_t>(v); };  // ≤ 64·64 pixels
        out.classifier[j].push_back({millionths(c), u16(s), u16(u), u16(silent)});
        const float m = both.combined.at<float>(y, x);
        out.combined[j].push_back({millionths(m), u16(s), u16(u), u16(silent)});
      }
  });
  if (job.stopRequested()) throw JobCancelled{};
  out.seconds = std::chrono::duration<double>(Clock::now() - tp).count();
  return out;
}

AppearanceCurves scoreAppearanceModel(const AppearanceModel& model, const SweepData& data,
                                      const std::vector<SweepTestDrive>& test, const std::vector<std::size_t>& scored,
                                      const RegionOfInterest& roi, const JobControl& job) {
  const AppearanceScores s = scoreAppearanceBlocks(model, data, test, scored, roi, job);
  return {s.curve(Annotator::Classifier), s.curve(Annotator::Combined), scored.size(), s.seconds};
}

AppearanceModel trainSweepDrawModel(const SweepData& data, const std::vector<SweepTrainDrive>& train,
                                    const std::vector<std::size_t>& chosen, const AppearanceOptions& options, int repeat,
                                    const MovementClassifier::Options& classes, const JobControl& job,
                                    AppearanceTrainingStats* stats) {
  std::vector<AppearanceTrainingDrive> drives;
  for (const SweepTrainDrive& t : train) drives.push_back({t.drive, t.store, {}});
  for (std::size_t i : chosen) {
    const SweepData::TrainFrame& tf = data.trainFrames().at(i);
    drives.at(static_cast<std::size_t>(tf.drive)).frames.push_back({tf.frame, tf.cls});
  }
  AppearanceOptions ao = options;
  ao.forest.seed = options.forest.seed + static_cast<std::uint64_t>(repeat);
  return trainAppearance(drives, ao, job, stats, classes);
}

std::vector<std::size_t> heldOutTestFrames(const SweepData& data, const std::vector<std::size_t>& chosen) {
  std::vector<std::size_t> out;
  for (std::size_t k = 0; k < data.testFrames().size(); ++k) {
    const int ti = data.testFrames()[k].trainIndex;
    if (ti >= 0 && std::binary_search(chosen.begin(), chosen.end(), static_cast<std::size_t>(ti))) continue;
    out.push_back(k);
  }
  return out;
}

AppearanceEvaluation evaluateAppearance(const SweepData& data, const std::vector<SweepTrainDrive>& train,
                                        const std::vector<SweepTestDrive>& test, const AppearanceEvaluationOptions& options,
                                        const JobControl& job) {
  const auto t0 = Clock::now();
  const SweepOptions& so = options.sweep;
  if (so.cell != options.appearance.block)
    throw std::invalid_argument("the sweep cell size and the appearance block size must agree");
  AppearanceEvaluation result;
  result.levels = so.completenessLevels;
  result.trainFrames = data.trainFrames().size();
  result.testFrames = data.testFrames().size();
  const bool overlap = data.overlap();
  result.protocol = overlap ? "honest" : "cross";

  // Grid modes: runSweep on the same draws.
  SweepOptions gridOptions = so;
  gridOptions.thresholds = {0.9};
  const SweepResult grids = runSweep(data, gridOptions, job);
  const std::string gridProtocol = overlap ? "honest" : "thesis";
  for (GridMode m : so.modes)
    for (double rate : so.subsamples) {
      AppearanceEvaluationRow row{gridModeName(m), rate, {}};
      for (double level : so.completenessLevels)
        for (const EqualCompletenessPoint& e : grids.equalCompleteness)
          if (e.mode == m && e.protocol == gridProtocol && e.subsample == rate && e.completeness == level) row.accuracy.push_back(e.accuracy);
      result.rows.push_back(row);
    }

  const SweepEvaluator ev(data, so);
  std::vector<AppearanceEvaluationOptions::Variant> variants = options.variants;
  const bool ablation = !variants.empty();
  if (!ablation) variants.push_back({"", options.appearance});
  for (const auto& v : variants)
    if (v.appearance.block != so.cell) throw std::invalid_argument("the sweep cell size and the appearance block size must agree");
  // (variant, rate, level) → classifier / combined
  std::map<std::tuple<std::size_t, std::size_t, std::size_t>, Acc> accC, accM;
  struct Cost {
    double train = 0, learner = 0, predict = 0;
    std::size_t models = 0, predicted = 0;
  };
  std::vector<Cost> costs(variants.size());
  double samples = 0;
  std::size_t models = 0;
  for (std::size_t si = 0; si < so.subsamples.size(); ++si) {
    for (int rep = 0; rep < so.repeats; ++rep) {
      if (job.stopRequested()) throw JobCancelled{};
      const std::vector<std::size_t> chosen = sweepDraw(ev, so.subsamples[si], so.seed, rep);
      const std::vector<std::size_t> scored = heldOutTestFrames(data, chosen);
      for (std::size_t vi = 0; vi < variants.size(); ++vi) {
        AppearanceTrainingStats stats;
        const auto tt = Clock::now();
        const AppearanceModel model =
            trainSweepDrawModel(data, train, chosen, variants[vi].appearance, rep, so.classes, job, &stats);
        Cost& c = costs[vi];
        c.train += std::chrono::duration<double>(Clock::now() - tt).count();
        c.learner += stats.forestSeconds;
        ++c.models;
        samples += static_cast<double>(stats.safeKept + stats.unsafeKept);
        ++models;
        if (scored.empty()) continue;
        const AppearanceCurves curves = scoreAppearanceModel(model, data, test, scored, so.roi, job);
        c.predict += curves.seconds;
        c.predicted += curves.frames;
        for (std::size_t li = 0; li < so.completenessLevels.size(); ++li) {
          accC[{vi, si, li}].add(curves.classifier.accuracyAt(so.completenessLevels[li]));
          accM[{vi, si, li}].add(curves.combined.accuracyAt(so.completenessLevels[li]));
        }
      }
      job.report(si * static_cast<std::size_t>(so.repeats) + static_cast<std::size_t>(rep) + 1,
                 so.subsamples.size() * static_cast<std::size_t>(so.repeats));
    }
    for (std::size_t vi = 0; vi < variants.size(); ++vi)
      for (const char* name : {"classifier", "combined"}) {
        AppearanceEvaluationRow row{ablation ? std::string(name) + ":" + variants[vi].name : name, so.subsamples[si], {}};
        for (std::size_t li = 0; li < so.completenessLevels.size(); ++li)
          row.accuracy.push_back((std::string(name) == "classifier" ? accC : accM)[{vi, si, li}].stat());
        result.rows.push_back(row);
      }
  }
  double trainSeconds = 0, forestSeconds = 0, predictSeconds = 0;
  std::size_t predicted = 0;
  for (std::size_t vi = 0; vi < variants.size(); ++vi) {
    const Cost& c = costs[vi];
    trainSeconds += c.train;
    forestSeconds += c.learner;
    predictSeconds += c.predict;
    predicted += c.predicted;
    if (ablation)
      result.variantCosts.push_back({variants[vi].name, variants[vi].appearance.features.size(),
                                     c.models ? c.train / static_cast<double>(c.models) : kNaN,
                                     c.models ? c.learner / static_cast<double>(c.models) : kNaN,
                                     c.predict > 0 ? static_cast<double>(c.predicted) / c.predict : kNaN});
  }
  result.meanTrainSeconds = models ? trainSeconds / static_cast<double>(models) : kNaN;
  result.meanForestSeconds = models ? forestSeconds / static_cast<double>(models) : kNaN;
  result.meanSamples = models ? samples / static_cast<double>(models) : kNaN;
  result.predictFramesPerSecond = predictSeconds > 0 ? static_cast<double>(predicted) / predictSeconds : kNaN;
  result.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return result;
}

nlohmann::json AppearanceEvaluation::toJson() const {
  const auto num = [](double v) { return std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(v); };
  nlohmann::json j;
  j["protocol"] = protocol;
  j["completeness_levels"] = levels;
  j["train_frames"] = trainFrames;
  j["test_frames"] = testFrames;
  j["mean_train_seconds"] = num(meanTrainSeconds);
  j["mean_forest_seconds"] = num(meanForestSeconds);
  j["mean_samples"] = num(meanSamples);
  j["predict_frames_per_second"] = num(predictFramesPerSecond);
  j["seconds"] = seconds;
  if (!variantCosts.empty()) {
    j["variants"] = nlohmann::json::array();
    for (const auto& v : variantCosts)
      j["variants"].push_back({{"name", v.name}, {"features", v.features}, {"mean_train_seconds", num(v.meanTrainSeconds)},
                               {"mean_learner_seconds", num(v.meanLearnerSeconds)},
                               {"predict_frames_per_second", num(v.predictFramesPerSecond)}});
  }
  j["rows"] = nlohmann::json::array();
  for (const auto& r : rows) {
    nlohmann::json row{{"annotator", r.annotator}, {"subsample", r.subsample}, {"accuracy", nlohmann::json::array()}};
    for (std::size_t i = 0; i < r.accuracy.size(); ++i)
      row["accuracy"].push_back({{"completeness", levels[i]}, {"mean", num(r.accuracy[i].mean)}, {"std", num(r.accuracy[i].std)},
                                 {"repeats", r.accuracy[i].n}});
    j["rows"].push_back(row);
  }
  return j;
}

std::string AppearanceEvaluation::toText() const {
  std::ostringstream o;
  o << "protocol " << protocol << ": train frames " << trainFrames << ", test frames " << testFrames << "\n";
  o << "Accuracy (%) at equal completeness (mean +- std over repeats)\n";
  std::size_t width = 12;
  for (const auto& r : rows) width = std::max(width, r.annotator.size() + 2);
  const int w = static_cast<int>(width);
  o << std::left << std::setw(w) << "annotator" << std::setw(6) << "rate";
  for (double l : levels) {
    std::ostringstream h;
    h << 100 * l << "%";
    o << std::setw(16) << h.str();
  }
  o << "\n";
  for (const auto& r : rows) {
    std::ostringstream rate;
    rate << r.subsample;
    o << std::setw(w) << r.annotator << std::setw(6) << rate.str();
    for (const SweepStat& s : r.accuracy) {
      std::ostringstream cell;
      if (s.n == 0) cell << "n/a";
      else cell << std::fixed << std::setprecision(2) << 100 * s.mean << " +- " << std::setprecision(2) << 100 * s.std;
      o << std::setw(16) << cell.str();
    }
    o << "\n";
  }
  o << std::fixed << std::setprecision(3) << "classifier: " << meanSamples << " samples per model, train " << meanTrainSeconds
    << " s per model (forest " << meanForestSeconds << " s), predict " << std::setprecision(1) << predictFramesPerSecond
    << " frames/s (decode + features + forest, all workers); total " << seconds << " s\n";
  for (const auto& v : variantCosts)
    o << std::setprecision(3) << "  " << v.name << ": " << v.features << " features, train " << v.meanTrainSeconds
      << " s per model (learner " << v.meanLearnerSeconds << " s), predict " << std::setprecision(1) << v.predictFramesPerSecond
      << " frames/s\n";
  return o.str();
}

}  // namespace digihead
