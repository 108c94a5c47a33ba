#pragma once

namespace digihead {

/// Peak resident memory of this process, per phase of a job: Linux keeps the
/// high-water mark (VmHWM) and lets a process reset it (clear_refs 5), so each
/// phase can report its own peak rather than the run's.
class PeakMemory {
 public:
  /// Resets the high-water mark to the current resident size (false where the
  /// kernel does not allow it: then peaks are those of the whole run so far).
  static bool reset();
  /// The high-water mark since the last reset, in MiB (0 if unknown).
  static double peakMiB();
  /// The current resident size, in MiB (0 if unknown).
  static double currentMiB();
};

}  // namespace digihead
