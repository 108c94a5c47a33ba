#pragma once

#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "common/error.h"
#include "common/frame_range.h"

namespace cv {
class VideoCapture;
}

namespace digihead {

/// A frame the drive lists but that cannot be used: the image is corrupt or
/// truncated, its size differs from the drive's, or the video ends before it.
/// Batch jobs catch this (see UnreadableFrames) to skip the frame and go on;
/// a frame that is simply absent (has() is false) is a plain InputError.
class UnreadableFrameError : public InputError {
 public:
  UnreadableFrameError(std::string file, int frame, const std::string& what);
  int frame() const { return m_frame; }

 private:
  int m_frame;
};

/// How a frame is decoded. GrayHalf decodes straight to half-size greyscale
/// (libjpeg's DCT scaling for JPEG), the cheap path for batch annotation.
enum class FrameMode { Color, Gray, GrayHalf };

/// Lazily decoded frames of a drive, addressed by frame number. Frame numbers
/// run from firstFrame() to lastFrame(); numbers in between may be missing
/// (a gap in an image sequence), which has() reports. A source is not
/// thread-safe: give each worker its own via clone().
class FrameSource {
 public:
  virtual ~FrameSource() = default;

  int firstFrame() const { return m_first; }
  int lastFrame() const { return m_last; }
  /// Number of frames present (the range minus the gaps).
  std::size_t frameCount() const { return m_count; }
  bool has(int frame) const;
  /// Frame numbers in [firstFrame, lastFrame] without a frame, ascending.
  std::vector<int> missingFrames() const;
  /// The frames present, ascending.
  std::vector<int> presentFrames() const;
  /// The present frames in `range` (half-open), ascending.
  std::vector<int> presentFrames(const FrameRange& range) const;

  /// Size of every frame, taken from the first decodable one (full resolution).
  cv::Size frameSize() const { return m_size; }
  /// Whether the first frame is stored with colour channels.
  bool isColor() const { return m_color; }

  /// Decodes one frame. Colour mode gives CV_8UC3 BGR (greyscale files are
  /// expanded), the grey modes CV_8UC1.
  /// @throws InputError naming the file and frame if the frame is missing;
  ///         UnreadableFrameError (an InputError) if it cannot be decoded or
  ///         its size differs from frameSize().
  virtual cv::Mat read(int frame, FrameMode mode) = 0;

  /// An independent reader of the same frames, for another thread.
  virtual std::unique_ptr<FrameSource> clone() const = 0;

  /// Human-readable location of a frame, for messages ("frames/000012.jpg").
  virtual std::string describe(int frame) const = 0;

 protected:
  void checkSize(const cv::Mat& m, int frame, FrameMode mode) const;

  int m_first = 0;
  int m_last = -1;
  std::size_t m_count = 0;
  std::vector<bool> m_present;  // index frame − m_first
  cv::Size m_size;
  bool m_color = true;
};

/// Frames stored as numbered images, e.g. "frames/%06d.jpg" (JPEG or PNG,
/// colour or greyscale). The folder is scanned once on open.
class ImageSequenceSource final : public FrameSource {
 public:
  /// @param driveDir the drive folder
  /// @param pattern  printf-style pattern relative to driveDir with exactly one %d / %0Nd
  /// @throws InputError if the pattern is malformed, no frame matches or none
  ///         can be decoded (undecodable leading frames are skipped here and
  ///         reported by read())
  ImageSequenceSource(std::filesystem::path driveDir, std::string pattern);

  cv::Mat read(int frame, FrameMode mode) override;
  std::unique_ptr<FrameSource> clone() const override;
  std::string describe(int frame) const override;
  std::filesystem::path pathOf(int frame) const;

 private:
  ImageSequenceSource() = default;
  std::filesystem::path m_dir;
  std::string m_pattern;
  std::string m_prefix, m_suffix;  // file-name parts around the number
  int m_width = 0;                 // zero-padding width (0 = none)
  std::filesystem::path m_framesDir;
};

/// Frames of a video file read with OpenCV's VideoCapture. Frame number k is
/// the k-th decoded frame (plus `firstFrame`). Sequential reads never seek.
class VideoSource final : public FrameSource {
 public:
  /// @throws InputError if the video cannot be opened or holds no frame
  VideoSource(std::filesystem::path videoPath, int firstFrame = 0);
  ~VideoSource() override;

  cv::Mat read(int frame, FrameMode mode) override;
  std::unique_ptr<FrameSource> clone() const override;
  std::string describe(int frame) const override;

 private:
  void openCapture();
  std::filesystem::path m_path;
  std::unique_ptr<cv::VideoCapture> m_cap;
  int m_next = -1;  // frame number the capture will deliver next
};

/// Converts a decoded frame to the requested mode (shared by all sources).
cv::Mat convertFrame(const cv::Mat& decoded, FrameMode mode);

}  // namespace digihead
