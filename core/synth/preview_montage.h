#pragma once

#include <filesystem>

#include <opencv2/core/mat.hpp>

namespace digihead {

/// A picture of a drive for documentation and quick checks: `count` frames
/// spread over the drive, each beside its truth mask (safe blue, unsafe red,
/// other lanes grey, after the thesis's colours) with the truth movement dot
/// (green) and the image centre (white cross).
cv::Mat makePreviewMontage(const std::filesystem::path& driveDir, int count = 4);
/// Writes makePreviewMontage() as a PNG (atomically).
void writePreviewMontage(const std::filesystem::path& driveDir, const std::filesystem::path& png, int count = 4);

}  // namespace digihead
