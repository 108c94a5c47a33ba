// The hot kernels of the annotation pipeline on one 640×480 frame, single
// thread, each beside the decode ceiling measured in the same run:
//   build-x/benchmarks/digihead_kernels_benchmark
// items_per_second = frames (or frame pairs) per second.
#include <vector>

#include <benchmark/benchmark.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "eval/region_evaluation.h"
#include "movement/corner_response.h"
#include "movement/movement_detector.h"
#include "movement/thesis_point_detector.h"
#include "pgrid/probability_grid.h"

namespace {

using namespace digihead;

const cv::Size kFrame(640, 480);

// Textured like a road scene for the trackers: blurred noise at two scales.
cv::Mat texturedFrame(int shift) {
  static const cv::Mat canvas = [] {
    cv::Mat fine(kFrame.height + 40, kFrame.width + 80, CV_8UC3), coarse(fine.size(), CV_8UC3);
    cv::theRNG().state = 7;
    cv::randu(fine, 0, 255);
    cv::randu(coarse, 0, 255);
    cv::GaussianBlur(fine, fine, {0, 0}, 1.5);
    cv::GaussianBlur(coarse, coarse, {0, 0}, 6);
    cv::Mat out;
    cv::addWeighted(fine, 0.5, coarse, 0.5, 0, out);
    return out;
  }();
  return canvas(cv::Rect(40 + shift, 20, kFrame.width, kFrame.height)).clone();
}

const std::vector<unsigned char>& jpeg() {
  static const std::vector<unsigned char> bytes = [] {
    std::vector<unsigned char> b;
    cv::imencode(".jpg", texturedFrame(0), b, {cv::IMWRITE_JPEG_QUALITY, 90});
    return b;
  }();
  return bytes;
}

void decodeColour(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(cv::imdecode(jpeg(), cv::IMREAD_COLOR));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(decodeColour)->Unit(benchmark::kMillisecond);

// The annotation ceiling: libjpeg straight to half-size greyscale.
void decodeReducedGrey(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(cv::imdecode(jpeg(), cv::IMREAD_REDUCED_GRAYSCALE_2));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(decodeReducedGrey)->Unit(benchmark::kMillisecond);

// Step 1 of the thesis tracker: integral images of the colour frame.
void integralImages(benchmark::State& state) {
  const cv::Mat frame = texturedFrame(0);
  cv::Mat sum;
  for (auto _ : state) {
    cv::integral(frame, sum, CV_32S);
    benchmark::DoNotOptimize(sum.data);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(integralImages)->Unit(benchmark::kMillisecond);

// Steps 1–3 of the thesis tracker: integral images, interestingness, local maxima, descriptors.
void thesisInterestingPoints(benchmark::State& state) {
  const cv::Mat frame = texturedFrame(0);
  for (auto _ : state) benchmark::DoNotOptimize(ThesisPointDetector::interestingPoints(frame));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(thesisInterestingPoints)->Unit(benchmark::kMillisecond);

MovementDetectorOptions kltOptions() {
  MovementDetectorOptions o = defaultMovementDetectorOptions("klt");
  o.inputScale = 2;  // fed GrayHalf frames, as a drive run
  o.fullWidth = kFrame.width;
  return o;
}

cv::Mat greyHalf(int shift) {
  cv::Mat grey, half;
  cv::cvtColor(texturedFrame(shift), grey, cv::COLOR_BGR2GRAY);
  cv::resize(grey, half, {}, 0.5, 0.5, cv::INTER_AREA);
  return half;
}

// klt's per-frame work (pyramid, corners), done once per frame in a drive run.
void kltPrepare(benchmark::State& state) {
  const auto detector = createMovementDetector("klt", kltOptions());
  const cv::Mat frame = greyHalf(0);
  for (auto _ : state) benchmark::DoNotOptimize(detector->prepare(frame, kAsBoth));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(kltPrepare)->Unit(benchmark::kMillisecond);

// klt's corner strength (ours, one pass) against OpenCV's cornerMinEigenVal
// and the maximum it needs beside it (the baseline, in the same run).
void cornerResponse(benchmark::State& state) {
  const cv::Mat frame = greyHalf(0);
  cv::Mat eig;
  for (auto _ : state) benchmark::DoNotOptimize(minEigenvalueResponse(frame, eig));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(cornerResponse)->Unit(benchmark::kMillisecond);

void cornerResponseOpenCv(benchmark::State& state) {
  const cv::Mat frame = greyHalf(0);
  cv::Mat eig;
  for (auto _ : state) {
    cv::cornerMinEigenVal(frame, eig, 3);
    double maxVal = 0;
    cv::minMaxLoc(eig, nullptr, &maxVal);
    benchmark::DoNotOptimize(maxVal);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(cornerResponseOpenCv)->Unit(benchmark::kMillisecond);

// klt's per-pair work (LK tracking both ways, outlier rejection) on prepared frames.
void kltTrackPair(benchmark::State& state) {
  const auto detector = createMovementDetector("klt", kltOptions());
  const auto earlier = detector->prepare(greyHalf(0), kAsBoth);
  const auto later = detector->prepare(greyHalf(12), kAsBoth);
  for (auto _ : state) benchmark::DoNotOptimize(detector->estimatePrepared(*earlier, *later));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(kltTrackPair)->Unit(benchmark::kMillisecond);

// Grid apply: a class's cells thresholded and expanded to a frame-size mask (cell 5).
void gridApply(benchmark::State& state) {
  const CellLayout layout{kFrame, 5};
  std::vector<CellCounts> cells(static_cast<std::size_t>(layout.count()));
  for (std::size_t i = 0; i < cells.size(); ++i) cells[i] = {static_cast<std::uint64_t>(i % 7), 3, 1};
  for (auto _ : state)
    benchmark::DoNotOptimize(expandCells(classifyCells(cells, layout, ThresholdRule(0.9), GridWeights{}), layout));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(gridApply)->Unit(benchmark::kMillisecond);

// Writing a mask: PNG with the fast settings annotate uses.
void maskPngEncode(benchmark::State& state) {
  cv::Mat mask(kFrame, CV_8UC1, cv::Scalar(0));
  mask(cv::Rect(0, 240, 640, 240)).setTo(1);
  cv::rectangle(mask, {200, 300, 240, 180}, cv::Scalar(2), cv::FILLED);
  std::vector<unsigned char> out;
  for (auto _ : state) {
    cv::imencode(".png", mask, out, {cv::IMWRITE_PNG_COMPRESSION, 1});
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(maskPngEncode)->Unit(benchmark::kMillisecond);

// Evaluation counting: accuracy and completeness of a mask on the lower half.
void evaluationCounting(benchmark::State& state) {
  cv::Mat predicted(kFrame, CV_8UC1), gold(kFrame, CV_8UC1);
  cv::theRNG().state = 3;
  cv::randu(predicted, 0, 3);
  cv::randu(gold, 0, 3);
  for (auto _ : state) benchmark::DoNotOptimize(evaluateRegions(predicted, gold, RegionOfInterest{}));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(evaluationCounting)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
