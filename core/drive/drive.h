#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "drive/frame_source.h"

namespace digihead {

/// A drive: the folder that holds one recorded (or generated) trip. This class
/// owns `drive.json`; see docs/formats.md for the contract.
///
///   drive.json            metadata (this class)
///   frames/%06d.jpg       or a video file ("video" key)
///   accel.csv             lateral accelerometer samples (AccelStream)
///   annotations/          hand annotations (AnnotationStore)
///   truth/                exact ground truth, synthetic drives only
class Drive {
 public:
  static constexpr int kFormatVersion = 1;
  static constexpr const char* kFormatName = "digihead-drive";

  /// Opens and validates `dir/drive.json`.
  /// @throws InputError naming drive.json and the key at fault
  static Drive open(const std::filesystem::path& dir);

  /// A new drive in `dir` (not yet saved) with image-sequence frames.
  static Drive create(const std::filesystem::path& dir, std::string name, double fps);

  /// Writes drive.json atomically; keys this version does not know are kept.
  void save() const;

  const std::filesystem::path& dir() const { return m_dir; }
  std::filesystem::path jsonPath() const { return m_dir / "drive.json"; }
  std::filesystem::path accelPath() const { return m_dir / "accel.csv"; }
  std::filesystem::path annotationsDir() const { return m_dir / "annotations"; }
  std::filesystem::path truthDir() const { return m_dir / "truth"; }

  const std::string& name() const { return m_name; }
  void setName(std::string n) { m_name = std::move(n); }
  double fps() const { return m_fps; }
  void setFps(double fps) { m_fps = fps; }
  /// Frames between the two frames a movement compares (thesis: 10 ≈ 1/3 s).
  int movementLag() const { return m_lag; }
  void setMovementLag(int lag) { m_lag = lag; }

  /// Image-sequence pattern relative to dir(), e.g. "frames/%06d.jpg"; empty for a video drive.
  const std::string& framesPattern() const { return m_framesPattern; }
  /// Video file relative to dir(); empty for an image-sequence drive.
  const std::string& video() const { return m_video; }
  void setFramesPattern(std::string p) { m_framesPattern = std::move(p); m_video.clear(); }
  void setVideo(std::string v) { m_video = std::move(v); m_framesPattern.clear(); }

  /// The camera's horizon row and straight-ahead column in pixels of the
  /// drive's frames ("horizon_row", "centre_column"); nullopt: estimated
  /// (movement/horizon_estimation.h).
  std::optional<double> horizonRow() const { return m_horizonRow; }
  std::optional<double> centreColumn() const { return m_centreColumn; }
  void setHorizonRow(std::optional<double> row) { m_horizonRow = row; }
  void setCentreColumn(std::optional<double> column) { m_centreColumn = column; }

  /// Keys of drive.json beyond the ones above (generator parameters, intrinsics, ...).
  nlohmann::json& extra() { return m_extra; }
  const nlohmann::json& extra() const { return m_extra; }

  /// A fresh reader of the drive's frames (each thread opens its own).
  std::unique_ptr<FrameSource> openFrames() const;
  /// The size of the drive's frames (its first frame's; a video's stream
  /// size). Opens the frames to read it, so callers keep the value.
  /// @throws InputError when the drive has no readable frame
  cv::Size frameSize() const;

 private:
  std::filesystem::path m_dir;
  std::string m_name;
  double m_fps = 30;
  int m_lag = 10;
  std::string m_framesPattern = "frames/%06d.jpg";
  std::string m_video;
  int m_videoFirstFrame = 0;
  std::optional<double> m_horizonRow, m_centreColumn;
  nlohmann::json m_extra = nlohmann::json::object();
};

}  // namespace digihead
