#pragma once

#include <filesystem>
#include <map>
#include <string>

#include <opencv2/core/mat.hpp>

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

/// Result of running a command line through the shell.
struct CommandResult {
  int exitCode = -1;
  std::string out;  ///< standard output
  std::string err;  ///< standard error
};
/// Runs `commandLine` with /bin/sh, capturing both streams.
CommandResult runCommand(const std::string& commandLine);

}  // namespace digihead::test
