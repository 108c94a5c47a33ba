#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace digihead {

/// One accelerometer reading, stamped with the frame it was recorded at.
struct AccelSample {
  int frame = 0;
  double lateral = 0;          ///< m/s², positive = acceleration towards the vehicle's right
  std::vector<double> extras;  ///< values of AccelStream::extraColumns(), in order
};

/// The accelerometer resampled onto frames with the thesis's gap filling.
struct PerFrameAccel {
  int firstFrame = 0;
  /// lateral[i] belongs to frame firstFrame + i: the last sample recorded at or
  /// before that frame. Frames before the first sample have none: NaN (a live
  /// system would not know the future, so we never borrow a later sample).
  std::vector<double> lateral;
  /// How many samples were recorded on exactly that frame (0 = gap filled, or none yet).
  std::vector<int> samplesOnFrame;

  /// Frames that have a value (own sample or gap-filled).
  std::size_t covered() const;
  /// Frames with at least one sample of their own.
  std::size_t withOwnSample() const;
};

/// The `accel.csv` of a drive: header `frame,lateral[,extra…]`, rows in
/// non-decreasing frame order (several rows per frame are normal).
class AccelStream {
 public:
  /// @throws InputError naming the file and line for a missing header/column,
  ///         a non-numeric, NaN or infinite cell, or a decreasing frame number
  static AccelStream read(const std::filesystem::path& path);
  /// Writes atomically, extras included.
  void write(const std::filesystem::path& path) const;

  const std::vector<AccelSample>& samples() const { return m_samples; }
  const std::vector<std::string>& extraColumns() const { return m_extraColumns; }

  void setExtraColumns(std::vector<std::string> names) { m_extraColumns = std::move(names); }
  /// Appends a sample; frames must not decrease (std::invalid_argument otherwise).
  void append(AccelSample s);

  /// Gap-filled per-frame values for frames [first, last].
  PerFrameAccel perFrame(int first, int last) const;

 private:
  std::vector<std::string> m_extraColumns;
  std::vector<AccelSample> m_samples;
};

}  // namespace digihead
