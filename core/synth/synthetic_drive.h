#pragma once

#include <filesystem>

#include "common/progress.h"
#include "synth/synth_options.h"

namespace digihead {

/// How to run the generator (does not change its output).
struct SynthRun {
  int threads = 0;         ///< worker threads; 0 = all cores
  bool writeFiles = true;  ///< false: render and encode only (for measuring speed)
};

/// What a generator run did, with its timings.
struct SynthReport {
  int frames = 0;
  int threads = 0;
  double wallSeconds = 0;     ///< whole run, planning and file writing included
  double renderSeconds = 0;   ///< wall time of the parallel frame loop
  double planSeconds = 0;     ///< route, world, trajectory (sequential)
  double framesPerSecond() const { return renderSeconds > 0 ? frames / renderSeconds : 0; }
  int annotatedFrames = 0;
  int truthDots = 0;
  int truthDotsOutside = 0;   ///< frames t ≥ lag whose truth dot falls outside the frame (omitted)
  std::size_t accelSamples = 0;
  int framesWithoutAccel = 0, framesWithSeveralAccel = 0;
  double distanceMetres = 0;
};

/// Renders a synthetic drive into `outDir` (created if needed) in the
/// project's drive format: drive.json (with the generator's options and
/// camera intrinsics), frames/%06d.jpg, accel.csv, truth/movement.csv,
/// truth/regions/ (every frame), truth/vehicle.csv, and simulated hand
/// annotations in annotations/. Frames are rendered in parallel, each from
/// its own seed: the same options give byte-identical files whatever the
/// thread count. drive.json is written last, so a folder without it is an
/// unfinished run. See docs/synthetic_drives.md.
/// @throws std::invalid_argument for bad options, OutputError if a file
///         cannot be written, JobCancelled if `job` asks to stop.
SynthReport generateSyntheticDrive(const SynthOptions& options, const std::filesystem::path& outDir, const JobControl& job,
                                   const SynthRun& run = {});

}  // namespace digihead
