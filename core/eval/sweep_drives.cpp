#include "eval/sweep_drives.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "pgrid/frame_subsample.h"

namespace digihead {

namespace {

std::int64_t millionths(double x) { return std::llround(x * 1e6); }

}  // namespace

TestFrames parseTestFrames(const std::string& text) {
  if (text == "annotated") return TestFrames::Annotated;
  if (text == "all") return TestFrames::All;
  throw std::invalid_argument("test frames must be annotated or all, not '" + text + "'");
}

std::string testFramesName(TestFrames frames) { return frames == TestFrames::All ? "all" : "annotated"; }

SweepTrainDrive sweepTrainDrive(const Drive& d, const SweepSources& s, const JobControl& job) {
  const std::filesystem::path masks = maskFolder(d, s.trainMasks);
  const std::vector<int> frames = AnnotationStore(masks).maskFrames();
  return {d.dir(), masks, handDotShifts(d), loadShifts(d, s.trainClasses, frames, job)};
}

SweepTestDrive sweepTestDrive(const Drive& d, const SweepSources& s, const JobControl& job) {
  const std::filesystem::path gold = maskFolder(d, s.gold);
  const std::filesystem::path from = s.testFrames == TestFrames::All ? gold : d.annotationsDir();
  return {d.dir(), from, gold, loadShifts(d, s.testClasses, AnnotationStore(from).maskFrames(), job), {}};
}

std::vector<std::size_t> sweepDraw(const SweepEvaluator& ev, double rate, std::uint64_t seed, int repeat) {
  const std::uint64_t drawSeed = seed * 1000003ull + static_cast<std::uint64_t>(repeat);
  const auto draw = subsampleByClass(ev.trainByClass(), rate, drawSeed);
  std::vector<std::size_t> chosen;
  for (const auto& [c, v] : draw) chosen.insert(chosen.end(), v.begin(), v.end());
  std::sort(chosen.begin(), chosen.end());
  return chosen;
}

SweepPointEvaluator::SweepPointEvaluator(const SweepData& data, const SweepOptions& options)
    : m_data(data), m_options(options), m_evaluator(data, m_options), m_gold(m_evaluator.sumGold({})) {
  if (m_options.modes.empty()) m_options.modes = {GridMode::Thesis};
  if (m_options.repeats < 1) m_options.repeats = 1;
}

static void checkRate(double subsample) {
  if (!(subsample > 0 && subsample <= 1)) throw std::invalid_argument("sub-sample rate must be in (0, 1]");
}

SweepPointEvaluator::Draws SweepPointEvaluator::computeDraws(double subsample) const {
  checkRate(subsample);
  Draws all;
  const GridMode mode = m_options.modes.front();
  for (int rep = 0; rep < m_options.repeats; ++rep) {
    const std::vector<std::size_t> chosen = sweepDraw(m_evaluator, subsample, m_options.seed, rep);
    const std::uint32_t k = mode == GridMode::Shrink ? m_evaluator.chooseShrinkFrames(chosen) : 0;
    all.push_back(m_evaluator.classGrids(m_evaluator.sumTraining(chosen), mode, k));
  }
  return all;
}

void SweepPointEvaluator::addDraws(double subsample, Draws draws) {
  checkRate(subsample);
  // A few rates stay cached (each is classes × ROI cells × repeats counts, a few MB).
  if (m_cache.size() >= 6 && !m_cache.count(millionths(subsample))) m_cache.erase(m_cache.begin());
  m_cache[millionths(subsample)] = std::move(draws);
}

bool SweepPointEvaluator::hasDraws(double subsample) const { return m_cache.count(millionths(subsample)) > 0; }

const SweepPointEvaluator::Draws& SweepPointEvaluator::drawGrids(double subsample) {
  checkRate(subsample);
  if (!hasDraws(subsample)) addDraws(subsample, computeDraws(subsample));
  return m_cache.at(millionths(subsample));
}

const std::vector<std::vector<CellCounts>>& SweepPointEvaluator::grids(double subsample, int repeat) {
  const auto& all = drawGrids(subsample);
  return all.at(static_cast<std::size_t>(std::clamp(repeat, 0, static_cast<int>(all.size()) - 1)));
}

SweepPointEvaluator::Point SweepPointEvaluator::evaluate(double subsample, double threshold) {
  const ThresholdRule rule(threshold);  // checks the threshold before any work
  return evaluate(drawGrids(subsample), rule.threshold());
}

SweepPointEvaluator::Point SweepPointEvaluator::evaluate(const Draws& all, double threshold) const {
  const ThresholdRule rule(threshold);
  // Mean and sample spread over the draws that gave a number, as runSweep() reports them.
  std::vector<double> acc, comp;
  if (m_gold.totalFrames > 0) {
    for (const auto& g : all) {
      const SweepTally t = m_evaluator.evaluate(g, m_gold, rule);
      if (!std::isnan(t.accuracy())) acc.push_back(t.accuracy());
      if (!std::isnan(t.completeness())) comp.push_back(t.completeness());
    }
  }
  return {SweepStat::of(acc), SweepStat::of(comp)};
}

}  // namespace digihead
