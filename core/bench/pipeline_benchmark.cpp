#include "bench/pipeline_benchmark.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "appearance/appearance_training.h"
#include "bench/peak_memory.h"
#include "drive/annotation_store.h"
#include "eval/sweep.h"
#include "eval/sweep_drives.h"
#include "movement/calibrated_drive_movement.h"
#include "movement/drive_movement_detection.h"
#include "annotate/drive_annotation.h"
#include "pgrid/frame_classes.h"
#include "eval/grid_training.h"

namespace fs = std::filesystem;

namespace digihead {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Times `work` as one phase: wall time and its own peak resident memory.
template <class Work>
BenchmarkPhase measure(const std::string& key, const std::string& label, Work&& work) {
  PeakMemory::reset();
  BenchmarkPhase p;
  p.key = key;
  p.label = label;
  const auto t0 = Clock::now();
  p.items = work();
  p.seconds = secondsSince(t0);
  p.rate = p.seconds > 0 ? static_cast<double>(p.items) / p.seconds : 0;
  p.peakMiB = PeakMemory::peakMiB();
  return p;
}

// Decodes every frame once, in contiguous chunks (a video reader per chunk
// never seeks backwards), as the batch jobs do.
std::size_t decodeAll(const FrameSource& source, FrameMode mode, int workers, const JobControl& job) {
  const std::vector<int> frames = source.presentFrames();
  const std::size_t chunks = std::min<std::size_t>(frames.size(), static_cast<std::size_t>(workers) * 4);
  std::atomic<std::size_t> done{0};
  tbb::task_arena arena(workers);
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, chunks, [&](std::size_t c) {
      const std::unique_ptr<FrameSource> reader = source.clone();
      for (std::size_t i = frames.size() * c / chunks; i < frames.size() * (c + 1) / chunks; ++i) {
        if (job.stopRequested()) return;
        const cv::Mat m = reader->read(frames[i], mode);
        if (m.empty()) throw std::logic_error("decode returned no pixels");
        job.report(++done, frames.size());
      }
    }, tbb::simple_partitioner());
  });
  if (job.stopRequested()) throw JobCancelled{};
  return frames.size();
}

FrameShifts shiftsOf(const std::vector<MovementEstimate>& estimates) {
  FrameShifts s;
  for (const MovementEstimate& e : estimates)
    if (e.valid()) s[e.frame] = e.shiftX;
  return s;
}

// Median wall time of `work` over `runs` runs, in milliseconds.
template <class Work>
double medianMs(int runs, Work&& work) {
  std::vector<double> ms;
  for (int i = 0; i < runs; ++i) {
    const auto t0 = Clock::now();
    work();
    ms.push_back(1000 * secondsSince(t0));
  }
  std::sort(ms.begin(), ms.end());
  return ms[ms.size() / 2];
}

std::vector<double> defaultThresholds() {
  std::vector<double> t;
  for (int i = 0; i <= 24; ++i) t.push_back((50 + 2 * i) / 100.0);  // 0.50:0.98:0.02
  return t;
}

// A visual method's estimates over the whole drive; a calibrated one
// ("klt-cal") calibrates itself on the drive's hand dots, among its frames.
std::vector<MovementEstimate> detectAll(const Drive& drive, const std::string& method, const DriveDetectionOptions& dopt,
                                        const JobControl& job) {
  CalibratedMethodOptions o;
  o.detection = dopt;
  return visualMethodEstimates(drive, method, FrameRange{}, o, job);
}

}  // namespace

PipelineBenchmarkResult runPipelineBenchmark(const Drive& drive, const PipelineBenchmarkOptions& options,
                                             const JobControl& job) {
  PipelineBenchmarkResult result;
  result.drive = drive.name();
  result.workers = options.workers > 0 ? options.workers : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  result.perPhasePeaks = PeakMemory::reset();
  const std::unique_ptr<FrameSource> source = drive.openFrames();
  result.width = source->frameSize().width;
  result.height = source->frameSize().height;
  result.frames = source->presentFrames().size();
  const AnnotationStore hand(drive.annotationsDir());
  const std::vector<int> handFrames = hand.maskFrames();
  result.annotatedFrames = handFrames.size();

  result.phases.push_back(measure("decode_color_fps", "JPEG decode, colour", [&] {
    return decodeAll(*source, FrameMode::Color, result.workers, job);
  }));
  result.phases.push_back(measure("decode_fps", "JPEG decode, reduced greyscale (the ceiling)", [&] {
    return decodeAll(*source, FrameMode::GrayHalf, result.workers, job);
  }));

  DriveDetectionOptions dopt;
  dopt.workers = result.workers;
  std::vector<MovementEstimate> annotateEstimates;
  for (const std::string& method : options.methods) {
    std::vector<MovementEstimate> est;
    BenchmarkPhase p = measure("detect_" + method + "_fps", "movement detection, " + method + " (frame pairs)", [&] {
      est = detectAll(drive, method, dopt, job);
      // Pairs estimated: every frame but the first `lag` (which have no partner).
      const std::size_t lag = static_cast<std::size_t>(std::max(0, drive.movementLag()));
      return est.size() > lag ? est.size() - lag : 0;
    });
    result.phases.push_back(p);
    if (method == options.annotateMethod) annotateEstimates = std::move(est);
  }

  if (handFrames.empty()) {
    result.notes.push_back("no hand-annotated frames: grid apply, annotate and sweep were not measured");
    return result;
  }
  if (options.scratch.empty()) throw std::invalid_argument("the benchmark needs a scratch folder for annotate's masks");
  if (annotateEstimates.empty()) annotateEstimates = detectAll(drive, options.annotateMethod, dopt, job);
  const FrameShifts detected = shiftsOf(annotateEstimates);
  const FrameShifts dots = shiftsFromDots(hand.readMovement(), source->frameSize());

  GridTrainingOptions to;
  to.cell = options.cell;
  const PGridSet set = trainPGridSet({{drive.dir(), drive.annotationsDir(), dots, detected}}, to, job).set;
  const std::unique_ptr<FrameAnnotator> gridAnnotator = makeGridAnnotator(set, {options.cell, options.threshold, {}});
  DriveAnnotationOptions ao;
  ao.workers = result.workers;
  const auto clearScratch = [&] { fs::remove_all(options.scratch / "regions"); };
  // Each timed phase starts from an empty output folder; deleting the last
  // phase's masks is not part of the phase.
  clearScratch();
  result.phases.push_back(measure("apply_fps", "grid apply + mask write", [&] {
    return annotateDrive(drive, *gridAnnotator, detected, options.scratch, ao, job).frames;
  }));
  clearScratch();
  result.phases.push_back(measure("annotate_fps", "annotate end to end (decode, " + options.annotateMethod +
                                                      ", apply, threshold, write)", [&] {
    const FrameShifts shifts = shiftsOf(detectAll(drive, options.annotateMethod, dopt, job));
    return annotateDrive(drive, *gridAnnotator, shifts, options.scratch, ao, job).frames;
  }));
  clearScratch();

  // The appearance classifier (issue 11): a model trained on the hand-painted
  // frames, then `annotate --annotator classifier` with the classes given
  // (decode, features, forest, threshold, mask write) and end to end (the
  // CLI's default classes: detection first).
  if (options.classifier) {
    const MovementClassifier classifier{MovementClassifier::Options{}};
    AppearanceTrainingDrive td{drive.dir(), drive.annotationsDir(), {}};
    for (int f : handFrames) {
      const FrameShifts& from = dots.count(f) ? dots : detected;  // the hand dot, else the detector
      if (const auto it = from.find(f); it != from.end()) td.frames.push_back({f, classifier.classify(it->second, result.width)});
    }
    AppearanceOptions appearance;
    appearance.block = options.cell;
    std::optional<AppearanceModel> model;
    BenchmarkPhase train = measure("classifier_train_ms", "appearance classifier training (hand-painted frames)", [&] {
      try {
        model = trainAppearance({td}, appearance, job);
      } catch (const std::invalid_argument& e) {
        result.notes.push_back(std::string("classifier not measured: ") + e.what());
      }
      return td.frames.size();
    });
    if (model) {
      train.milliseconds = 1000 * train.seconds;
      train.rate = 0;
      result.phases.push_back(train);
      const std::unique_ptr<FrameAnnotator> classifierAnnotator =
          makeAppearanceAnnotator(*model, Annotator::Classifier, options.threshold);
      clearScratch();
      result.phases.push_back(measure("classifier_apply_fps", "annotate --annotator classifier, classes given (decode, "
                                                              "features, forest, threshold, write)", [&] {
        return annotateDrive(drive, *classifierAnnotator, detected, options.scratch, ao, job).frames;
      }));
      clearScratch();
      result.phases.push_back(measure("annotate_classifier_fps", "annotate --annotator classifier end to end (" +
                                                                     options.annotateMethod + " classes first)", [&] {
        const FrameShifts shifts = shiftsOf(detectAll(drive, options.annotateMethod, dopt, job));
        return annotateDrive(drive, *classifierAnnotator, shifts, options.scratch, ao, job).frames;
      }));
      clearScratch();
    }
  }

  if (!options.sweep) return result;
  // The sweep scores many frames: the truth masks (every frame) where the
  // drive has them, else the hand masks.
  const AnnotationStore truth(drive.truthDir());
  const bool hasTruth = !truth.maskFrames().empty();
  const fs::path goldDir = hasTruth ? drive.truthDir() : drive.annotationsDir();
  const std::vector<int> goldFrames = AnnotationStore(goldDir).maskFrames();
  FrameShifts testShifts;
  for (int f : goldFrames)
    if (auto it = detected.find(f); it != detected.end()) testShifts.insert(*it);
  SweepOptions so;
  so.cell = options.cell;
  so.thresholds = defaultThresholds();
  so.subsamples = {0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7};
  so.repeats = 5;
  so.modes = {GridMode::Thesis, GridMode::Single, GridMode::Shrink};
  std::optional<SweepData> data;
  result.phases.push_back(measure("sweep_load_ms", "sweep precompute (read every mask once)", [&] {
    data.emplace(SweepData::load({{drive.dir(), drive.annotationsDir(), dots, detected}},
                                 {{drive.dir(), goldDir, goldDir, testShifts, dots}}, so, job));
    return data->testFrames().size();
  }));
  result.phases.back().milliseconds = 1000 * result.phases.back().seconds;
  result.phases.back().rate = 0;
  result.sweepTestFrames = data->testFrames().size();

  // One point of the slider: a new sub-sample draw (sum the chosen frames,
  // form the class grids) and its evaluation at one threshold.
  const SweepEvaluator ev(*data, so);
  const ThresholdRule rule(0.9);
  const SweepEvaluator::GoldSums gold = ev.sumGold({});
  PeakMemory::reset();
  BenchmarkPhase point;
  point.key = "sweep_point_ms";
  point.label = "one sweep point (draw, grids, evaluate; thesis mode, r .7)";
  point.milliseconds = medianMs(21, [&] {
    const auto grids = ev.classGrids(ev.sumTraining(sweepDraw(ev, 0.7, so.seed, 0)), GridMode::Thesis, 0);
    (void)ev.evaluate(grids, gold, rule);
  });
  point.items = data->testFrames().size();
  point.peakMiB = PeakMemory::peakMiB();
  result.phases.push_back(point);

  const auto grids = ev.classGrids(ev.sumTraining(sweepDraw(ev, 0.7, so.seed, 0)), GridMode::Thesis, 0);
  BenchmarkPhase thresholdOnly;
  thresholdOnly.key = "sweep_threshold_ms";
  thresholdOnly.label = "threshold move only (evaluate the same grids)";
  thresholdOnly.milliseconds = medianMs(21, [&] { (void)ev.evaluate(grids, gold, rule); });
  thresholdOnly.items = point.items;
  thresholdOnly.peakMiB = PeakMemory::peakMiB();
  result.phases.push_back(thresholdOnly);

  BenchmarkPhase full = measure("sweep_full_ms", "default sweep: 3 modes x 8 rates x 5 draws x 25 thresholds", [&] {
    return runSweep(*data, so, job).points.size();
  });
  full.milliseconds = 1000 * full.seconds;
  full.rate = 0;
  result.phases.push_back(full);
  return result;
}

const BenchmarkPhase* PipelineBenchmarkResult::phase(const std::string& key) const {
  for (const BenchmarkPhase& p : phases)
    if (p.key == key) return &p;
  return nullptr;
}

double PipelineBenchmarkResult::decodeCeiling() const {
  const BenchmarkPhase* p = phase("decode_fps");
  return p ? p->rate : 0;
}

std::string PipelineBenchmarkResult::toText() const {
  std::ostringstream o;
  o << drive << ": " << frames << " frames " << width << "x" << height << ", " << annotatedFrames
    << " hand-annotated, " << workers << " workers\n";
  char line[256];
  std::snprintf(line, sizeof line, "%-64s %12s %10s %10s\n", "phase", "figure", "vs decode", "peak MiB");
  o << line << std::string(99, '-') << "\n";
  const double ceiling = decodeCeiling();
  for (const BenchmarkPhase& p : phases) {
    char fig[32], ratio[16] = "";
    if (p.rate > 0) {
      std::snprintf(fig, sizeof fig, "%.0f /s", p.rate);
      if (ceiling > 0) std::snprintf(ratio, sizeof ratio, "%.2f", p.rate / ceiling);
    } else {
      std::snprintf(fig, sizeof fig, p.milliseconds < 10 ? "%.3f ms" : "%.1f ms", p.milliseconds);
    }
    std::snprintf(line, sizeof line, "%-64s %12s %10s %10.0f\n", p.label.c_str(), fig, ratio, p.peakMiB);
    o << line;
  }
  if (!perPhasePeaks) o << "(the kernel refused to reset the peak: peaks are cumulative)\n";
  for (const std::string& n : notes) o << "note: " << n << "\n";
  return o.str();
}

nlohmann::json PipelineBenchmarkResult::toJson() const {
  nlohmann::json j{{"drive", drive}, {"frames", frames}, {"width", width}, {"height", height},
                   {"annotated_frames", annotatedFrames}, {"sweep_test_frames", sweepTestFrames},
                   {"workers", workers}, {"per_phase_peaks", perPhasePeaks}};
  double peak = 0;
  const double ceiling = decodeCeiling();
  nlohmann::json ph = nlohmann::json::array();
  for (const BenchmarkPhase& p : phases) {
    j[p.key] = p.rate > 0 ? p.rate : p.milliseconds;
    if (p.rate > 0 && ceiling > 0 && p.key != "decode_fps")
      j[p.key.substr(0, p.key.size() - 4) + "_vs_decode"] = p.rate / ceiling;
    peak = std::max(peak, p.peakMiB);
    ph.push_back({{"key", p.key}, {"label", p.label}, {"items", p.items}, {"seconds", p.seconds},
                  {"rate", p.rate}, {"milliseconds", p.milliseconds}, {"peak_rss_mb", p.peakMiB}});
  }
  j["peak_rss_mb"] = peak;
  j["phases"] = ph;
  j["notes"] = notes;
  return j;
}

}  // namespace digihead
