#pragma once

#include <optional>
#include <span>
#include <vector>

#include "accel/accel_features.h"
#include "accel/tids.h"
#include "drive/accel_stream.h"

namespace digihead {

/// How the per-frame accelerometer stream becomes feature rows.
struct AccelFeatureOptions {
  bool wide = false;        ///< add the wider features of section 4.5
  /// Local smoothing (section 4.5, reading note 6): each sample replaced by the
  /// mean of itself and the `smoothWindow` previous samples; 0 = off. The
  /// thesis used 10.
  int smoothWindow = 0;
  int blockSize = Tids::kDefaultBlockSize;  ///< TIDS block size n
};

/// Mean of x[i−w] … x[i] for each i (a TIDS window sum, O(1) per sample).
/// The first w samples have fewer than w predecessors: they are NaN, not a
/// mean over fewer samples (same reason as AccelFeatures: a row is either the
/// defined feature or absent).
std::vector<double> smoothTrailing(std::span<const double> x, int w, int blockSize = Tids::kDefaultBlockSize);

/// The features of one drive's per-frame accelerometer stream, frame by frame.
///
/// Stream indexing: the per-frame stream starts at the first frame with a
/// value (PerFrameAccel gives NaN before the first sample; gap filling makes
/// every later frame valid). With smoothing, the first `smoothWindow` of those
/// frames have no smoothed value either. A frame gets a feature row when the
/// (smoothed) stream has at least AccelFeatures::maxBack() values up to and
/// including it; ready() says which frames those are.
class AccelFeatureStream {
 public:
  AccelFeatureStream(const PerFrameAccel& perFrame, AccelFeatureOptions o);

  const AccelFeatures& features() const { return m_features; }
  const AccelFeatureOptions& options() const { return m_o; }
  /// First frame with a feature row (if any frame has one).
  std::optional<int> firstReadyFrame() const;
  bool ready(int frame) const;
  /// Feature row of `frame`; std::out_of_range unless ready(frame).
  std::vector<double> row(int frame) const;
  /// Writes the row into `out` (size ≥ features().count()); same checks.
  void row(int frame, std::span<double> out) const;
  /// The TIDS the features read (the smoothed stream when smoothing is on).
  const Tids& tids() const { return m_tids; }

 private:
  AccelFeatureOptions m_o;
  AccelFeatures m_features;
  Tids m_tids;
  int m_streamFirstFrame = 0;  ///< frame of TIDS index 0
};

}  // namespace digihead
