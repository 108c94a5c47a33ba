// A grid set or model painted on one camera annotating another (issue 24,
// "Across cameras"): the sample drive city and its second-camera copy
// (scaled by 4/3, the top 48 rows cut: 853×592, the horizon higher).
#include <cmath>
#include <filesystem>
#include <map>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "drive/annotation_store.h"
#include "drive/camera_geometry.h"
#include "drive/drive.h"
#include "movement/horizon_estimation.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace digihead {
namespace {

const fs::path kCity = fs::path(DIGIHEAD_SOURCE_DIR) / "sample_drives" / "city";
const std::string kCli = DIGIHEAD_CLI;
constexpr double kScale = 4.0 / 3.0;
constexpr int kCrop = 48;

// The copy's row of an original row, by the copy's pixel mapping (pixel centres at integers).
double copiedRow(double row, double sy) { return (row + 0.5) * sy - 0.5 - kCrop; }

// City in two halves (frames 0–79 paint, 80–159 are annotated) and each half's second-camera copy.
class CrossCamera : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    s_dir = new test::TempDir;
    test::writeSecondCameraCopy(kCity, *s_dir / "train", 1, 0, 0, 80);
    test::writeSecondCameraCopy(kCity, *s_dir / "test", 1, 0, 80, 160);
    s_copySize = test::writeSecondCameraCopy(kCity, *s_dir / "train_copy", kScale, kCrop, 0, 80);
    test::writeSecondCameraCopy(kCity, *s_dir / "test_copy", kScale, kCrop, 80, 160);
  }
  static void TearDownTestSuite() {
    delete s_dir;
    s_dir = nullptr;
  }
  static fs::path drive(const std::string& name) { return *s_dir / name; }

  // evaluate-appearance --protocol cross: accuracy at 70 % and 100 % completeness per annotator
  // (grid modes, classifier, combined), keyed "annotator@level".
  static std::map<std::string, double> accuracyAt(const std::string& train, const std::string& test) {
    const test::CommandResult r =
        test::runCommand(kCli + " evaluate-appearance --train " + drive(train).string() + " --test " + drive(test).string() +
                         " --protocol cross --masks truth --gold truth --train-classes truth --test-classes truth"
                         " --repeats 1 --completeness 0.7,1 --json 2>&1");
    EXPECT_EQ(r.exitCode, 0) << r.out << r.err;
    std::map<std::string, double> out;
    const auto j = nlohmann::json::parse(r.out.substr(r.out.find('{')));
    // Across cameras the output says where each drive's horizon was found; for one camera it says nothing.
    const bool other = Drive::open(drive(train)).frameSize() != Drive::open(drive(test)).frameSize();
    EXPECT_EQ(j.contains("cameras"), other);
    if (other) {
      EXPECT_EQ(j.at("cameras").size(), 2u);
      for (const auto& c : j.at("cameras")) {
        EXPECT_EQ(c.at("horizon_from"), "estimated");
        EXPECT_EQ(c.at("aligned"), c.at("role") == "test");
      }
    }
    for (const auto& row : j.at("rows"))
      for (const auto& level : row.at("accuracy"))
        out[row.at("annotator").get<std::string>() + (level.at("completeness") == 1 ? "@100" : "@70")] = level.at("mean").get<double>();
    return out;
  }

  static test::TempDir* s_dir;
  static cv::Size s_copySize;
};
test::TempDir* CrossCamera::s_dir = nullptr;
cv::Size CrossCamera::s_copySize;

TEST_F(CrossCamera, TheCopyIsAnotherFrameSize) {
  EXPECT_EQ(s_copySize, cv::Size(853, 592));
  EXPECT_EQ(Drive::open(drive("test_copy")).frameSize(), cv::Size(853, 592));
  EXPECT_EQ(AnnotationStore(drive("test_copy") / "truth").readMask(80).size(), cv::Size(853, 592));
}

// City's camera: pinhole f = 554.26 px, pitched 3° down, so the horizon is at
// row 239.5 − 554.26·tan 3° = 210.45 of 480.
TEST_F(CrossCamera, TheHorizonIsFoundOnBothCameras) {
  const CameraGeometry original = driveCameraGeometry(Drive::open(drive("train")));
  const CameraGeometry copy = driveCameraGeometry(Drive::open(drive("train_copy")));
  ASSERT_EQ(original.source, HorizonSource::Estimated);
  ASSERT_EQ(copy.source, HorizonSource::Estimated);
  // Tolerance: 8 px of the copy (6 px of the original, 1.3 % of its height), about twice the
  // estimator's median absolute deviation over these 80 frames; measured: 0.3 px on the original,
  // 4.2 px between the copy and the original's estimate mapped, 7.1 px from the copy's true row
  // (its top 48 rows, cut, held sloping edges of the buildings).
  EXPECT_NEAR(original.horizonRow, 210.45, 5.0);
  EXPECT_NEAR(copy.horizonRow, copiedRow(original.horizonRow, 640.0 / 480.0), 8.0);
  EXPECT_NEAR(copy.horizonRow, copiedRow(210.45, 640.0 / 480.0), 8.0);
  EXPECT_EQ(copy.centreColumn, 426);  // (853 − 1) / 2: the estimated column is not used
}

// Painted on one camera, annotating the other: within 1 point of the same
// camera's accuracy at 70 % completeness, for every grid mode and the
// classifier. Every annotator is near 100 % at 70 % on this easy world, so
// also within half a point at 100 %, where scaling without moving the
// horizons into line loses 2.0 points one way and 0.5 the other.
TEST_F(CrossCamera, APaintedCameraAnnotatesTheOtherWithinOnePoint) {
  for (const auto& [train, same, other] : {std::tuple{"train", "test", "test_copy"}, std::tuple{"train_copy", "test_copy", "test"}}) {
    const auto own = accuracyAt(train, same), across = accuracyAt(train, other);
    for (const char* a : {"thesis", "single", "shrink", "classifier", "combined"}) {
      for (const auto& [level, tolerance] : {std::pair{"@70", 0.01}, std::pair{"@100", 0.005}}) {
        const std::string key = std::string(a) + level;
        ASSERT_TRUE(own.count(key) && across.count(key)) << key;
        EXPECT_NEAR(across.at(key), own.at(key), tolerance) << train << " → " << other << ", " << key;
      }
    }
  }
}

TEST_F(CrossCamera, SweepReportsWhereEachHorizonWasFound) {
  const test::CommandResult r = test::runCommand(kCli + " sweep --train " + drive("train").string() + " --test " +
                                                 drive("test_copy").string() +
                                                 " --train-masks truth --gold truth --train-classes truth --test-classes truth"
                                                 " --test-frames all --subsample 1 --repeats 1 --thresholds 0.9");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("train " + drive("train").string() + ": 640x480, horizon row "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("test  " + drive("test_copy").string() + ": 853x592, horizon row "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(estimated), aligned to the training camera"), std::string::npos) << r.out;
}

// The share of a regions folder's classified lower-half pixels that agree with truth.
double annotatedAccuracy(const fs::path& regions, const fs::path& truthDrive) {
  double classified = 0, correct = 0;
  for (int f = 80; f < 160; ++f) {
    const cv::Mat mask = cv::imread((regions / "regions" / (std::string(6 - std::to_string(f).size(), '0') + std::to_string(f) + ".png")).string(),
                                    cv::IMREAD_UNCHANGED);
    const cv::Mat truth = AnnotationStore(truthDrive / "truth").readMask(f);
    EXPECT_EQ(mask.size(), truth.size());
    for (int y = mask.rows / 2; y < mask.rows; ++y)
      for (int x = 0; x < mask.cols; ++x) {
        const int m = mask.at<unsigned char>(y, x), t = truth.at<unsigned char>(y, x);
        if (m == 0 || t == 0) continue;
        ++classified;
        correct += m == t;
      }
  }
  return classified > 0 ? correct / classified : 0;
}

TEST_F(CrossCamera, AnnotateTakesGridsAndModelsOfTheOtherCamera) {
  const fs::path out = *s_dir / "out";
  const std::string classes = " --classes truth --train-classes truth";
  // Grids built from the original's truth (as painted frames) for both tests.
  fs::remove_all(drive("train") / "annotations" / "regions");
  fs::copy(drive("train") / "truth" / "regions", drive("train") / "annotations" / "regions", fs::copy_options::recursive);
  for (const char* target : {"test", "test_copy"}) {
    const test::CommandResult r = test::runCommand(kCli + " annotate " + drive(target).string() + " --train " + drive("train").string() +
                                                   classes + " --quiet --json --out " + (out / "grid" / target).string());
    ASSERT_EQ(r.exitCode, 0) << r.err;
  }
  const test::CommandResult m = test::runCommand(kCli + " train-appearance --train " + drive("train").string() +
                                                 " --masks truth --classes truth --out " + (out / "model.dhapp").string() + " 2>&1");
  ASSERT_EQ(m.exitCode, 0) << m.out;
  const auto sidecar = loadGeometrySidecar(out / "model.dhapp");
  ASSERT_TRUE(sidecar);
  EXPECT_EQ(sidecar->frame, cv::Size(640, 480));
  EXPECT_EQ(sidecar->source, HorizonSource::Estimated);
  for (const char* target : {"test", "test_copy"}) {
    const test::CommandResult r = test::runCommand(kCli + " annotate " + drive(target).string() + " --annotator classifier --model " +
                                                   (out / "model.dhapp").string() + " --classes truth --quiet --json --out " +
                                                   (out / "classifier" / target).string());
    ASSERT_EQ(r.exitCode, 0) << r.err;
    if (std::string(target) == "test_copy") {
      EXPECT_NE(r.out.find("\"aligned\":true"), std::string::npos) << r.out;
    }
  }
  for (const char* kind : {"grid", "classifier"})
    EXPECT_NEAR(annotatedAccuracy(out / kind / "test_copy", drive("test_copy")), annotatedAccuracy(out / kind / "test", drive("test")), 0.01)
        << kind;
}

}  // namespace
}  // namespace digihead
