#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>

#include "common/error.h"

namespace digihead {
struct AccelSampleSet;
class MovementDots;
struct MovementEstimate;
}

namespace digihead::test {

/// A fresh folder under the system temp dir, removed when the object dies.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return m_path; }
  std::filesystem::path operator/(const std::string& s) const { return m_path / s; }

 private:
  std::filesystem::path m_path;
};

/// A frame whose pixels encode its number (so tests can tell frames apart).
cv::Mat numberedFrame(int frame, cv::Size size, bool color = true);

/// Writes a minimal image-sequence drive: drive.json and frames
/// first..first+count−1 (PNG, lossless, so pixels can be compared exactly).
void writeImageDrive(const std::filesystem::path& dir, int first, int count, cv::Size size, bool color = true,
                     const std::string& ext = "png");

/// A hand-annotated frame: its region mask and movement dot.
struct HandFrame {
  int frame;
  cv::Mat mask;
  cv::Point2d dot;
};
/// Writes the masks and dots of `frames` into `drive`/annotations. Returns the dots.
MovementDots writeHandFrames(const std::filesystem::path& drive, const std::vector<HandFrame>& frames);

/// An 8×4 image drive of 10 frames (writeImageDrive) with two hand-annotated
/// Center frames, 3 and 6: upper half unsafe, lower half safe, but for frame 6's
/// lower right quarter with `rightUnsafe`. Returns the two dots it wrote.
MovementDots writeTwoFrameDrive(const std::filesystem::path& dir, bool rightUnsafe = true);

/// The message of the InputError that `load()` throws; `none` where it throws none.
template <typename Load>
std::string errorOf(Load load, const std::string& none = "(no error)") {
  try {
    load();
  } catch (const InputError& e) {
    return e.what();
  }
  return none;
}

/// A drive of `count` JPEG frames (frames/NNNNNN.jpg, movement lag `lag`) panning
/// 2 px a frame over a blurred random texture `worldWidth` wide drawn with `seed`,
/// so that a detector finds points in it.
void writeTexturedDrive(const std::filesystem::path& dir, int count, cv::Size size, int lag, std::uint64_t seed,
                        int worldWidth);

/// Keeps the first `fraction` of a file's bytes.
void truncateFile(const std::filesystem::path& path, double fraction);

void writeText(const std::filesystem::path& path, const std::string& text);
std::string readText(const std::filesystem::path& path);
/// Every file under `dir`, relative name → bytes (empty if `dir` does not exist):
/// a snapshot to compare before and after a command.
std::map<std::string, std::string> filesUnder(const std::filesystem::path& dir);

/// Writes `dst`, a copy of the image-sequence drive `src` as another camera
/// would have filmed it: every frame and every mask (annotations/regions,
/// truth/regions) scaled by `scale` (to round(width·scale) × round(height·scale);
/// frames bilinear, masks nearest) with its top `cropTop` rows cut, movement
/// dots moved with the pixels (x' = (x + ½)·s − ½, y' = (y + ½)·s − ½ − cropTop),
/// and drive.json without its intrinsics. Only frames in [first, end) are
/// copied (end −1: to the last). Scale 1 and crop 0 copy the files byte for
/// byte (a split of the drive). Returns the copy's frame size.
cv::Size writeSecondCameraCopy(const std::filesystem::path& src, const std::filesystem::path& dst, double scale, int cropTop,
                               int first = 0, int end = -1);

/// A detector's estimate for `frame`: a shift of (shiftX, 0), nothing else set.
MovementEstimate shiftEstimate(int frame, double shiftX);

/// `rows` frames of the learners' 74 accelerometer features drawn from N(0, 1)
/// with `seed`, 640 px wide, whose shift is 10 × feature 3 + `weight40` × feature 40:
/// enough for a model file of the real feature list.
AccelSampleSet randomAccelSamples(int rows, unsigned seed, double weight40 = 0);

/// Result of running a command line through the shell.
struct CommandResult {
  int exitCode = -1;
  std::string out;  ///< standard output
  std::string err;  ///< standard error
};
/// Runs `commandLine` with /bin/sh, capturing both streams.
CommandResult runCommand(const std::string& commandLine);

}  // namespace digihead::test
