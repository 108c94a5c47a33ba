#include <map>
#include <random>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "appearance/appearance_model.h"
#include "drive/annotation_store.h"
#include "test_support.h"

namespace digihead {
namespace {

// A drive of 4 frames 80×60: asphalt-like left half, grass-like right half;
// every frame painted (left safe, right unsafe) and dotted at the centre.
void writeTextureDrive(const std::filesystem::path& dir) {
  test::writeImageDrive(dir, 0, 4, {80, 60});
  std::mt19937 rng(9);
  std::string dots = "frame,dot_x,dot_y\n";
  for (int f = 0; f < 4; ++f) {
    cv::Mat img(60, 80, CV_8UC3);
    for (int y = 0; y < 60; ++y)
      for (int x = 0; x < 80; ++x) {
        const int v = x < 40 ? 90 + static_cast<int>(rng() % 16) : 60 + static_cast<int>(rng() % 120);
        img.at<cv::Vec3b>(y, x) = x < 40 ? cv::Vec3b(static_cast<unsigned char>(v), static_cast<unsigned char>(v), static_cast<unsigned char>(v))
                                         : cv::Vec3b(static_cast<unsigned char>(v / 4), static_cast<unsigned char>(v), static_cast<unsigned char>(v / 2));
      }
    char name[32];
    std::snprintf(name, sizeof name, "frames/%06d.png", f);
    cv::imwrite((dir / name).string(), img);
    cv::Mat mask(60, 80, CV_8UC1, cv::Scalar(kUnsafe));
    mask(cv::Rect(0, 0, 40, 60)).setTo(kSafe);
    AnnotationStore(dir / "annotations").writeMask(f, mask);
    dots += std::to_string(f) + ",39.5,29.5\n";
  }
  test::writeText(dir / "annotations" / "movement.csv", dots);
}

TEST(CliAppearance, TrainsAModelAndEvaluatesItBesideTheGrids) {
  test::TempDir dir;
  writeTextureDrive(dir / "d");
  const std::string cli = DIGIHEAD_CLI;
  const std::string d = (dir / "d").string(), model = (dir / "m.dhapp").string();
  const test::CommandResult t = test::runCommand(cli + " train-appearance --train " + d + " --out " + model + " --trees 4 --json");
  ASSERT_EQ(t.exitCode, 0) << t.err;
  const nlohmann::json tj = nlohmann::json::parse(t.out);
  EXPECT_EQ(tj["frames"], 4);
  EXPECT_EQ(tj["safe_offered"], 4 * 8 * 12);  // 40×60 px of 5×5 blocks per frame
  EXPECT_EQ(tj["unsafe_offered"], 4 * 8 * 12);
  const AppearanceModel m = AppearanceModel::load(model);
  EXPECT_TRUE(m.hasPrior());
  EXPECT_EQ(m.forest().treeCount(), 4);

  const test::CommandResult e = test::runCommand(cli + " evaluate-appearance --train " + d + " --test " + d +
                                                 " --subsample 0.5 --repeats 1 --trees 4 --train-classes annotations"
                                                 " --test-classes annotations --grid-mode single --json");
  ASSERT_EQ(e.exitCode, 0) << e.err;
  const nlohmann::json ej = nlohmann::json::parse(e.out);
  EXPECT_EQ(ej["protocol"], "honest");
  std::vector<std::string> annotators;
  for (const auto& r : ej["rows"]) annotators.push_back(r["annotator"]);
  EXPECT_EQ(annotators, (std::vector<std::string>{"single", "classifier", "combined"}));
  // 2 of 4 frames train; the other 2 are scored and the textures separate.
  EXPECT_EQ(ej["rows"][1]["accuracy"][3]["completeness"], 0.7);
  EXPECT_EQ(ej["rows"][1]["accuracy"][3]["mean"], 1.0);

  // annotate --annotator classifier writes the grid path's files, classifying the textures.
  const std::string out = (dir / "auto").string();
  const test::CommandResult a = test::runCommand(cli + " annotate " + d + " --annotator classifier --model " + model +
                                                 " --classes annotations --threshold 0.5 --confidence --quiet --out " + out);
  ASSERT_EQ(a.exitCode, 0) << a.err;
  const AnnotationStore autoStore(dir / "auto");
  ASSERT_EQ(autoStore.maskFrames().size(), 4u);
  const cv::Mat labels = autoStore.readMask(2, {80, 60});
  EXPECT_EQ(labels.at<unsigned char>(30, 10), kSafe);
  EXPECT_EQ(labels.at<unsigned char>(30, 70), kUnsafe);
  EXPECT_TRUE(std::filesystem::exists(dir / "auto" / "confidence" / "000002.png"));
  // Without a model, or with grids, it is a clear error.
  const test::CommandResult noModel = test::runCommand(cli + " annotate " + d + " --annotator classifier --out " + out);
  EXPECT_EQ(noModel.exitCode, 1);
  EXPECT_NE(noModel.err.find("needs --model"), std::string::npos) << noModel.err;
  const test::CommandResult both =
      test::runCommand(cli + " annotate " + d + " --annotator combined --model " + model + " --train " + d + " --out " + out);
  EXPECT_EQ(both.exitCode, 1);
  EXPECT_NE(both.err.find("not --pgrids or --train"), std::string::npos) << both.err;

  const test::CommandResult c = test::runCommand(cli + " evaluate-appearance --train " + d + " --test " + d +
                                                 " --protocol cross --train-classes annotations --test-classes annotations");
  EXPECT_EQ(c.exitCode, 1);
  EXPECT_NE(c.err.find("--protocol cross needs test drives other than the training drives"), std::string::npos) << c.err;
}

// The harder synthetic world (the suburb sample drive: shadows, patched road,
// parked cars and pedestrians) separates annotators that the city and
// mountain drives cannot: the grids fall below 100 %, and the default
// classifier must stay at or above the single grid at 40-80 % completeness
// (issue 24's "never worse than the grid"), with the baseline of issue 24
// scored on the same draws.
TEST(CliAppearance, OnTheSuburbTheClassifierIsNeverBelowTheGrid) {
  const std::string cli = DIGIHEAD_CLI;
  const std::string d = std::string(DIGIHEAD_SOURCE_DIR) + "/sample_drives/suburb";
  const test::CommandResult e = test::runCommand(
      cli + " evaluate-appearance --train " + d + " --test " + d +
      " --protocol honest --masks truth --gold truth --subsample 0.2 --repeats 1 --grid-mode single"
      " --completeness 0.4,0.5,0.6,0.7,0.8 --variants baseline,rich --json");
  ASSERT_EQ(e.exitCode, 0) << e.err;
  const nlohmann::json j = nlohmann::json::parse(e.out);
  std::map<std::string, std::vector<double>> acc;
  for (const auto& r : j["rows"])
    for (const auto& a : r["accuracy"]) acc[r["annotator"]].push_back(a["mean"]);
  ASSERT_EQ(acc.size(), 5u);  // single, classifier/combined × baseline/rich
  ASSERT_EQ(acc["single"].size(), 5u);
  EXPECT_LT(acc["single"][4], 0.995);  // not the 100 % of the easy styles
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_GE(acc["classifier:rich"][i], acc["single"][i]) << "level " << i;
    EXPECT_GE(acc["combined:rich"][i], acc["single"][i]) << "level " << i;
  }
  ASSERT_EQ(j["variants"].size(), 2u);
  EXPECT_EQ(j["variants"][0]["features"], 14);  // plain
  EXPECT_EQ(j["variants"][1]["features"], 28);  // rich
  // A bad variant is a clear error.
  const test::CommandResult bad =
      test::runCommand(cli + " evaluate-appearance --train " + d + " --test " + d + " --masks truth --variants rich:fast");
  EXPECT_NE(bad.exitCode, 0);
  EXPECT_NE(bad.err.find("unknown learner 'fast'"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace digihead
