#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/progress.h"
#include "drive/drive.h"

namespace digihead {

struct PipelineBenchmarkOptions {
  std::vector<std::string> methods{"klt", "thesis"};  ///< detectors timed over the drive
  std::string annotateMethod = "klt";                 ///< the detector of the end-to-end annotate run
  int workers = 0;                                    ///< 0 = all cores
  int cell = 5;
  double threshold = 0.9;
  bool sweep = true;  ///< time one sweep point and the default sweep (needs hand annotations)
  bool classifier = true;  ///< train the appearance classifier on the hand-painted frames and time annotating with it
  /// Scratch folder for the masks annotate writes (emptied after each run).
  std::filesystem::path scratch;
};

/// One measured phase. `rate` is items/s (frames, frame pairs) or 0 where a
/// phase is timed in milliseconds instead.
struct BenchmarkPhase {
  std::string key;    ///< JSON key, e.g. "decode_fps", "detect_klt_fps", "sweep_point_ms"
  std::string label;  ///< human-readable
  std::size_t items = 0;
  double seconds = 0;
  double rate = 0;
  double milliseconds = 0;
  double peakMiB = 0;  ///< peak resident memory during the phase
};

struct PipelineBenchmarkResult {
  std::string drive;
  int width = 0, height = 0;
  std::size_t frames = 0, annotatedFrames = 0, sweepTestFrames = 0;
  int workers = 0;
  bool perPhasePeaks = false;  ///< false: the kernel refused to reset the peak; peaks are cumulative
  std::vector<BenchmarkPhase> phases;
  std::vector<std::string> notes;  ///< phases skipped and why

  const BenchmarkPhase* phase(const std::string& key) const;
  /// The reduced-greyscale decode rate: the ceiling every rate is compared with.
  double decodeCeiling() const;
  /// The table: phase, rate or time, ratio to the ceiling, peak memory.
  std::string toText() const;
  /// Documented in docs/performance.md ("bench JSON").
  nlohmann::json toJson() const;
};

/// Measures the pipeline on a drive, phase by phase, each over the whole
/// drive: JPEG decode (colour, reduced greyscale), movement detection per
/// method, grid apply + mask write, annotate end to end (detect + apply +
/// write, the CLI's default options), and — if the drive has hand
/// annotations — one sweep point and the default sweep over the drive's truth
/// masks (or its hand masks when it has no truth).
/// @throws InputError for a bad drive, JobCancelled
PipelineBenchmarkResult runPipelineBenchmark(const Drive& drive, const PipelineBenchmarkOptions& options,
                                             const JobControl& job = {});

}  // namespace digihead
