#include "eval/sweep.h"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>

#include <opencv2/imgproc.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "common/error.h"
#include "common/image_allocator.h"
#include "common/parallel_items.h"
#include "drive/annotation_store.h"
#include "drive/drive.h"
#include "movement/horizon_estimation.h"
#include "pgrid/frame_subsample.h"

namespace fs = std::filesystem;

namespace digihead {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string canonicalName(const fs::path& p) {
  std::error_code ec;
  const fs::path c = fs::weakly_canonical(p, ec);
  return ec ? p.lexically_normal().string() : c.string();
}

cv::Size driveFrameSize(const fs::path& driveDir) {
  const Drive d = Drive::open(driveDir);
  return d.frameSize();
}

}  // namespace

// ------------------------------------------------------------ SweepData

bool SweepData::overlap() const {
  return std::any_of(m_test.begin(), m_test.end(), [](const TestFrame& t) { return t.trainIndex >= 0; });
}

SweepData SweepData::load(const std::vector<SweepTrainDrive>& train, const std::vector<SweepTestDrive>& test,
                          const SweepOptions& options, const JobControl& job) {
  if (options.cell <= 0 || options.cell > 255) throw std::invalid_argument("the sweep needs a cell size of 1 to 255 px");
  SweepData d;
  const MovementClassifier classifier(options.classes);
  // Frame size from the first drive; every mask must match it.
  const fs::path first = !train.empty() ? train.front().drive : test.at(0).drive;
  d.m_size = driveFrameSize(first);
  // Cameras: estimated only when some drive may be another camera.
  d.m_reference = CameraGeometry::frameCentre(d.m_size);
  std::vector<cv::Size> testSizes;
  bool otherCamera = false;
  for (const auto& t : test) {
    const Drive td = Drive::open(t.drive);
    testSizes.push_back(td.frameSize());
    otherCamera = otherCamera || testSizes.back() != d.m_size || td.horizonRow();
  }
  for (const auto& t : train) otherCamera = otherCamera || Drive::open(t.drive).horizonRow();
  if (otherCamera) {
    d.m_reference = driveCameraGeometry(Drive::open(first), {}, job);
    if (!train.empty())
      for (const auto& t : train) d.m_cameras.push_back({t.drive, true, driveCameraGeometryFor(d.m_reference, Drive::open(t.drive), {}, job), false});
  }
  std::vector<bool> testAligned;
  for (std::size_t di = 0; di < test.size(); ++di) {
    CameraGeometry g = CameraGeometry::frameCentre(testSizes[di]);
    if (otherCamera) g = driveCameraGeometryFor(d.m_reference, Drive::open(test[di].drive), {}, job);
    const bool aligned = otherCamera && needsAlignment(d.m_reference, g);
    testAligned.push_back(aligned);
    d.m_alignment.emplace_back(d.m_reference, aligned ? g : d.m_reference);
    if (otherCamera) d.m_cameras.push_back({test[di].drive, false, g, aligned});
  }
  const CellLayout layout{d.m_size, options.cell};
  const cv::Rect roi = options.roi.rect(d.m_size);
  d.c0 = roi.x / options.cell;
  d.c1 = (roi.x + roi.width + options.cell - 1) / options.cell;
  d.r0 = roi.y / options.cell;
  d.r1 = (roi.y + roi.height + options.cell - 1) / options.cell;
  const int cols = d.c1 - d.c0;
  for (int cy = d.r0; cy < d.r1; ++cy)
    for (int cx = d.c0; cx < d.c1; ++cx) {
      const cv::Rect r = layout.rect(cx, cy);
      d.cellArea.push_back(static_cast<std::uint32_t>(r.area()));
      d.roiArea.push_back(static_cast<std::uint32_t>((r & roi).area()));
    }
  const std::size_t n = d.cellArea.size();

  // One mask to read and encode. Small: an hour of frames makes 216,000 of them.
  struct Job {
    std::uint32_t folder;  // into `folders`
    int frame;
    bool isTrain;
    std::size_t index;
    int testDrive = -1;
  };
  std::vector<fs::path> folders;
  auto folderIndex = [&folders](const fs::path& p) {
    const auto it = std::find(folders.begin(), folders.end(), p);
    if (it != folders.end()) return static_cast<std::uint32_t>(it - folders.begin());
    folders.push_back(p);
    return static_cast<std::uint32_t>(folders.size() - 1);
  };
  std::vector<Job> jobs;
  std::vector<std::size_t> sharedGold;  // test frames whose gold is their training counts
  std::map<std::string, int> driveIds;  // canonical drive name → id, so that a frame key holds no string
  auto driveId = [&driveIds](const fs::path& drive) {
    return driveIds.emplace(canonicalName(drive), static_cast<int>(driveIds.size())).first->second;
  };
  std::map<std::pair<int, int>, std::size_t> trainIndex;
  for (std::size_t di = 0; di < train.size(); ++di) {
    const auto& t = train[di];
    const int id = driveId(t.drive);
    const std::uint32_t folder = folderIndex(t.store);
    const AnnotationStore store(t.store);
    std::size_t missing = 0;
    for (const ClassifiedFrame& cf : classifyFrames(store.maskFrames(), t.classShifts, t.fallbackShifts, classifier,
                                                    d.m_size.width, &missing)) {
      TrainFrame tf;
      tf.drive = static_cast<int>(di);
      tf.frame = cf.frame;
      tf.cls = cf.cls;
      trainIndex[{id, cf.frame}] = d.m_train.size();
      jobs.push_back({folder, cf.frame, true, d.m_train.size()});
      d.m_train.push_back(std::move(tf));
    }
    d.trainWithoutClass += missing;
  }
  std::vector<std::string> trainStoreNames;
  for (const auto& t : train) trainStoreNames.push_back(canonicalName(t.store));
  for (std::size_t di = 0; di < test.size(); ++di) {
    const auto& t = test[di];
    const int id = driveId(t.drive);
    const std::uint32_t folder = folderIndex(t.gold);
    const std::string goldName = canonicalName(t.gold);
    const AnnotationStore store(t.framesFrom);
    std::size_t missing = 0;
    // A test frame's shift is in its own drive's pixels.
    for (const ClassifiedFrame& cf : classifyFrames(store.maskFrames(), t.classShifts, t.fallbackShifts, classifier,
                                                    testSizes[di].width, &missing)) {
      TestFrame tf;
      tf.drive = static_cast<int>(di);
      tf.frame = cf.frame;
      tf.cls = cf.cls;
      if (auto it = trainIndex.find({id, cf.frame}); it != trainIndex.end())
        tf.trainIndex = static_cast<int>(it->second);
      // A frame that also trains, scored against the very masks it trains from
      // (same folder, same camera, unaligned): its gold is its training ROI
      // counts, shared instead of read and encoded again. Training on the truth
      // of every frame and scoring it held each frame's counts twice.
      if (tf.trainIndex >= 0 && !testAligned[di] && testSizes[di] == d.m_size &&
          trainStoreNames[static_cast<std::size_t>(d.m_train[static_cast<std::size_t>(tf.trainIndex)].drive)] == goldName)
        sharedGold.push_back(d.m_test.size());
      else
        jobs.push_back({folder, cf.frame, false, d.m_test.size(), static_cast<int>(di)});
      d.m_test.push_back(std::move(tf));
    }
    d.testWithoutClass += missing;
  }

  forEachItemInParallel(jobs.size(), job, [&](std::size_t j) {
    const Job& jb = jobs[j];
    const AnnotationStore store(folders[jb.folder]);
    const cv::Mat mask =
        jb.isTrain ? store.readMask(jb.frame, d.m_size)
                   : d.testAlignment(jb.testDrive)
                         .maskToReference(store.readMask(jb.frame, testSizes[static_cast<std::size_t>(jb.testDrive)]));
    std::vector<std::uint16_t> s(n, 0), u(n, 0), rs(n, 0), ru(n, 0);
    for (int y = d.r0 * options.cell; y < std::min(d.r1 * options.cell, d.m_size.height); ++y) {
      const unsigned char* m = mask.ptr<unsigned char>(y);
      const bool inRoiRow = y >= roi.y && y < roi.y + roi.height;
      const std::size_t rowBase = static_cast<std::size_t>(y / options.cell - d.r0) * static_cast<std::size_t>(cols);
      for (int x = d.c0 * options.cell; x < std::min(d.c1 * options.cell, d.m_size.width); ++x) {
        const std::size_t i = rowBase + static_cast<std::size_t>(x / options.cell - d.c0);
        const bool inRoi = inRoiRow && x >= roi.x && x < roi.x + roi.width;
        if (m[x] == 1) {
          ++s[i];
          rs[i] += inRoi;
        } else if (m[x] == 2) {
          ++u[i];
          ru[i] += inRoi;
        }
      }
    }
    if (jb.isTrain) {
      TrainFrame& tf = d.m_train[jb.index];
      tf.counts = CellCountRuns(s.data(), u.data(), n);
      tf.roiCounts = s == rs && u == ru ? tf.counts : CellCountRuns(rs.data(), ru.data(), n);
    } else {
      d.m_test[jb.index].gold = CellCountRuns(rs.data(), ru.data(), n);
    }
  });
  for (std::size_t i : sharedGold) d.m_test[i].gold = d.m_train[static_cast<std::size_t>(d.m_test[i].trainIndex)].roiCounts;
  // The lists above and the workers' buffers are freed; hand the memory back
  // (the allocator is tuned to keep what it has), so an hour-long drive's load
  // does not stay at its peak.
  std::vector<Job>().swap(jobs);
  trainIndex.clear();
  releaseFreedMemory();
  return d;
}

nlohmann::json SweepData::camerasJson() const {
  nlohmann::json out = nlohmann::json::array();
  for (const DriveCamera& c : m_cameras) {
    nlohmann::json j = c.geometry.toJson();
    j["drive"] = c.drive.string();
    j["role"] = c.isTrain ? "train" : "test";
    j["aligned"] = c.aligned;
    out.push_back(j);
  }
  return out;
}

std::string SweepData::camerasText() const {
  std::ostringstream o;
  for (const DriveCamera& c : m_cameras) {
    o << (c.isTrain ? "train " : "test  ") << c.drive.string() << ": " << c.geometry.frame.width << "x" << c.geometry.frame.height
      << ", horizon row " << std::fixed << std::setprecision(1) << c.geometry.horizonRow << ", centre column "
      << c.geometry.centreColumn << " (" << horizonSourceName(c.geometry.source) << ")"
      << (c.aligned ? ", aligned to the training camera" : "") << "\n";
  }
  return o.str();
}

// ------------------------------------------------------------ tallies and curves

double SweepTally::completeness() const { return gold > 0 ? classified / gold : kNaN; }
double SweepTally::accuracy() const { return classified > 0 ? correct / classified : kNaN; }

double AccuracyCurve::accuracyAt(double completeness) const {
  const double target = completeness * gold;
  if (gold <= 0 || points.empty() || points.back().classified < target) return kNaN;
  CurvePoint prev{};
  for (const CurvePoint& p : points) {
    if (p.classified >= target) {
      if (p.classified == prev.classified) return p.classified > 0 ? p.correct / p.classified : kNaN;
      const double t = (target - prev.classified) / (p.classified - prev.classified);
      const double correct = prev.correct + t * (p.correct - prev.correct);
      return target > 0 ? correct / target : kNaN;
    }
    prev = p;
  }
  return kNaN;
}

// ------------------------------------------------------------ evaluator

SweepEvaluator::SweepEvaluator(const SweepData& data, const SweepOptions& options)
    : m_data(data), m_options(options), m_classifier(options.classes) {}

std::map<MovementClass, std::vector<std::size_t>> SweepEvaluator::trainByClass() const {
  std::map<MovementClass, std::vector<std::size_t>> out;
  for (std::size_t i = 0; i < m_data.trainFrames().size(); ++i) out[m_data.trainFrames()[i].cls].push_back(i);
  return out;
}

SweepEvaluator::ClassSums SweepEvaluator::sumTraining(const std::vector<std::size_t>& frames, bool clipped) const {
  const std::size_t nc = static_cast<std::size_t>(m_classifier.classCount());
  const std::size_t n = m_data.cellArea.size();
  ClassSums s;
  s.byClass.assign(nc, {});
  s.frames.assign(nc, 0);
  std::vector<std::vector<std::size_t>> byClass(nc);
  for (std::size_t f : frames) byClass[static_cast<std::size_t>(m_classifier.index(m_data.trainFrames()[f].cls))].push_back(f);
  for (std::size_t c = 0; c < nc; ++c) {
    s.frames[c] = static_cast<std::uint32_t>(byClass[c].size());
    if (byClass[c].empty()) continue;
    s.byClass[c].assign(n, CellCounts{});
  }
  // Parallel over blocks of cells: each worker sums every chosen frame over its block.
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 512), [&](const tbb::blocked_range<std::size_t>& r) {
    std::vector<std::uint64_t> sa(r.size()), ua(r.size());
    for (std::size_t c = 0; c < nc; ++c) {
      if (byClass[c].empty()) continue;
      std::fill(sa.begin(), sa.end(), 0);
      std::fill(ua.begin(), ua.end(), 0);
      for (std::size_t f : byClass[c]) {
        const auto& tf = m_data.trainFrames()[f];
        (clipped ? tf.roiCounts : tf.counts).addTo(r.begin(), r.end(), sa.data(), ua.data());
      }
      const std::uint64_t fr = byClass[c].size();
      for (std::size_t i = 0; i < r.size(); ++i) {
        CellCounts& cc = s.byClass[c][r.begin() + i];
        const std::uint64_t area = clipped ? m_data.roiArea[r.begin() + i] : m_data.cellArea[r.begin() + i];
        cc.safe = sa[i];
        cc.unsafe = ua[i];
        cc.unannotated = area * fr - sa[i] - ua[i];
      }
    }
  });
  return s;
}

std::vector<std::vector<CellCounts>> SweepEvaluator::classGrids(const ClassSums& sums, GridMode mode,
                                                                std::uint32_t shrinkFrames) const {
  const std::size_t nc = sums.byClass.size();
  const std::size_t n = m_data.cellArea.size();
  std::vector<CellCounts> pooled(n);
  std::uint32_t pooledFrames = 0;
  std::vector<bool> has(nc);
  for (std::size_t c = 0; c < nc; ++c) {
    has[c] = sums.frames[c] > 0;
    if (!has[c]) continue;
    pooledFrames += sums.frames[c];
    for (std::size_t i = 0; i < n; ++i) pooled[i] += sums.byClass[c][i];
  }
  std::vector<std::vector<CellCounts>> out(nc);
  for (std::size_t c = 0; c < nc; ++c) {
    if (pooledFrames == 0) {
      out[c].assign(n, CellCounts{});
      continue;
    }
    const MovementClass mc = m_classifier.fromIndex(static_cast<int>(c));
    if (mode == GridMode::Single) {
      out[c] = pooled;
    } else if (mode == GridMode::Shrink && shrinkFrames > 0) {
      out[c] = has[c] ? combineCells(sums.byClass[c], sums.frames[c], pooled, pooledFrames, mode, shrinkFrames) : pooled;
    } else {
      const MovementClass serve = *servingClass(mc, has, m_classifier);
      out[c] = sums.byClass[static_cast<std::size_t>(m_classifier.index(serve))];
    }
  }
  return out;
}

SweepEvaluator::GoldSums SweepEvaluator::sumGold(const std::vector<std::size_t>& excludeTrain) const {
  const std::size_t nc = static_cast<std::size_t>(m_classifier.classCount());
  const std::size_t n = m_data.cellArea.size();
  GoldSums g;
  g.safe.assign(nc, {});
  g.unsafe.assign(nc, {});
  g.frames.assign(nc, 0);
  std::vector<std::vector<std::size_t>> byClass(nc);
  for (std::size_t t = 0; t < m_data.testFrames().size(); ++t) {
    const auto& tf = m_data.testFrames()[t];
    if (tf.trainIndex >= 0 &&
        std::binary_search(excludeTrain.begin(), excludeTrain.end(), static_cast<std::size_t>(tf.trainIndex)))
      continue;
    byClass[static_cast<std::size_t>(m_classifier.index(tf.cls))].push_back(t);
  }
  for (std::size_t c = 0; c < nc; ++c) {
    g.frames[c] = static_cast<std::uint32_t>(byClass[c].size());
    g.totalFrames += byClass[c].size();
    if (byClass[c].empty()) continue;
    g.safe[c].assign(n, 0);
    g.unsafe[c].assign(n, 0);
  }
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 512), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t c = 0; c < nc; ++c)
      for (std::size_t t : byClass[c]) {
        m_data.testFrames()[t].gold.addTo(r.begin(), r.end(), g.safe[c].data() + r.begin(), g.unsafe[c].data() + r.begin());
      }
  });
  return g;
}

SweepEvaluator::GoldSums SweepEvaluator::sumTrainingAsGold(const std::vector<std::size_t>& frames) const {
  const ClassSums s = sumTraining(frames, true);
  GoldSums g;
  const std::size_t nc = s.byClass.size();
  g.safe.assign(nc, {});
  g.unsafe.assign(nc, {});
  g.frames = s.frames;
  for (std::size_t c = 0; c < nc; ++c) {
    g.totalFrames += s.frames[c];
    for (const CellCounts& cc : s.byClass[c]) {
      g.safe[c].push_back(cc.safe);
      g.unsafe[c].push_back(cc.unsafe);
    }
  }
  return g;
}

SweepTally SweepEvaluator::evaluate(const std::vector<std::vector<CellCounts>>& grids, const GoldSums& gold,
                                    const ThresholdRule& rule) const {
  SweepTally t;
  const std::size_t n = m_data.cellArea.size();
  for (std::size_t c = 0; c < grids.size(); ++c) {
    if (gold.frames[c] == 0) continue;
    std::uint64_t g = 0, cl = 0, co = 0, si = 0, sa = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint64_t gs = gold.safe[c][i], gu = gold.unsafe[c][i];
      const std::uint64_t silent = static_cast<std::uint64_t>(m_data.roiArea[i]) * gold.frames[c] - gs - gu;
      g += gs + gu;
      si += silent;
      const CellClass k = rule.classify(grids[c][i], m_options.weights);
      if (k == CellClass::Unsure) continue;
      cl += gs + gu;
      co += k == CellClass::Safe ? gs : gu;
      sa += silent;
    }
    t.gold += static_cast<double>(g);
    t.classified += static_cast<double>(cl);
    t.correct += static_cast<double>(co);
    t.silent += static_cast<double>(si);
    t.silentAnnotated += static_cast<double>(sa);
  }
  return t;
}

AccuracyCurve SweepEvaluator::curve(const std::vector<std::vector<CellCounts>>& grids, const GoldSums& gold) const {
  struct Entry {
    double confidence;
    double gold, correct;
  };
  std::vector<Entry> entries;
  AccuracyCurve out;
  const std::size_t n = m_data.cellArea.size();
  for (std::size_t c = 0; c < grids.size(); ++c) {
    if (gold.frames[c] == 0) continue;
    for (std::size_t i = 0; i < n; ++i) {
      const double gs = static_cast<double>(gold.safe[c][i]), gu = static_cast<double>(gold.unsafe[c][i]);
      if (gs + gu == 0) continue;
      out.gold += gs + gu;
      const double v = cellValue(grids[c][i], m_options.weights);
      if (std::isnan(v)) continue;
      // Safe iff v ≥ 0.5 whatever the threshold (see AccuracyCurve).
      entries.push_back({std::max(v, 1 - v), gs + gu, v >= 0.5 ? gs : gu});
    }
  }
  std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) { return a.confidence > b.confidence; });
  double cl = 0, co = 0;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    cl += entries[i].gold;
    co += entries[i].correct;
    if (i + 1 == entries.size() || entries[i + 1].confidence != entries[i].confidence)
      out.points.push_back({entries[i].confidence, cl, co});
  }
  return out;
}

std::uint32_t SweepEvaluator::chooseShrinkFrames(const std::vector<std::size_t>& frames) const {
  // Two folds per class by alternation (frames are in drive order, so each fold spans the drive).
  std::map<MovementClass, std::vector<std::size_t>> byClass;
  for (std::size_t f : frames) byClass[m_data.trainFrames()[f].cls].push_back(f);
  std::vector<std::size_t> fold[2];
  for (const auto& [c, v] : byClass)
    for (std::size_t i = 0; i < v.size(); ++i) fold[i % 2].push_back(v[i]);
  for (auto& f : fold) std::sort(f.begin(), f.end());
  if (fold[0].empty() || fold[1].empty()) return m_options.shrinkCandidates.empty() ? 0 : m_options.shrinkCandidates.front();
  const ClassSums train[2] = {sumTraining(fold[0]), sumTraining(fold[1])};
  const GoldSums held[2] = {sumTrainingAsGold(fold[1]), sumTrainingAsGold(fold[0])};
  std::uint32_t best = 0;
  double bestScore = -1;
  for (std::uint32_t k : m_options.shrinkCandidates) {
    double score = 0;
    int count = 0;
    for (int f = 0; f < 2; ++f) {
      const AccuracyCurve cv = curve(classGrids(train[f], GridMode::Shrink, k), held[f]);
      for (double level : m_options.completenessLevels) {
        const double a = cv.accuracyAt(level);
        // A level the curve cannot reach counts as chance: it must not favour a k.
        score += std::isnan(a) ? 0.5 : a;
        ++count;
      }
    }
    score /= std::max(count, 1);
    if (score > bestScore + 1e-12) {
      bestScore = score;
      best = k;
    }
  }
  return best;
}

// ------------------------------------------------------------ the sweep

namespace {

struct Acc {
  std::vector<double> v;
  void add(double x) {
    if (!std::isnan(x)) v.push_back(x);
  }
  SweepStat stat() const { return SweepStat::of(v); }
};

}  // namespace

SweepResult runSweep(const SweepData& data, const SweepOptions& options, const JobControl& job) {
  const auto t0 = std::chrono::steady_clock::now();
  SweepEvaluator ev(data, options);
  SweepResult result;
  result.trainFrames = data.trainFrames().size();
  result.testFrames = data.testFrames().size();
  result.overlap = data.overlap();
  std::vector<ThresholdRule> rules;
  for (double t : options.thresholds) rules.emplace_back(t);
  const auto byClass = ev.trainByClass();
  const SweepEvaluator::GoldSums allGold = ev.sumGold({});
  const std::vector<std::string> protocols = result.overlap ? std::vector<std::string>{"thesis", "honest"}
                                                            : std::vector<std::string>{"thesis"};
  // Keyed by (mode, protocol, subsample index, threshold/level index).
  std::map<std::tuple<int, int, std::size_t, std::size_t>, Acc> acc, comp, silent, eqc;
  const std::size_t total = options.subsamples.size() * static_cast<std::size_t>(options.repeats);
  std::size_t done = 0;
  for (std::size_t si = 0; si < options.subsamples.size(); ++si) {
    for (int rep = 0; rep < options.repeats; ++rep) {
      if (job.stopRequested()) throw JobCancelled{};
      const std::uint64_t seed = options.seed * 1000003ull + static_cast<std::uint64_t>(rep);
      const auto draw = subsampleByClass(byClass, options.subsamples[si], seed);
      std::vector<std::size_t> chosen;
      for (const auto& [c, v] : draw) chosen.insert(chosen.end(), v.begin(), v.end());
      std::sort(chosen.begin(), chosen.end());
      const auto sums = ev.sumTraining(chosen);
      std::optional<SweepEvaluator::GoldSums> honestGold;
      if (result.overlap) honestGold = ev.sumGold(chosen);
      for (std::size_t mi = 0; mi < options.modes.size(); ++mi) {
        const GridMode mode = options.modes[mi];
        std::uint32_t k = 0;
        if (mode == GridMode::Shrink) {
          k = ev.chooseShrinkFrames(chosen);
          result.shrinkChosen.emplace_back(options.subsamples[si], k);
        }
        const auto grids = ev.classGrids(sums, mode, k);
        for (std::size_t pi = 0; pi < protocols.size(); ++pi) {
          const SweepEvaluator::GoldSums& gold = pi == 0 ? allGold : *honestGold;
          const bool na = gold.totalFrames == 0;
          const auto key = [&](std::size_t j) { return std::make_tuple(static_cast<int>(mi), static_cast<int>(pi), si, j); };
          for (std::size_t ti = 0; ti < rules.size(); ++ti) {
            auto& a = acc[key(ti)];
            auto& c = comp[key(ti)];
            auto& s = silent[key(ti)];
            if (na) continue;
            const SweepTally t = ev.evaluate(grids, gold, rules[ti]);
            a.add(t.accuracy());
            c.add(t.completeness());
            s.add(t.silent > 0 ? t.silentAnnotated / t.silent : kNaN);
          }
          const AccuracyCurve cv = na ? AccuracyCurve{} : ev.curve(grids, gold);
          for (std::size_t li = 0; li < options.completenessLevels.size(); ++li) {
            auto& e = eqc[key(li)];
            if (!na) e.add(cv.accuracyAt(options.completenessLevels[li]));
          }
        }
      }
      job.report(++done, total);
    }
  }
  for (std::size_t mi = 0; mi < options.modes.size(); ++mi)
    for (std::size_t pi = 0; pi < protocols.size(); ++pi)
      for (std::size_t si = 0; si < options.subsamples.size(); ++si) {
        const auto key = [&](std::size_t j) { return std::make_tuple(static_cast<int>(mi), static_cast<int>(pi), si, j); };
        for (std::size_t ti = 0; ti < rules.size(); ++ti) {
          SweepPoint p;
          p.mode = options.modes[mi];
          p.protocol = protocols[pi];
          p.subsample = options.subsamples[si];
          p.threshold = options.thresholds[ti];
          p.accuracy = acc[key(ti)].stat();
          p.completeness = comp[key(ti)].stat();
          p.silentAnnotated = silent[key(ti)].stat();
          result.points.push_back(p);
        }
        for (std::size_t li = 0; li < options.completenessLevels.size(); ++li) {
          EqualCompletenessPoint e;
          e.mode = options.modes[mi];
          e.protocol = protocols[pi];
          e.subsample = options.subsamples[si];
          e.completeness = options.completenessLevels[li];
          e.accuracy = eqc[key(li)].stat();
          result.equalCompleteness.push_back(e);
        }
      }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

// ------------------------------------------------------------ output

namespace {

nlohmann::json num(double v) { return std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(v); }

std::string pct(double v) {
  if (std::isnan(v)) return "    n/a";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%6.2f%%", 100 * v);
  return buf;
}

}  // namespace

std::string SweepPoint::modeName() const { return annotator.empty() ? gridModeName(mode) : annotator; }
std::string EqualCompletenessPoint::modeName() const { return annotator.empty() ? gridModeName(mode) : annotator; }

nlohmann::json SweepResult::toJson() const {
  nlohmann::json j;
  j["train_frames"] = trainFrames;
  j["test_frames"] = testFrames;
  j["overlap"] = overlap;
  j["seconds"] = seconds;
  nlohmann::json pts = nlohmann::json::array();
  for (const SweepPoint& p : points)
    pts.push_back({{"mode", p.modeName()},
                   {"protocol", p.protocol},
                   {"subsample", p.subsample},
                   {"threshold", p.threshold},
                   {"accuracy", num(p.accuracy.mean)},
                   {"accuracy_std", num(p.accuracy.std)},
                   {"completeness", num(p.completeness.mean)},
                   {"completeness_std", num(p.completeness.std)},
                   {"silent_annotated", num(p.silentAnnotated.mean)},
                   {"repeats", p.accuracy.n}});
  j["points"] = pts;
  nlohmann::json eq = nlohmann::json::array();
  for (const EqualCompletenessPoint& e : equalCompleteness)
    eq.push_back({{"mode", e.modeName()},
                  {"protocol", e.protocol},
                  {"subsample", e.subsample},
                  {"completeness", e.completeness},
                  {"accuracy", num(e.accuracy.mean)},
                  {"accuracy_std", num(e.accuracy.std)},
                  {"repeats", e.accuracy.n}});
  j["equal_completeness"] = eq;
  nlohmann::json k = nlohmann::json::array();
  for (const auto& [r, kk] : shrinkChosen) k.push_back({{"subsample", r}, {"shrink_frames", kk}});
  j["shrink_chosen"] = k;
  return j;
}

std::string SweepResult::toCsv() const {
  std::ostringstream o;
  o << "mode,protocol,subsample,threshold,accuracy,accuracy_std,completeness,completeness_std,silent_annotated\n";
  auto f = [](double v) { return std::isnan(v) ? std::string() : std::to_string(v); };
  for (const SweepPoint& p : points)
    o << p.modeName() << ',' << p.protocol << ',' << p.subsample << ',' << p.threshold << ',' << f(p.accuracy.mean)
      << ',' << f(p.accuracy.std) << ',' << f(p.completeness.mean) << ',' << f(p.completeness.std) << ','
      << f(p.silentAnnotated.mean) << '\n';
  return o.str();
}

std::string SweepResult::toText() const {
  std::ostringstream o;
  o << "train frames " << trainFrames << ", test frames " << testFrames << (overlap ? " (same frames: thesis and honest protocols)" : "")
    << "\n";
  std::vector<std::pair<std::string, std::string>> groups;
  for (const SweepPoint& p : points)
    if (std::find(groups.begin(), groups.end(), std::make_pair(p.modeName(), p.protocol)) == groups.end())
      groups.emplace_back(p.modeName(), p.protocol);
  for (const auto& [mode, protocol] : groups) {
    std::vector<double> ths, rs;
    for (const SweepPoint& p : points) {
      if (p.modeName() != mode || p.protocol != protocol) continue;
      if (std::find(ths.begin(), ths.end(), p.threshold) == ths.end()) ths.push_back(p.threshold);
      if (std::find(rs.begin(), rs.end(), p.subsample) == rs.end()) rs.push_back(p.subsample);
    }
    for (int which = 0; which < 2; ++which) {
      o << "\n" << (which == 0 ? "Accuracy" : "Completeness") << " — mode " << mode << ", protocol " << protocol
        << " (rows sub-sample rate, columns threshold; mean over repeats)\n  rate ";
      for (double t : ths) o << "  " << std::to_string(t).substr(0, 5);
      o << "\n";
      for (double r : rs) {
        o << "  " << std::to_string(r).substr(0, 4);
        for (double t : ths)
          for (const SweepPoint& p : points)
            if (p.modeName() == mode && p.protocol == protocol && p.subsample == r && p.threshold == t)
              o << ' ' << pct(which == 0 ? p.accuracy.mean : p.completeness.mean);
        o << "\n";
      }
    }
  }
  o << "\nAccuracy at equal completeness (interpolated; mean ± std over repeats)\n";
  for (const EqualCompletenessPoint& e : equalCompleteness)
    o << "  " << e.modeName() << ' ' << e.protocol << " r=" << e.subsample << " @" << static_cast<int>(std::lround(100 * e.completeness))
      << "%: " << pct(e.accuracy.mean) << " ± " << (std::isnan(e.accuracy.std) ? std::string("n/a") : pct(e.accuracy.std)) << "\n";
  return o.str();
}

cv::Mat plotSweep(const SweepResult& result) {
  // One panel per (mode, protocol): accuracy (solid) and completeness (dashed
  // as dots) against threshold, one colour per sub-sample rate (Figures 45, 47, 50).
  std::vector<std::pair<std::string, std::string>> groups;
  std::vector<double> rs;
  for (const SweepPoint& p : result.points) {
    if (std::find(groups.begin(), groups.end(), std::make_pair(p.modeName(), p.protocol)) == groups.end())
      groups.emplace_back(p.modeName(), p.protocol);
    if (std::find(rs.begin(), rs.end(), p.subsample) == rs.end()) rs.push_back(p.subsample);
  }
  const int pw = 420, ph = 320, margin = 40;
  cv::Mat img(ph * std::max<int>(1, static_cast<int>(groups.size())), pw, CV_8UC3, cv::Scalar(255, 255, 255));
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const int oy = static_cast<int>(g) * ph;
    const cv::Rect area(margin, oy + 25, pw - margin - 10, ph - 25 - margin);
    cv::rectangle(img, area, cv::Scalar(0, 0, 0));
    cv::putText(img, groups[g].first + " / " + groups[g].second + ": accuracy (line), completeness (dots) vs threshold",
                {5, oy + 15}, cv::FONT_HERSHEY_SIMPLEX, 0.38, cv::Scalar(0, 0, 0));
    for (int k = 0; k <= 4; ++k) {
      const int y = area.y + area.height - k * area.height / 4;
      cv::putText(img, std::to_string(k * 25) + "%", {2, y + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.33, cv::Scalar(0, 0, 0));
    }
    cv::putText(img, "0.5", {area.x - 5, area.y + area.height + 14}, cv::FONT_HERSHEY_SIMPLEX, 0.35, cv::Scalar(0, 0, 0));
    cv::putText(img, "1.0", {area.x + area.width - 12, area.y + area.height + 14}, cv::FONT_HERSHEY_SIMPLEX, 0.35, cv::Scalar(0, 0, 0));
    for (std::size_t ri = 0; ri < rs.size(); ++ri) {
      const double hue = 170.0 * static_cast<double>(ri) / std::max<double>(1, static_cast<double>(rs.size() - 1));
      cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(hue, 255, 200)), bgr;
      cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
      const cv::Scalar col(bgr.at<cv::Vec3b>(0, 0)[0], bgr.at<cv::Vec3b>(0, 0)[1], bgr.at<cv::Vec3b>(0, 0)[2]);
      std::vector<cv::Point> line;
      for (const SweepPoint& p : result.points) {
        if (p.modeName() != groups[g].first || p.protocol != groups[g].second || p.subsample != rs[ri]) continue;
        const int x = area.x + static_cast<int>((p.threshold - 0.5) / 0.5 * area.width);
        if (!std::isnan(p.accuracy.mean)) line.emplace_back(x, area.y + area.height - static_cast<int>(p.accuracy.mean * area.height));
        if (!std::isnan(p.completeness.mean))
          cv::circle(img, {x, area.y + area.height - static_cast<int>(p.completeness.mean * area.height)}, 2, col, cv::FILLED);
      }
      if (line.size() > 1) cv::polylines(img, line, false, col, 1, cv::LINE_AA);
      cv::putText(img, "r=" + std::to_string(rs[ri]).substr(0, 4), {area.x + 5 + 45 * static_cast<int>(ri % 8), area.y + area.height + 28},
                  cv::FONT_HERSHEY_SIMPLEX, 0.33, col);
    }
  }
  return img;
}

SweepStat SweepStat::of(const std::vector<double>& v) {
  SweepStat s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) {
    s.mean = s.std = kNaN;
    return s;
  }
  double m = 0;
  for (double x : v) m += x;
  m /= static_cast<double>(v.size());
  double q = 0;
  for (double x : v) q += (x - m) * (x - m);
  s.mean = m;
  s.std = v.size() > 1 ? std::sqrt(q / static_cast<double>(v.size() - 1)) : 0;
  return s;
}

}  // namespace digihead
