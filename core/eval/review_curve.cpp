#include "eval/review_curve.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <functional>
#include <limits>
#include <map>
#include <numeric>
#include <random>
#include <sstream>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "annotate/representative_frame.h"
#include "common/enum_names.h"
#include "drive/drive.h"
#include "drive/frame_source.h"
#include "eval/appearance_evaluation.h"

namespace digihead {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr std::size_t kRepresentativeCompared = 500;  // frames compared for the first pick: bounded on long drives

double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// The curve over all frames: the hand frames' gold pixels (`hand`) are
/// classified and correct at a confidence above every auto pixel's.
AccuracyCurve withHandPixels(const AccuracyCurve& autoCurve, double hand) {
  AccuracyCurve out;
  out.gold = autoCurve.gold + hand;
  if (hand > 0) out.points.push_back({std::numeric_limits<double>::infinity(), hand, hand});
  for (const CurvePoint& p : autoCurve.points) out.points.push_back({p.threshold, p.classified + hand, p.correct + hand});
  return out;
}

SweepTally withHandPixels(SweepTally t, double hand) {
  t.gold += hand;
  t.classified += hand;
  t.correct += hand;
  return t;
}

/// One pixel's doubt: 1 when unsure (within `band` of 0.5), or its expected error min(P, 1 − P).
double pixelDoubt(double p, RegionDoubt measure, double band) {
  if (std::isnan(p)) return measure == RegionDoubt::ExpectedError ? 0.5 : 1;
  return measure == RegionDoubt::ExpectedError ? std::min(p, 1 - p) : (std::abs(p - 0.5) < band ? 1 : 0);
}

/// The mean pixel doubt over a frame's scored pixels.
double blockDoubt(const std::vector<AppearanceBlockScore>& blocks, RegionDoubt measure, double band) {
  double sum = 0, all = 0;
  for (const AppearanceBlockScore& b : blocks) {
    const double px = static_cast<double>(b.safe) + b.unsafe + b.silent;
    all += px;
    sum += px * pixelDoubt(static_cast<double>(b.confidence) / ThresholdRule::kScale, measure, band);
  }
  return all > 0 ? sum / all : 0;
}

/// The same for a grid: ROI cells without a value are fully doubtful.
double gridDoubt(const std::vector<CellCounts>& grid, const SweepData& data, const GridWeights& w, RegionDoubt measure,
                 double band) {
  double sum = 0, all = 0;
  for (std::size_t i = 0; i < grid.size(); ++i) {
    const double px = data.roiArea[i];
    all += px;
    sum += px * pixelDoubt(cellValue(grid[i], w), measure, band);
  }
  return all > 0 ? sum / all : 0;
}

/// One step of the loop: the annotator retrained on `hand` (train indices,
/// ascending), the drive scored, and each frame's doubt (by test index; NaN
/// for hand frames).
struct StepResult {
  AccuracyCurve autoCurve;
  SweepTally tally;
  std::vector<double> doubt;
};

class ReviewSimulation {
 public:
  ReviewSimulation(const SweepData& data, const std::vector<SweepTrainDrive>& train, const std::vector<SweepTestDrive>& test,
                   const SweepOptions& sweep, const ReviewCurveOptions& options)
      : m_data(data), m_train(train), m_test(test), m_sweep(sweep), m_options(options), m_evaluator(data, sweep),
        m_classifier(sweep.classes) {}

  StepResult step(const std::vector<std::size_t>& hand, const JobControl& job) const {
    return m_options.annotator == Annotator::Grid ? gridStep(hand) : appearanceStep(hand, job);
  }

  /// Gold pixels of the hand frames (their test frames).
  double handPixels(const std::vector<std::size_t>& hand) const {
    double px = 0;
    for (const SweepData::TestFrame& tf : m_data.testFrames())
      if (isHand(tf, hand)) px += static_cast<double>(tf.gold.totalSafe() + tf.gold.totalUnsafe());
    return px;
  }

 private:
  StepResult gridStep(const std::vector<std::size_t>& hand) const {
    const std::uint32_t k = m_options.gridMode == GridMode::Shrink ? m_evaluator.chooseShrinkFrames(hand) : 0;
    const auto grids = m_evaluator.classGrids(m_evaluator.sumTraining(hand), m_options.gridMode, k);
    const SweepEvaluator::GoldSums gold = m_evaluator.sumGold(hand);
    StepResult r;
    r.autoCurve = m_evaluator.curve(grids, gold);
    r.tally = m_evaluator.evaluate(grids, gold, ThresholdRule(m_options.threshold));
    std::vector<double> classDoubt(grids.size());
    for (std::size_t c = 0; c < grids.size(); ++c)
      classDoubt[c] = gridDoubt(grids[c], m_data, m_sweep.weights, m_options.regionDoubt, m_options.doubt.unsureBand);
    r.doubt.assign(m_data.testFrames().size(), kNaN);
    for (std::size_t t = 0; t < m_data.testFrames().size(); ++t) {
      const SweepData::TestFrame& tf = m_data.testFrames()[t];
      if (isHand(tf, hand)) continue;
      r.doubt[t] = classDoubt[static_cast<std::size_t>(m_classifier.index(tf.cls))];
    }
    return r;
  }

  StepResult appearanceStep(const std::vector<std::size_t>& hand, const JobControl& job) const {
    const std::vector<std::size_t> scored = heldOutTestFrames(m_data, hand);
    std::optional<AppearanceModel> trained;
    try {
      trained = trainSweepDrawModel(m_data, m_train, hand, m_options.appearance, 0, m_sweep.classes, job);
    } catch (const std::invalid_argument&) {
      // The hand frames hold one label only (a frame all road): no classifier
      // can be trained yet, so the other frames stay unannotated and all doubtful.
      return untrainedStep(scored);
    }
    // Scored in chunks and folded into the curve's points, so memory holds
    // one chunk's block scores (≈ 150 kB a 640×480 frame), not the drive's.
    // The curve is the one of all frames at once: its points are sums over
    // blocks of equal confidence, and integer counts add exactly in doubles.
    const ThresholdRule rule(m_options.threshold);
    std::map<double, std::pair<double, double>, std::greater<>> byConfidence;  // → (classified, correct)
    StepResult r;
    r.doubt.assign(m_data.testFrames().size(), kNaN);
    for (std::size_t begin = 0; begin < scored.size(); begin += kChunkFrames) {
      const std::vector<std::size_t> chunk(scored.begin() + static_cast<std::ptrdiff_t>(begin),
                                           scored.begin() + static_cast<std::ptrdiff_t>(std::min(scored.size(), begin + kChunkFrames)));
      const AppearanceScores scores = scoreAppearanceBlocks(*trained, m_data, m_test, chunk, m_sweep.roi, job);
      const AccuracyCurve curve = scores.curve(m_options.annotator);
      r.autoCurve.gold += curve.gold;
      CurvePoint before;
      for (const CurvePoint& p : curve.points) {
        auto& [classified, correct] = byConfidence[p.threshold];
        classified += p.classified - before.classified;
        correct += p.correct - before.correct;
        before = p;
      }
      const SweepTally t = scores.tally(m_options.annotator, rule);
      r.tally.gold += t.gold;
      r.tally.classified += t.classified;
      r.tally.correct += t.correct;
      r.tally.silent += t.silent;
      r.tally.silentAnnotated += t.silentAnnotated;
      const auto& blocks = m_options.annotator == Annotator::Combined ? scores.combined : scores.classifier;
      for (std::size_t i = 0; i < chunk.size(); ++i)
        r.doubt[chunk[i]] = blockDoubt(blocks[i], m_options.regionDoubt, m_options.doubt.unsureBand);
    }
    double classified = 0, correct = 0;
    for (const auto& [threshold, counts] : byConfidence) {
      classified += counts.first;
      correct += counts.second;
      r.autoCurve.points.push_back({threshold, classified, correct});
    }
    return r;
  }

  static constexpr std::size_t kChunkFrames = 64;

  StepResult untrainedStep(const std::vector<std::size_t>& scored) const {
    StepResult r;
    for (std::size_t t : scored) {
      const SweepData::TestFrame& tf = m_data.testFrames()[t];
      r.autoCurve.gold += static_cast<double>(tf.gold.totalSafe() + tf.gold.totalUnsafe());
    }
    r.tally.gold = r.autoCurve.gold;
    r.doubt.assign(m_data.testFrames().size(), kNaN);
    for (std::size_t t : scored) r.doubt[t] = 1;
    return r;
  }

  static bool isHand(const SweepData::TestFrame& tf, const std::vector<std::size_t>& hand) {
    return tf.trainIndex >= 0 && std::binary_search(hand.begin(), hand.end(), static_cast<std::size_t>(tf.trainIndex));
  }

  const SweepData& m_data;
  const std::vector<SweepTrainDrive>& m_train;
  const std::vector<SweepTestDrive>& m_test;
  const SweepOptions& m_sweep;
  const ReviewCurveOptions& m_options;
  SweepEvaluator m_evaluator;
  MovementClassifier m_classifier;
};

ReviewCurvePoint scorePoint(const StepResult& s, double hand, const ReviewCurveOptions& o) {
  ReviewCurvePoint p;
  const AccuracyCurve all = withHandPixels(s.autoCurve, hand);
  for (double level : o.completenessLevels) p.accuracyAt.push_back(all.accuracyAt(level));
  p.accuracyAtTarget = all.accuracyAt(o.targetCompleteness);
  p.autoAccuracyAtTarget = s.autoCurve.accuracyAt(o.targetCompleteness);
  p.atThreshold = withHandPixels(s.tally, hand);
  return p;
}

/// n pool positions spread evenly: the middle of each of n equal parts.
std::vector<std::size_t> spreadPositions(std::size_t pool, std::size_t n) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < n; ++i) out.push_back((2 * i + 1) * pool / (2 * n));
  return out;
}

std::string pct(double v) {
  if (std::isnan(v)) return "n/a";
  std::ostringstream o;
  o << std::fixed << std::setprecision(2) << 100 * v << "%";
  return o.str();
}

nlohmann::json numberOrNull(double v) { return std::isnan(v) ? nlohmann::json() : nlohmann::json(v); }

/// The fewest hand frames whose accuracy at the target completeness reaches `level`.
std::optional<int> firstReaching(const std::vector<ReviewCurvePoint>& points, double level) {
  for (const ReviewCurvePoint& p : points)
    if (p.accuracyAtTarget >= level) return p.handFrames;
  return std::nullopt;
}

}  // namespace

constexpr EnumName<ReviewOrderKind> kReviewOrderNames[] = {
    {ReviewOrderKind::Doubt, "doubt"}, {ReviewOrderKind::Sequential, "sequential"}, {ReviewOrderKind::Random, "random"}};
constexpr EnumName<RegionDoubt> kRegionDoubtNames[] = {{RegionDoubt::UnsureShare, "unsure"},
                                                       {RegionDoubt::ExpectedError, "expected-error"}};
constexpr EnumName<FirstFrame> kFirstFrameNames[] = {{FirstFrame::Middle, "middle"},
                                                     {FirstFrame::Representative, "representative"}};

std::string reviewOrderKindName(ReviewOrderKind order) { return enumName(kReviewOrderNames, order); }

// "unsure" also for an out-of-range value, as before the table.
std::string regionDoubtName(RegionDoubt measure) { return enumName(kRegionDoubtNames, measure, "unsure"); }

RegionDoubt parseRegionDoubt(const std::string& name) {
  return enumFromName(kRegionDoubtNames, name, "region doubt", "unsure or expected-error");
}

std::string firstFrameName(FirstFrame rule) { return enumName(kFirstFrameNames, rule); }

FirstFrame parseFirstFrame(const std::string& name) {
  return enumFromName(kFirstFrameNames, name, "first frame", "middle or representative");
}

ReviewOrderKind parseReviewOrderKind(const std::string& name) {
  return enumFromName(kReviewOrderNames, name, "review order", "doubt, sequential or random");
}

std::optional<double> ReviewCurves::doubtOverSequential() const {
  std::optional<int> d, s;
  for (const ReviewCurve& c : curves) {
    if (c.order == ReviewOrderKind::Doubt) d = c.handFramesToTarget;
    if (c.order == ReviewOrderKind::Sequential) s = c.handFramesToTarget;
  }
  if (!d || !s) return std::nullopt;
  return static_cast<double>(*d) / *s;
}

ReviewCurves runReviewCurves(const SweepData& data, const std::vector<SweepTrainDrive>& train,
                             const std::vector<SweepTestDrive>& test, const SweepOptions& sweep,
                             const ReviewCurveOptions& options, const JobControl& job) {
  const auto t0 = Clock::now();
  if (train.size() != 1 || test.size() != 1 || train[0].drive != test[0].drive)
    throw std::invalid_argument("review-curve simulates one drive: its gold masks both train and are scored");
  if (options.annotator != Annotator::Grid && options.appearance.block != sweep.cell)
    throw std::invalid_argument("the classifier's block must equal the cell size");
  if (options.maxHandFrames < 1) throw std::invalid_argument("the most hand frames must be at least 1");
  if (options.every < 1) throw std::invalid_argument("the pool's step (every) must be at least 1");
  if (!(options.targetCompleteness > 0 && options.targetCompleteness <= 1))
    throw std::invalid_argument("the target completeness must be in (0, 1]");

  // The pool: train frames (in drive order) that are also scored, every k-th.
  std::vector<std::size_t> testOfTrain(data.trainFrames().size(), SIZE_MAX);
  for (std::size_t t = 0; t < data.testFrames().size(); ++t)
    if (data.testFrames()[t].trainIndex >= 0) testOfTrain[static_cast<std::size_t>(data.testFrames()[t].trainIndex)] = t;
  std::vector<std::size_t> pool;
  for (std::size_t i = 0; i < data.trainFrames().size(); ++i)
    if (testOfTrain[i] != SIZE_MAX && data.trainFrames()[i].frame % options.every == 0) pool.push_back(i);
  std::sort(pool.begin(), pool.end(), [&](std::size_t a, std::size_t b) { return data.trainFrames()[a].frame < data.trainFrames()[b].frame; });
  if (pool.empty()) throw std::invalid_argument("no frame with a gold mask to paint (check --every and the gold folder)");
  std::map<int, std::size_t> poolOfFrame;  // the review queue names frames; the first train frame of each
  for (std::size_t i : pool) poolOfFrame.emplace(data.trainFrames()[i].frame, i);

  ReviewCurves out;
  out.annotator = annotatorName(options.annotator);
  out.regionDoubt = regionDoubtName(options.regionDoubt);
  out.firstFrame = firstFrameName(options.firstFrame);
  out.levels = options.completenessLevels;
  out.reachLevels = options.reachLevels;
  out.targetAccuracy = options.targetAccuracy;
  out.targetCompleteness = options.targetCompleteness;
  out.threshold = options.threshold;
  out.frames = data.testFrames().size();
  out.pool = pool.size();
  const std::size_t steps = std::min(pool.size(), static_cast<std::size_t>(options.maxHandFrames));
  // The Doubt order's first frame: nothing is known before any painting but what the frames look like.
  std::size_t doubtFirst = pool[pool.size() / 2];
  if (options.firstFrame == FirstFrame::Representative &&
      std::find(options.orders.begin(), options.orders.end(), ReviewOrderKind::Doubt) != options.orders.end()) {
    std::vector<int> candidates;
    for (std::size_t i : pool) candidates.push_back(data.trainFrames()[i].frame);
    const std::unique_ptr<FrameSource> frames = Drive::open(train[0].drive).openFrames();
    const int frame = representativeFrame(*frames, candidates, sweep.roi, kRepresentativeCompared, {{}, job.stop});
    doubtFirst = poolOfFrame.at(frame);
  }
  const ReviewSimulation sim(data, train, test, sweep, options);
  const std::size_t total = steps * options.orders.size();
  std::size_t done = 0;

  for (ReviewOrderKind order : options.orders) {
    ReviewCurve curve;
    curve.order = order;
    std::vector<std::size_t> shuffled = pool;
    std::mt19937_64 rng(options.seed);
    std::shuffle(shuffled.begin(), shuffled.end(), rng);
    std::vector<std::size_t> hand;   // train indices, ascending
    std::vector<double> lastDoubt;   // Doubt: the previous step's doubt by test index
    for (std::size_t n = 1; n <= steps; ++n) {
      if (job.stopRequested()) throw JobCancelled{};
      const auto ts = Clock::now();
      int added = -1;
      switch (order) {
        case ReviewOrderKind::Sequential: {
          hand.clear();
          for (std::size_t pos : spreadPositions(pool.size(), n)) hand.push_back(pool[pos]);
          break;
        }
        case ReviewOrderKind::Random:
          hand.push_back(shuffled[n - 1]);
          added = data.trainFrames()[hand.back()].frame;
          break;
        case ReviewOrderKind::Doubt: {
          std::size_t next = doubtFirst;
          if (n > 1) {
            std::vector<FrameEvidence> evidence;
            std::vector<int> handFrames;
            for (std::size_t i : pool) {
              const int frame = data.trainFrames()[i].frame;
              if (std::binary_search(hand.begin(), hand.end(), i)) {
                handFrames.push_back(frame);
                continue;
              }
              evidence.push_back({frame, lastDoubt[testOfTrain[i]], std::nullopt});
            }
            const std::vector<FrameDoubt> queue = reviewOrder(evidence, handFrames, options.doubt);
            next = poolOfFrame.at(queue.front().frame);
          }
          hand.push_back(next);
          added = data.trainFrames()[next].frame;
          break;
        }
      }
      std::sort(hand.begin(), hand.end());
      const StepResult s = sim.step(hand, job);
      ReviewCurvePoint p = scorePoint(s, sim.handPixels(hand), options);
      p.handFrames = static_cast<int>(n);
      p.added = added;
      p.seconds = secondsSince(ts);
      curve.points.push_back(std::move(p));
      lastDoubt = s.doubt;
      job.report(++done, total);
    }
    curve.handFramesToTarget = firstReaching(curve.points, options.targetAccuracy);
    for (double level : options.reachLevels) curve.handFramesToReach.push_back(firstReaching(curve.points, level));
    out.curves.push_back(std::move(curve));
  }
  out.seconds = secondsSince(t0);
  return out;
}

nlohmann::json ReviewCurves::toJson() const {
  nlohmann::json j;
  j["annotator"] = annotator;
  j["region_doubt"] = regionDoubt;
  j["first_frame"] = firstFrame;
  j["frames"] = frames;
  j["pool"] = pool;
  j["completeness_levels"] = levels;
  j["threshold"] = threshold;
  j["target"] = {{"accuracy", targetAccuracy}, {"completeness", targetCompleteness}};
  nlohmann::json cs = nlohmann::json::array();
  for (const ReviewCurve& c : curves) {
    nlohmann::json jc;
    jc["order"] = reviewOrderKindName(c.order);
    jc["hand_frames_to_target"] = c.handFramesToTarget ? nlohmann::json(*c.handFramesToTarget) : nlohmann::json();
    nlohmann::json reach = nlohmann::json::array();
    for (std::size_t i = 0; i < c.handFramesToReach.size() && i < reachLevels.size(); ++i)
      reach.push_back({{"accuracy", reachLevels[i]},
                       {"hand_frames", c.handFramesToReach[i] ? nlohmann::json(*c.handFramesToReach[i]) : nlohmann::json()}});
    jc["hand_frames_to_reach"] = reach;
    nlohmann::json ps = nlohmann::json::array();
    for (const ReviewCurvePoint& p : c.points) {
      nlohmann::json jp;
      jp["hand_frames"] = p.handFrames;
      jp["added"] = p.added >= 0 ? nlohmann::json(p.added) : nlohmann::json();
      nlohmann::json acc = nlohmann::json::array();
      for (double a : p.accuracyAt) acc.push_back(numberOrNull(a));
      jp["accuracy_at"] = acc;
      jp["accuracy_at_target"] = numberOrNull(p.accuracyAtTarget);
      jp["auto_accuracy_at_target"] = numberOrNull(p.autoAccuracyAtTarget);
      jp["at_threshold"] = {{"accuracy", numberOrNull(p.atThreshold.accuracy())},
                            {"completeness", numberOrNull(p.atThreshold.completeness())}};
      jp["seconds"] = p.seconds;
      ps.push_back(jp);
    }
    jc["points"] = ps;
    cs.push_back(jc);
  }
  j["curves"] = cs;
  const std::optional<double> ratio = doubtOverSequential();
  j["doubt_over_sequential"] = ratio ? nlohmann::json(*ratio) : nlohmann::json();
  j["seconds"] = seconds;
  return j;
}

std::string ReviewCurves::toText() const {
  std::ostringstream o;
  o << "review curve: " << annotator << " over " << frames << " frames with gold masks (pool " << pool << "); accuracy over all frames at "
    << pct(targetCompleteness) << " completeness, target " << pct(targetAccuracy) << "\n";
  for (const ReviewCurve& c : curves) {
    o << reviewOrderKindName(c.order) << ": ";
    if (c.handFramesToTarget) o << c.handFramesToTarget.value() << " hand frames to the target\n";
    else o << "target not reached in " << c.points.size() << " hand frames\n";
    for (const ReviewCurvePoint& p : c.points) {
      o << "  " << std::setw(3) << p.handFrames;
      if (p.added >= 0) o << " +" << std::setw(6) << std::left << p.added << std::right;
      else o << "        ";
      o << " at " << pct(targetCompleteness) << ": " << pct(p.accuracyAtTarget) << " (auto frames " << pct(p.autoAccuracyAtTarget)
        << ")  at T=" << threshold << ": " << pct(p.atThreshold.accuracy()) << " / " << pct(p.atThreshold.completeness()) << "\n";
    }
  }
  if (const std::optional<double> r = doubtOverSequential())
    o << "doubt needs " << pct(*r) << " of the hand frames sequential order needs\n";
  if (!reachLevels.empty()) {
    o << "hand frames to reach an accuracy at " << pct(targetCompleteness) << " completeness:\n  order     ";
    for (double level : reachLevels) o << std::setw(8) << pct(level);
    o << "\n";
    for (const ReviewCurve& c : curves) {
      o << "  " << std::setw(10) << std::left << reviewOrderKindName(c.order) << std::right;
      for (const std::optional<int>& n : c.handFramesToReach) o << std::setw(8) << (n ? std::to_string(*n) : std::string("-"));
      o << "\n";
    }
  }
  return o.str();
}

cv::Mat plotReviewCurves(const ReviewCurves& curves) {
  // Error (1 − accuracy) on a log axis: the orders differ in how fast they
  // approach 100 %, which a linear accuracy axis squeezes into one line.
  int most = 1;
  double worst = 1 - curves.targetAccuracy, best = 1 - curves.targetAccuracy;
  for (const ReviewCurve& c : curves.curves)
    for (const ReviewCurvePoint& p : c.points) {
      most = std::max(most, p.handFrames);
      if (std::isnan(p.accuracyAtTarget)) continue;
      worst = std::max(worst, 1 - p.accuracyAtTarget);
      if (p.accuracyAtTarget < 1) best = std::min(best, 1 - p.accuracyAtTarget);
    }
  const double topDecade = std::min(0.0, std::ceil(std::log10(worst))), bottomDecade = std::max(-6.0, std::floor(std::log10(best)));
  const double span = std::max(1.0, topDecade - bottomDecade);
  const int w = 640, h = 400, left = 60, right = 16, top = 30, bottomMargin = 48;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Rect area(left, top, w - left - right, h - top - bottomMargin);
  const auto px = [&](double frames, double error) {
    const double decade = std::clamp(std::log10(std::max(error, 1e-9)), topDecade - span, topDecade);
    return cv::Point(area.x + static_cast<int>(std::lround((frames - 1) / std::max(1, most - 1) * area.width)),
                     area.y + static_cast<int>(std::lround((topDecade - decade) / span * area.height)));
  };
  const cv::Scalar black(0, 0, 0);
  cv::rectangle(img, area, black);
  std::ostringstream title;
  title << curves.annotator << ": error at " << static_cast<int>(std::lround(100 * curves.targetCompleteness))
        << "% completeness (all frames) vs hand frames";
  cv::putText(img, title.str(), {8, 18}, cv::FONT_HERSHEY_SIMPLEX, 0.45, black);
  for (double d = topDecade; d >= topDecade - span - 1e-9; d -= 1) {
    const cv::Point p = px(1, std::pow(10.0, d));
    std::ostringstream l;
    l << std::pow(10.0, d + 2) << "%";
    cv::putText(img, l.str(), {4, p.y + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.38, black);
    cv::line(img, {area.x, p.y}, {area.x + area.width, p.y}, cv::Scalar(225, 225, 225));
  }
  for (int k = 0; k <= 5; ++k) {
    const int f = 1 + (most - 1) * k / 5;
    cv::putText(img, std::to_string(f), {px(f, 1).x - 6, area.y + area.height + 16}, cv::FONT_HERSHEY_SIMPLEX, 0.38, black);
  }
  cv::putText(img, "hand frames", {area.x + area.width / 2 - 40, h - 10}, cv::FONT_HERSHEY_SIMPLEX, 0.42, black);
  // The target, dashed.
  const int ty = px(1, 1 - curves.targetAccuracy).y;
  for (int x = area.x; x < area.x + area.width; x += 12) cv::line(img, {x, ty}, {std::min(x + 6, area.x + area.width), ty}, black);
  const cv::Scalar colours[] = {cv::Scalar(40, 40, 220), cv::Scalar(200, 120, 20), cv::Scalar(60, 160, 60)};
  int legend = 0;
  for (const ReviewCurve& c : curves.curves) {
    const cv::Scalar col = colours[static_cast<int>(c.order) % 3];
    std::vector<cv::Point> line;
    for (const ReviewCurvePoint& p : c.points)
      if (!std::isnan(p.accuracyAtTarget)) line.push_back(px(p.handFrames, 1 - p.accuracyAtTarget));
    if (line.size() > 1) cv::polylines(img, line, false, col, 2, cv::LINE_AA);
    for (const cv::Point& p : line) cv::circle(img, p, 2, col, cv::FILLED);
    std::string label = reviewOrderKindName(c.order);
    if (c.handFramesToTarget) label += " (" + std::to_string(*c.handFramesToTarget) + " to target)";
    cv::putText(img, label, {area.x + area.width - 210, area.y + 18 + 18 * legend++}, cv::FONT_HERSHEY_SIMPLEX, 0.45, col);
  }
  return img;
}

}  // namespace digihead
