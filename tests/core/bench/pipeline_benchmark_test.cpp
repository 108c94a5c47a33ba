// The benchmark's figures are not asserted (machines are noisy); what is
// tested is that every phase runs over the whole drive and the JSON carries
// the documented keys.
#include "bench/pipeline_benchmark.h"

#include <gtest/gtest.h>

#include "bench/peak_memory.h"
#include "drive/annotation_store.h"
#include "test_support.h"

namespace digihead {
namespace {

void makeDrive(const std::filesystem::path& dir, int frames) {
  test::writeImageDrive(dir, 0, frames, {64, 48});
  const AnnotationStore store(dir / "annotations");
  cv::Mat m(48, 64, CV_8UC1, cv::Scalar(2));
  m(cv::Rect(0, 24, 64, 24)).setTo(1);
  MovementDots dots;
  for (int f : {10, 20}) {
    store.writeMask(f, m);
    dots.set({f, 31.5, 23.5, {}});
  }
  store.writeMovement(dots);
}

// The benchmark of `methods` on a 30-frame drive with 2 hand-annotated frames.
PipelineBenchmarkResult benchmarkSmallDrive(const test::TempDir& dir, std::vector<std::string> methods) {
  makeDrive(dir / "d", 30);
  PipelineBenchmarkOptions o;
  o.methods = std::move(methods);
  o.workers = 2;
  o.scratch = dir / "scratch";
  return runPipelineBenchmark(Drive::open(dir / "d"), o);
}

TEST(PipelineBenchmark, MeasuresEveryPhaseOverTheWholeDrive) {
  test::TempDir dir;
  const PipelineBenchmarkResult r = benchmarkSmallDrive(dir, {"klt"});
  EXPECT_EQ(r.frames, 30u);
  EXPECT_EQ(r.annotatedFrames, 2u);
  for (const char* key : {"decode_color_fps", "decode_fps", "detect_klt_fps", "apply_fps", "annotate_fps", "sweep_load_ms",
                          "sweep_point_ms", "sweep_threshold_ms", "sweep_full_ms"})
    EXPECT_NE(r.phase(key), nullptr) << key;
  EXPECT_EQ(r.phase("decode_fps")->items, 30u);
  EXPECT_EQ(r.phase("detect_klt_fps")->items, 20u);  // pairs: frames 10..29 (lag 10)
  EXPECT_EQ(r.phase("annotate_fps")->items, 30u);
  EXPECT_EQ(r.sweepTestFrames, 2u);  // no truth: the hand masks are scored (classed by their dots where klt fails)
  // The appearance classifier: trained on the 2 painted frames, then every frame annotated with it.
  ASSERT_NE(r.phase("classifier_train_ms"), nullptr) << (r.notes.empty() ? "" : r.notes.front());
  EXPECT_EQ(r.phase("classifier_train_ms")->items, 2u);
  EXPECT_EQ(r.phase("classifier_apply_fps")->items, 30u);
  EXPECT_EQ(r.phase("annotate_classifier_fps")->items, 30u);
  // The scratch masks are removed after the run.
  EXPECT_FALSE(std::filesystem::exists(dir / "scratch" / "regions"));

  const nlohmann::json j = r.toJson();
  for (const char* key : {"decode_fps", "decode_color_fps", "annotate_fps", "annotate_vs_decode", "peak_rss_mb",
                          "detect_klt_fps", "detect_klt_vs_decode", "sweep_point_ms", "sweep_full_ms", "classifier_apply_vs_decode",
                          "annotate_classifier_fps"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_DOUBLE_EQ(j["annotate_vs_decode"].get<double>(), r.phase("annotate_fps")->rate / r.decodeCeiling());
  EXPECT_GT(j["peak_rss_mb"].get<double>(), 1.0);
  EXPECT_NE(r.toText().find("vs decode"), std::string::npos);
}

// The calibrated detector is timed the same way: klt over the drive plus the
// gains fitted on the hand dots, which are among its frames.
TEST(PipelineBenchmark, TimesACalibratedDetectorLikeADetector) {
  test::TempDir dir;
  const PipelineBenchmarkResult r = benchmarkSmallDrive(dir, {"klt-cal"});
  ASSERT_NE(r.phase("detect_klt-cal_fps"), nullptr);
  EXPECT_EQ(r.phase("detect_klt-cal_fps")->items, 20u);
  EXPECT_TRUE(r.toJson().contains("detect_klt-cal_vs_decode"));
  EXPECT_NE(r.phase("annotate_fps"), nullptr);  // and annotate classes its frames with it
}

TEST(PipelineBenchmark, WithoutHandAnnotationsOnlyDecodeAndDetect) {
  test::TempDir dir;
  test::writeImageDrive(dir / "d", 0, 15, {64, 48});
  PipelineBenchmarkOptions o;
  o.methods = {"klt"};
  const PipelineBenchmarkResult r = runPipelineBenchmark(Drive::open(dir / "d"), o);
  EXPECT_NE(r.phase("detect_klt_fps"), nullptr);
  EXPECT_EQ(r.phase("annotate_fps"), nullptr);
  ASSERT_EQ(r.notes.size(), 1u);
  EXPECT_NE(r.notes[0].find("no hand-annotated frames"), std::string::npos);
}

TEST(PeakMemory, ResetLowersThePeakAfterAFreedBlock) {
  if (!PeakMemory::reset()) GTEST_SKIP() << "this kernel does not let a process reset its peak";
  {
    std::vector<char> big(64 << 20, 1);  // touched: resident
    EXPECT_GT(PeakMemory::peakMiB(), 60.0);
  }
  ASSERT_TRUE(PeakMemory::reset());
  EXPECT_LT(PeakMemory::peakMiB(), PeakMemory::currentMiB() + 32.0);
}

}  // namespace
}  // namespace digihead
