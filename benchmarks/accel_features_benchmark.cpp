// Feature extraction throughput: the 74 Figure 19 features per frame from a
// TIDS (O(1) per window) against the same features from naive windowed sums
// (O(window length) per window), single-threaded, in the same run.
//   build-x/benchmarks/digihead_accel_benchmark
// items_per_second = frames per second; the ratio of the two is the speed-up.
#include <algorithm>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "accel/accel_features.h"
#include "accel/tids.h"

namespace {

using digihead::AccelFeatureDef;
using digihead::AccelFeatures;
using digihead::AccelWindow;
using digihead::Tids;

constexpr std::size_t kSamples = 1 << 20;  // ~2.9 h at 100 Hz, ~9.7 h at 30 fps

const std::vector<double>& stream() {
  static const std::vector<double> x = [] {
    std::vector<double> v(kSamples);
    std::mt19937_64 rng(5);
    std::normal_distribution<double> n(0.0, 2.0);
    for (double& e : v) e = n(rng);
    return v;
  }();
  return x;
}

void tidsFeatures(benchmark::State& state) {
  const AccelFeatures features(AccelFeatures::Options{state.range(0) != 0});
  Tids tids;
  tids.append(stream());
  std::vector<double> out(features.count());
  std::int64_t t = features.maxBack() - 1;
  for (auto _ : state) {
    features.compute(tids, t, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
    if (++t == tids.size()) t = features.maxBack() - 1;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["features"] = static_cast<double>(features.count());
}

void naiveFeatures(benchmark::State& state) {
  const AccelFeatures features(AccelFeatures::Options{state.range(0) != 0});
  // The same distinct windows as AccelFeatures::compute, summed by a loop.
  std::vector<AccelWindow> windows;
  std::vector<int> wa, wb;
  const auto index = [&](AccelWindow w) {
    const auto it = std::find(windows.begin(), windows.end(), w);
    if (it != windows.end()) return static_cast<int>(it - windows.begin());
    windows.push_back(w);
    return static_cast<int>(windows.size() - 1);
  };
  for (const auto& d : features.definitions()) {
    wa.push_back(index(d.a));
    wb.push_back(d.kind == AccelFeatureDef::Kind::DifferenceOfMeans ? index(d.b) : wa.back());
  }
  const std::vector<double>& x = stream();
  std::vector<double> sums(windows.size()), out(features.count());
  std::size_t t = static_cast<std::size_t>(features.maxBack() - 1);
  for (auto _ : state) {
    for (std::size_t w = 0; w < windows.size(); ++w) {
      const std::size_t j = t + 1 - static_cast<std::size_t>(windows[w].back);
      double s = 0;
      for (std::size_t i = j; i < j + static_cast<std::size_t>(windows[w].length); ++i) s += x[i];
      sums[w] = s;
    }
    for (std::size_t f = 0; f < out.size(); ++f)
      out[f] = features.definitions()[f].combine(sums[static_cast<std::size_t>(wa[f])], sums[static_cast<std::size_t>(wb[f])]);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
    if (++t == x.size()) t = static_cast<std::size_t>(features.maxBack() - 1);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["features"] = static_cast<double>(features.count());
}

// Building the TIDS itself, one sample at a time (a live recorder's cost).
void tidsAppend(benchmark::State& state) {
  const std::vector<double>& x = stream();
  for (auto _ : state) {
    Tids tids;
    tids.reserve(x.size());
    for (double v : x) tids.append(v);
    benchmark::DoNotOptimize(tids.entries().data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(x.size()));
}

}  // namespace

BENCHMARK(tidsFeatures)->ArgName("wide")->Arg(0)->Arg(1);
BENCHMARK(naiveFeatures)->ArgName("wide")->Arg(0)->Arg(1);
BENCHMARK(tidsAppend)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
