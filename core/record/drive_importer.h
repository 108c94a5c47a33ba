#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "common/progress.h"
#include "record/lateral_axis.h"
#include "record/sensor_log.h"

namespace digihead {

/// Build a drive from a dash-cam or phone video and, optionally, a sensor log.
struct ImportParams {
  std::filesystem::path video;
  std::filesystem::path imu;        ///< empty = no accelerometer
  SensorLogParams imuParams;
  /// Where the log starts on the video's clock, in ms: a sample logged t ms
  /// after the log's first sample is at video time t + offsetMs. Positive =
  /// the log started after the video.
  double offsetMs = 0;
  std::string lateralAxis = "auto";  ///< x, y, z, -x, -y, -z or auto (see chooseLateralAxis)
  /// false: a video-backed drive (the video is hard-linked, or copied when
  /// that is impossible; never re-encoded). true: decoded to frames/%06d.jpg.
  bool extract = false;
  bool symlink = false;              ///< video-backed: a symbolic link to the video instead of a copy
  bool onePerFrame = false;          ///< accel.csv: one gap-filled row per frame instead of every sample
  double fps = 0;                    ///< 0 = the video's own frame rate
  int jpegQuality = 95;              ///< for extract
  std::filesystem::path out;         ///< the new drive folder (must not hold files yet)
  std::string name;                  ///< default: the folder's name
};

struct ImportResult {
  std::size_t frames = 0;
  double fps = 0;
  std::string storage;               ///< "video" or "images"
  std::size_t logSamples = 0;        ///< samples in the sensor log
  std::size_t samplesWritten = 0;    ///< rows of accel.csv
  std::size_t samplesBeforeVideo = 0, samplesAfterVideo = 0;
  SensorLog log;                     ///< (axes dropped after use; metadata kept)
  LateralAxis lateral;
  nlohmann::json toJson() const;
};

/// Video time of frame k is k / fps (a constant frame rate, as dash-cams
/// record); a sample at video time v ms goes to frame floor(v · fps / 1000),
/// the frame shown when it was taken. Samples before frame 0 or after the last
/// frame are dropped and counted.
/// @throws InputError (unreadable video, malformed log: file and line named),
///         OutputError (the folder cannot be written or already holds files),
///         JobCancelled (control.stop; the partial folder is left as it is)
ImportResult importDrive(const ImportParams& p, const JobControl& control = {});

}  // namespace digihead
