#include "appearance/appearance_evaluation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "appearance/appearance_annotation.h"
#include "appearance/appearance_training.h"
#include "appearance/block_labels.h"
#include "drive/annotation_store.h"
#include "drive/drive.h"
#include "pgrid/frame_subsample.h"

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

AppearanceCurves scoreAppearanceModel(const AppearanceModel& model, const SweepData& data,
                                      const std::vector<SweepTestDrive>& test, const std::vector<std::size_t>& scored,
                                      const RegionOfInterest& roiSpec, const JobControl& job) {
  AppearanceCurves out;
  std::vector<std::unique_ptr<FrameSource>> sources;
  for (const SweepTestDrive& t : test) sources.push_back(Drive::open(t.drive).openFrames());
  using Readers = std::vector<std::unique_ptr<FrameSource>>;
  tbb::enumerable_thread_specific<Readers> readers([&] {
    Readers r;
    for (const auto& src : sources) r.push_back(src->clone());
    return r;
  });
  const cv::Rect roi = roiSpec.rect(data.frameSize());
  std::vector<std::vector<Entry>> perFrameC(scored.size()), perFrameM(scored.size());
  std::vector<double> goldPerFrame(scored.size(), 0);
  const auto tp = Clock::now();
  tbb::parallel_for(std::size_t{0}, scored.size(), [&](std::size_t j) {
    if (job.stopRequested()) return;
    const SweepData::TestFrame& tf = data.testFrames().at(scored[j]);
    const std::size_t d = static_cast<std::size_t>(tf.drive);
    const cv::Mat bgr = readers.local().at(d)->read(tf.frame, FrameMode::Color);
    const cv::Mat gold = AnnotationStore(test[d].gold).readMask(tf.frame, bgr.size());
    const BlockLabelCounts g = BlockLabelCounts::of(gold, model.block(), roi);
    const cv::Mat pc = model.predict(bgr, tf.cls);
    const cv::Mat prior = model.prior(tf.cls);
    for (int y = 0; y < pc.rows; ++y)
      for (int x = 0; x < pc.cols; ++x) {
        const std::uint32_t s = static_cast<std::uint32_t>(g.safe.at<int>(y, x)), u = static_cast<std::uint32_t>(g.unsafe.at<int>(y, x));
        if (s + u == 0) continue;
        goldPerFrame[j] += s + u;
        const float c = pc.at<float>(y, x);
        perFrameC[j].push_back({millionths(c), s, u});
        const float m = prior.empty() ? c : 0.5f * (c + prior.at<float>(y, x));
        perFrameM[j].push_back({millionths(m), s, u});
      }
  });
  if (job.stopRequested()) throw JobCancelled{};
  out.seconds = std::chrono::duration<double>(Clock::now() - tp).count();
  out.frames = scored.size();
  std::vector<Entry> ec, em;
  double gold = 0;
  for (std::size_t j = 0; j < scored.size(); ++j) {
    ec.insert(ec.end(), perFrameC[j].begin(), perFrameC[j].end());
    em.insert(em.end(), perFrameM[j].begin(), perFrameM[j].end());
    gold += goldPerFrame[j];
  }
  out.classifier = curveOf(ec, gold);
  out.combined = curveOf(em, gold);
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
  const auto byClass = ev.trainByClass();
  std::map<std::pair<std::size_t, std::size_t>, Acc> accC, accM;  // (rate, level) → classifier / combined
  double trainSeconds = 0, forestSeconds = 0, samples = 0, predictSeconds = 0;
  std::size_t models = 0, predicted = 0;
  const MovementClassifier classifier(so.classes);
  for (std::size_t si = 0; si < so.subsamples.size(); ++si) {
    for (int rep = 0; rep < so.repeats; ++rep) {
      if (job.stopRequested()) throw JobCancelled{};
      const std::uint64_t seed = so.seed * 1000003ull + static_cast<std::uint64_t>(rep);  // as runSweep draws
      const auto draw = subsampleByClass(byClass, so.subsamples[si], seed);
      std::vector<std::size_t> chosen;
      for (const auto& [c, v] : draw) chosen.insert(chosen.end(), v.begin(), v.end());
      std::sort(chosen.begin(), chosen.end());

      std::vector<AppearanceTrainingDrive> drives;
      for (const SweepTrainDrive& t : train) drives.push_back({t.drive, t.store, {}});
      for (std::size_t i : chosen) {
        const SweepData::TrainFrame& tf = data.trainFrames()[i];
        drives[static_cast<std::size_t>(tf.drive)].frames.push_back({tf.frame, tf.cls});
      }
      AppearanceOptions ao = options.appearance;
      ao.forest.seed = options.appearance.forest.seed + static_cast<std::uint64_t>(rep);
      AppearanceTrainingStats stats;
      const auto tt = Clock::now();
      const AppearanceModel model = trainAppearance(drives, ao, job, &stats, so.classes);
      trainSeconds += std::chrono::duration<double>(Clock::now() - tt).count();
      forestSeconds += stats.forestSeconds;
      samples += static_cast<double>(stats.safeKept + stats.unsafeKept);
      ++models;

      std::vector<std::size_t> scored;
      for (std::size_t k = 0; k < data.testFrames().size(); ++k) {
        const int ti = data.testFrames()[k].trainIndex;
        if (overlap && ti >= 0 && std::binary_search(chosen.begin(), chosen.end(), static_cast<std::size_t>(ti))) continue;
        scored.push_back(k);
      }
      if (scored.empty()) continue;
      const AppearanceCurves curves = scoreAppearanceModel(model, data, test, scored, so.roi, job);
      predictSeconds += curves.seconds;
      predicted += curves.frames;
      const AccuracyCurve& cc = curves.classifier;
      const AccuracyCurve& cm = curves.combined;
      for (std::size_t li = 0; li < so.completenessLevels.size(); ++li) {
        accC[{si, li}].add(cc.accuracyAt(so.completenessLevels[li]));
        accM[{si, li}].add(cm.accuracyAt(so.completenessLevels[li]));
      }
      job.report(si * static_cast<std::size_t>(so.repeats) + static_cast<std::size_t>(rep) + 1,
                 so.subsamples.size() * static_cast<std::size_t>(so.repeats));
    }
    for (const char* name : {"classifier", "combined"}) {
      AppearanceEvaluationRow row{name, so.subsamples[si], {}};
      for (std::size_t li = 0; li < so.completenessLevels.size(); ++li)
        row.accuracy.push_back((std::string(name) == "classifier" ? accC : accM)[{si, li}].stat());
      result.rows.push_back(row);
    }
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
  o << std::left << std::setw(12) << "annotator" << std::setw(6) << "rate";
  for (double l : levels) {
    std::ostringstream h;
    h << 100 * l << "%";
    o << std::setw(16) << h.str();
  }
  o << "\n";
  for (const auto& r : rows) {
    std::ostringstream rate;
    rate << r.subsample;
    o << std::setw(12) << r.annotator << std::setw(6) << rate.str();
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
  return o.str();
}

}  // namespace digihead
