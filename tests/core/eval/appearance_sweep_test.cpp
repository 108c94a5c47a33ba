#include "eval/appearance_sweep.h"

#include <cstdio>
#include <random>
#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "eval/appearance_evaluation.h"
#include "appearance/appearance_training.h"
#include "drive/annotation_store.h"
#include "eval/sweep_drives.h"
#include "test_support.h"

namespace digihead {
namespace {

constexpr int kW = 80, kH = 60;

// A drive of `frames` 80×60 frames: asphalt-like left half, grass-like right
// half. Gold: left safe, right unsafe, a silent (unpainted) stripe 36 ≤ x < 44,
// and in even frames a bottom-right patch of grass painted safe, so that no
// annotator can be perfect. Every frame dotted at the centre.
void writeTextureDrive(const std::filesystem::path& dir, int frames, unsigned seed) {
  test::writeImageDrive(dir, 0, frames, {kW, kH});
  std::mt19937 rng(seed);
  std::string dots = "frame,dot_x,dot_y\n";
  for (int f = 0; f < frames; ++f) {
    cv::Mat img(kH, kW, CV_8UC3);
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        const int v = x < 40 ? 90 + static_cast<int>(rng() % 24) : 50 + static_cast<int>(rng() % 140);
        img.at<cv::Vec3b>(y, x) = x < 40 ? cv::Vec3b(static_cast<unsigned char>(v), static_cast<unsigned char>(v), static_cast<unsigned char>(v))
                                         : cv::Vec3b(static_cast<unsigned char>(v / 3), static_cast<unsigned char>(v), static_cast<unsigned char>(v / 2));
      }
    char name[32];
    std::snprintf(name, sizeof name, "frames/%06d.png", f);
    cv::imwrite((dir / name).string(), img);
    cv::Mat mask(kH, kW, CV_8UC1, cv::Scalar(kUnsafe));
    mask(cv::Rect(0, 0, 40, kH)).setTo(kSafe);
    mask(cv::Rect(36, 0, 8, kH)).setTo(kUnannotated);
    if (f % 2 == 0) mask(cv::Rect(58, 47, 22, 13)).setTo(kSafe);
    AnnotationStore(dir / "annotations").writeMask(f, mask);
    dots += std::to_string(f) + ",39.5,29.5\n";
  }
  test::writeText(dir / "annotations" / "movement.csv", dots);
}

SweepSources dotSources() {
  SweepSources s;
  s.trainClasses = s.testClasses = HandDots{};
  return s;
}

SweepOptions sweepOptions() {
  SweepOptions o;
  o.cell = 5;
  o.roi.top = 0.45;  // y ≥ 27: the first ROI block row is clipped
  o.thresholds = {0.5, 0.7, 0.9};
  o.subsamples = {0.5};
  o.repeats = 2;
  o.modes = {GridMode::Single};
  o.completenessLevels = {0.5, 0.8, 0.95};
  return o;
}

AppearanceOptions smallForest() {
  AppearanceOptions a;
  a.block = 5;
  a.forest.trees = 4;
  a.forest.maxDepth = 6;
  return a;
}

// Pixel tallies of an annotation mask against the gold inside the ROI, by hand.
struct NaiveTally {
  std::uint64_t gold = 0, classified = 0, correct = 0, silent = 0, silentAnnotated = 0;
  void add(const cv::Mat& mask, const cv::Mat& goldMask, const cv::Rect& roi) {
    for (int y = roi.y; y < roi.y + roi.height; ++y)
      for (int x = roi.x; x < roi.x + roi.width; ++x) {
        const unsigned char g = goldMask.at<unsigned char>(y, x), m = mask.at<unsigned char>(y, x);
        if (g == kUnannotated) {
          ++silent;
          silentAnnotated += m != kUnannotated;
          continue;
        }
        ++gold;
        if (m == kUnannotated) continue;
        ++classified;
        correct += m == g;
      }
  }
};

cv::Mat frameOf(const std::filesystem::path& drive, int frame) {
  char name[32];
  std::snprintf(name, sizeof name, "frames/%06d.png", frame);
  return cv::imread((drive / name).string(), cv::IMREAD_COLOR);
}

// The naive tally of `model` on the chosen test frames at threshold T.
NaiveTally naiveTally(const AppearanceModel& model, const SweepData& data, const std::filesystem::path& drive,
                      const std::vector<std::size_t>& testFrames, double threshold, Annotator annotator, const cv::Rect& roi) {
  NaiveTally t;
  for (std::size_t k : testFrames) {
    const SweepData::TestFrame& tf = data.testFrames()[k];
    const cv::Mat bgr = frameOf(drive, tf.frame);
    const AppearanceFrameAnnotation a = annotateFrame(model, bgr, tf.cls, ThresholdRule(threshold),
                                                   annotator == Annotator::Combined ? ConfidenceBlend::MeanWithGrid
                                                                                    : ConfidenceBlend::ClassifierOnly);
    t.add(a.mask, AnnotationStore(drive / "annotations").readMask(tf.frame, bgr.size()), roi);
  }
  return t;
}

const SweepPoint& pointOf(const SweepResult& r, const std::string& mode, const std::string& protocol, double rate, double threshold) {
  for (const SweepPoint& p : r.points)
    if (p.modeName() == mode && p.protocol == protocol && p.subsample == rate && p.threshold == threshold) return p;
  throw std::logic_error("no point " + mode + " " + protocol);
}

// The 6-frame texture drive, read as the sweep reads it (train = test: the honest protocol).
struct TextureSweep {
  test::TempDir dir;
  std::filesystem::path d = dir / "d";
  Drive drive = (writeTextureDrive(d, 6, 5), Drive::open(d));
  std::vector<SweepTrainDrive> train{sweepTrainDrive(drive, dotSources())};
  std::vector<SweepTestDrive> test{sweepTestDrive(drive, dotSources())};
  SweepOptions so = sweepOptions();
  SweepData data = SweepData::load(train, test, so);
};

TEST(AppearanceSweep, ClassifierPointsAreTheHeldOutTalliesOfTheDrawsModels) {
  const TextureSweep fixture;
  const auto& [dir, d, drive, train, test, so, data] = fixture;
  ASSERT_TRUE(data.overlap());
  AppearanceSweepOptions ap;
  ap.annotators = {Annotator::Classifier, Annotator::Combined};
  ap.appearance = smallForest();
  const SweepResult r = runAppearanceSweep(data, train, test, so, ap);

  // The grid modes' points are runSweep's, unchanged and first.
  const SweepResult grids = runSweep(data, so);
  ASSERT_EQ(r.points.size(), grids.points.size() + 2 * 3);  // + 2 annotators × 1 protocol × 1 rate × 3 thresholds
  for (std::size_t i = 0; i < grids.points.size(); ++i) {
    EXPECT_EQ(r.points[i].modeName(), grids.points[i].modeName());
    EXPECT_EQ(r.points[i].accuracy.mean, grids.points[i].accuracy.mean);
  }
  // A learner has only the honest protocol on overlapping drives.
  std::set<std::string> protocols;
  for (const SweepPoint& p : r.points)
    if (!p.annotator.empty()) protocols.insert(p.protocol);
  EXPECT_EQ(protocols, (std::set<std::string>{"honest"}));

  // By hand: each draw's model trained on its drawn frames, annotating the
  // frames not drawn, counted pixel by pixel.
  const cv::Rect roi = so.roi.rect({kW, kH});
  const SweepEvaluator ev(data, so);
  for (Annotator a : {Annotator::Classifier, Annotator::Combined})
    for (double t : so.thresholds) {
      std::vector<double> acc, comp, silent;
      for (int rep = 0; rep < so.repeats; ++rep) {
        const std::vector<std::size_t> chosen = sweepDraw(ev, 0.5, so.seed, rep);
        ASSERT_EQ(chosen.size(), 3u);
        AppearanceTrainingDrive td{d, d / "annotations", {}};
        std::set<int> drawn;
        for (std::size_t i : chosen) {
          td.frames.push_back({data.trainFrames()[i].frame, data.trainFrames()[i].cls});
          drawn.insert(data.trainFrames()[i].frame);
        }
        AppearanceOptions ao = smallForest();
        ao.forest.seed = so.seed + static_cast<std::uint64_t>(rep);
        const AppearanceModel model = trainAppearance({td}, ao, {}, nullptr, so.classes);
        std::vector<std::size_t> scored;
        for (std::size_t k = 0; k < data.testFrames().size(); ++k)
          if (!drawn.count(data.testFrames()[k].frame)) scored.push_back(k);
        ASSERT_EQ(scored.size(), 3u);
        const NaiveTally n = naiveTally(model, data, d, scored, t, a, roi);
        acc.push_back(static_cast<double>(n.correct) / static_cast<double>(n.classified));
        comp.push_back(static_cast<double>(n.classified) / static_cast<double>(n.gold));
        silent.push_back(static_cast<double>(n.silentAnnotated) / static_cast<double>(n.silent));
      }
      const SweepPoint& p = pointOf(r, annotatorName(a), "honest", 0.5, t);
      EXPECT_EQ(p.accuracy.n, 2);
      EXPECT_EQ(p.accuracy.mean, SweepStat::of(acc).mean) << annotatorName(a) << " T " << t;
      EXPECT_EQ(p.accuracy.std, SweepStat::of(acc).std);
      EXPECT_EQ(p.completeness.mean, SweepStat::of(comp).mean) << annotatorName(a) << " T " << t;
      EXPECT_EQ(p.silentAnnotated.mean, SweepStat::of(silent).mean);
    }
  // Not a trivial case: the mislabelled patch costs accuracy, T = 0.9 leaves blocks unsure.
  EXPECT_LT(pointOf(r, "classifier", "honest", 0.5, 0.5).accuracy.mean, 1.0);
  EXPECT_LT(pointOf(r, "classifier", "honest", 0.5, 0.9).completeness.mean,
            pointOf(r, "classifier", "honest", 0.5, 0.5).completeness.mean);

  // The equal-completeness points are evaluate-appearance's, draw for draw.
  AppearanceEvaluationOptions eo;
  eo.sweep = so;
  eo.appearance = smallForest();
  const AppearanceEvaluation e = evaluateAppearance(data, train, test, eo);
  for (const AppearanceEvaluationRow& row : e.rows) {
    if (row.annotator != "classifier" && row.annotator != "combined") continue;
    for (std::size_t li = 0; li < so.completenessLevels.size(); ++li) {
      const auto it = std::find_if(r.equalCompleteness.begin(), r.equalCompleteness.end(), [&](const EqualCompletenessPoint& q) {
        return q.annotator == row.annotator && q.completeness == so.completenessLevels[li];
      });
      ASSERT_NE(it, r.equalCompleteness.end());
      EXPECT_EQ(it->protocol, "honest");
      EXPECT_EQ(it->accuracy.n, row.accuracy[li].n);
      EXPECT_EQ(it->accuracy.mean, row.accuracy[li].mean) << row.annotator << " @" << so.completenessLevels[li];
      EXPECT_EQ(it->accuracy.std, row.accuracy[li].std);
    }
  }
}

TEST(AppearanceAblation, EachVariantIsTrainedAndScoredOnTheSameDraws) {
  const TextureSweep fixture;
  const auto& [dir, d, drive, train, test, so, data] = fixture;
  AppearanceEvaluationOptions plainRun;
  plainRun.sweep = so;
  plainRun.appearance = smallForest();
  const AppearanceEvaluation single = evaluateAppearance(data, train, test, plainRun);

  AppearanceEvaluationOptions ablation = plainRun;
  AppearanceOptions other = smallForest();
  other.features = FeatureSet::parse("plain+orientation");
  other.smoothRadius = 1;
  ablation.variants = {{"same", smallForest()}, {"other", other}};
  const AppearanceEvaluation e = evaluateAppearance(data, train, test, ablation);
  const auto row = [](const AppearanceEvaluation& r, const std::string& name) {
    for (const AppearanceEvaluationRow& x : r.rows)
      if (x.annotator == name) return x;
    throw std::logic_error("no row " + name);
  };
  // A variant with the default's options gives the default's figures, bit for bit.
  for (const char* a : {"classifier", "combined"})
    for (std::size_t li = 0; li < so.completenessLevels.size(); ++li) {
      EXPECT_EQ(row(e, std::string(a) + ":same").accuracy[li].mean, row(single, a).accuracy[li].mean) << a;
      EXPECT_EQ(row(e, std::string(a) + ":same").accuracy[li].n, 2);
    }
  // The other variant is scored too, and differs (another model).
  bool differs = false;
  for (std::size_t li = 0; li < so.completenessLevels.size(); ++li)
    differs |= row(e, "classifier:other").accuracy[li].mean != row(single, "classifier").accuracy[li].mean;
  EXPECT_TRUE(differs);
  ASSERT_EQ(e.variantCosts.size(), 2u);
  EXPECT_EQ(e.variantCosts[1].name, "other");
  EXPECT_EQ(e.variantCosts[1].features, FeatureSet::parse("plain+orientation").size());
  EXPECT_TRUE(single.variantCosts.empty());
  EXPECT_EQ(e.toJson()["variants"].size(), 2u);
}

TEST(AppearanceSweep, AFixedModelIsScoredAtEveryPointWithTheGridsProtocols) {
  test::TempDir dir;
  writeTextureDrive(dir / "a", 4, 7);
  writeTextureDrive(dir / "b", 4, 8);
  AppearanceTrainingDrive td{dir / "a", dir / "a" / "annotations", {{0, 0}, {1, 0}, {2, 0}, {3, 0}}};
  const AppearanceModel model = trainAppearance({td}, smallForest());
  SweepOptions so = sweepOptions();
  so.subsamples = {0.5, 1.0};
  AppearanceSweepOptions ap;
  ap.annotators = {Annotator::Classifier};
  ap.model = &model;
  const cv::Rect roi = so.roi.rect({kW, kH});

  // Cross drives: one protocol, every test frame, the same figures at every rate.
  {
    const std::vector<SweepTrainDrive> train{sweepTrainDrive(Drive::open(dir / "a"), dotSources())};
    const std::vector<SweepTestDrive> test{sweepTestDrive(Drive::open(dir / "b"), dotSources())};
    const SweepData data = SweepData::load(train, test, so);
    const SweepResult r = runAppearanceSweep(data, train, test, so, ap);
    for (double t : so.thresholds) {
      const NaiveTally n = naiveTally(model, data, dir / "b", {0, 1, 2, 3}, t, Annotator::Classifier, roi);
      for (double rate : so.subsamples) {
        const SweepPoint& p = pointOf(r, "classifier", "thesis", rate, t);
        EXPECT_EQ(p.accuracy.n, 2);
        EXPECT_EQ(p.accuracy.mean, static_cast<double>(n.correct) / static_cast<double>(n.classified));
        EXPECT_EQ(p.accuracy.std, 0.0);
        EXPECT_EQ(p.completeness.mean, static_cast<double>(n.classified) / static_cast<double>(n.gold));
      }
    }
  }
  // Same drive: the grids' two protocols; honest scores only the frames not drawn.
  {
    const Drive a = Drive::open(dir / "a");
    const std::vector<SweepTrainDrive> train{sweepTrainDrive(a, dotSources())};
    const std::vector<SweepTestDrive> test{sweepTestDrive(a, dotSources())};
    so.subsamples = {0.5};
    so.repeats = 1;
    const SweepData data = SweepData::load(train, test, so);
    const SweepResult r = runAppearanceSweep(data, train, test, so, ap);
    const std::vector<std::size_t> chosen = sweepDraw(SweepEvaluator(data, so), 0.5, so.seed, 0);
    const std::vector<std::size_t> held = heldOutTestFrames(data, chosen);
    ASSERT_EQ(held.size(), 2u);
    const NaiveTally all = naiveTally(model, data, dir / "a", {0, 1, 2, 3}, 0.7, Annotator::Classifier, roi);
    const NaiveTally part = naiveTally(model, data, dir / "a", held, 0.7, Annotator::Classifier, roi);
    EXPECT_EQ(pointOf(r, "classifier", "thesis", 0.5, 0.7).completeness.mean,
              static_cast<double>(all.classified) / static_cast<double>(all.gold));
    EXPECT_EQ(pointOf(r, "classifier", "honest", 0.5, 0.7).completeness.mean,
              static_cast<double>(part.classified) / static_cast<double>(part.gold));
    EXPECT_EQ(pointOf(r, "classifier", "honest", 0.5, 0.7).accuracy.mean,
              static_cast<double>(part.correct) / static_cast<double>(part.classified));
  }
  // A model of another block size does not fit the sweep's cells.
  {
    const std::vector<SweepTrainDrive> train{sweepTrainDrive(Drive::open(dir / "a"), dotSources())};
    const std::vector<SweepTestDrive> test{sweepTestDrive(Drive::open(dir / "b"), dotSources())};
    so.cell = 4;
    const SweepData data = SweepData::load(train, test, so);
    EXPECT_THROW(runAppearanceSweep(data, train, test, so, ap), std::invalid_argument);
  }
}

// A 4-frame texture drive and the sweep command line over it.
struct CliSweepDrive {
  test::TempDir dir;
  std::string drive = (dir / "d").string();
  std::string base;
  CliSweepDrive() {
    writeTextureDrive(dir / "d", 4, 5);
    base = std::string(DIGIHEAD_CLI) + " sweep --train " + drive + " --test " + drive +
           " --train-classes annotations --test-classes annotations --grid-mode single,thesis"
           " --subsample 0.5 --repeats 1 --thresholds 0.6,0.9";
  }
  // A model trained elsewhere (frames 0-1 of the same drive), saved for --model.
  std::string model() const {
    AppearanceTrainingDrive td{dir / "d", dir / "d" / "annotations", {{0, 0}, {1, 0}}};
    const std::string path = (dir / "m.dhapp").string();
    trainAppearance({td}, smallForest()).save(path);
    return path;
  }
};

TEST(CliSweep, DefaultIsTheGridsAloneAsBefore) {
  const CliSweepDrive t;
  const std::string csvA = (t.dir / "a.csv").string(), csvB = (t.dir / "b.csv").string();
  const test::CommandResult g = test::runCommand(t.base + " --json --csv " + csvA);
  ASSERT_EQ(g.exitCode, 0) << g.err;
  ASSERT_EQ(test::runCommand(t.base + " --annotator grid --csv " + csvB).exitCode, 0);
  EXPECT_EQ(test::readText(csvA), test::readText(csvB));
  EXPECT_EQ(test::readText(csvA).rfind("mode,protocol,subsample,threshold,accuracy,accuracy_std,completeness,completeness_std,"
                                       "silent_annotated\nsingle,thesis,0.5,0.6,", 0),
            0u);
  const nlohmann::json gj = nlohmann::json::parse(g.out);
  std::set<std::string> keys;
  for (const auto& [k, v] : gj.items()) keys.insert(k);
  EXPECT_EQ(keys, (std::set<std::string>{"train_frames", "test_frames", "overlap", "seconds", "points", "equal_completeness",
                                         "shrink_chosen", "load_seconds", "cell", "gold", "test_classes",
                                         "train_without_class", "test_without_class"}));
  EXPECT_EQ(gj["points"].size(), 2u * 2u * 2u);  // 2 modes × 2 protocols × 2 thresholds
}

TEST(CliSweep, ScoresTheClassifierBesideTheGrids) {
  const CliSweepDrive t;
  const test::CommandResult c = test::runCommand(t.base + " --annotator classifier,combined --trees 4 --json");
  ASSERT_EQ(c.exitCode, 0) << c.err;
  const nlohmann::json cj = nlohmann::json::parse(c.out);
  EXPECT_EQ(cj["annotators"], (nlohmann::json{"classifier", "combined"}));
  EXPECT_TRUE(cj["model"].is_null());
  std::set<std::string> modes;
  for (const auto& p : cj["points"]) modes.insert(p["mode"].get<std::string>() + "/" + p["protocol"].get<std::string>());
  EXPECT_EQ(modes, (std::set<std::string>{"single/thesis", "single/honest", "thesis/thesis", "thesis/honest", "classifier/honest",
                                          "combined/honest"}));
  EXPECT_EQ(cj["points"].size(), 8u + 2u * 2u);
  EXPECT_EQ(cj["points"][8]["mode"], "classifier");
  EXPECT_EQ(cj["points"][8]["repeats"], 1);

  // A model file: scored at every point, both protocols.
  const std::string model = t.model();
  const test::CommandResult m = test::runCommand(t.base + " --annotator classifier --model " + model + " --json");
  ASSERT_EQ(m.exitCode, 0) << m.err;
  const nlohmann::json mj = nlohmann::json::parse(m.out);
  EXPECT_EQ(mj["model"], model);
  std::size_t classifierPoints = 0;
  for (const auto& p : mj["points"]) classifierPoints += p["mode"] == "classifier";
  EXPECT_EQ(classifierPoints, 2u * 2u);  // thesis and honest × 2 thresholds
}

TEST(CliSweep, RejectsWrongCombinations) {
  const CliSweepDrive t;
  const std::string model = t.model();
  const auto fails = [&](const std::string& extra, const std::string& message) {
    const test::CommandResult r = test::runCommand(t.base + extra);
    EXPECT_EQ(r.exitCode, 1) << extra;
    EXPECT_NE(r.err.find(message), std::string::npos) << extra << ": " << r.err;
  };
  fails(" --annotator crayons", "unknown annotator 'crayons'");
  fails(" --model " + model, "--model needs --annotator classifier or combined");
  fails(" --annotator grid --trees 4", "need --annotator classifier or combined");
  fails(" --annotator classifier --model " + model + " --no-prior", "a --model file is used as it is");
  fails(" --annotator classifier --model " + model + " --cell 4", "--model has 5 px blocks but --cell is 4");
}

}  // namespace
}  // namespace digihead
