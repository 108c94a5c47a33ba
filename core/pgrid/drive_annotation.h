#pragma once


#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <vector>

#include "common/progress.h"
#include "drive/drive.h"
#include "drive/unreadable_frames.h"
#include "pgrid/frame_classes.h"
#include "pgrid/pgrid_set.h"

namespace digihead {

struct DriveAnnotationOptions {
  int cell = 5;            ///< cell size in pixels
  double threshold = 0.9;  ///< ThresholdRule
  GridWeights weights;
  bool confidence = false;  ///< also write OUT/confidence/NNNNNN.png (8-bit grid value, 255 = safe)
  bool overlay = false;     ///< also write OUT/overlay/NNNNNN.jpg (frame blended with the classes)
  int pngCompression = 1;   ///< masks are tiny either way; 1 is the fastest
  int workers = 0;          ///< 0 = all cores
  /// Only frames in [rangeBegin, rangeEnd) are written: shards of one drive
  /// with tiling ranges give exactly the files of a single run.
  int rangeBegin = std::numeric_limits<int>::min();
  int rangeEnd = std::numeric_limits<int>::max();
  /// Frames that cannot be decoded for the overlay: recorded and their
  /// preview skipped (the mask needs no pixels); null = an InputError.
  UnreadableFrames* unreadable = nullptr;
};

struct DriveAnnotationResult {
  std::size_t frames = 0;
  std::size_t framesWithoutClass = 0;  ///< no movement estimate: the Center grid was applied
  std::map<MovementClass, std::size_t> framesPerClass;
  double seconds = 0;
};

/// The overlay preview of a frame's region mask: safe tinted blue, unsafe
/// red (40 %), unannotated pixels left as they are. `bgr` CV_8UC3, `labels`
/// CV_8UC1 of the same size with values 0/1/2.
cv::Mat regionOverlay(const cv::Mat& bgr, const cv::Mat& labels);
/// The preview encoded as JPEG (quality 85), as annotate writes it.
std::vector<unsigned char> encodeRegionOverlay(const cv::Mat& bgr, const cv::Mat& labels);

/// Auto-annotates every present frame of a drive (thesis 5.2): the frame's
/// class (from `shifts`) picks the set's grid, which is thresholded into a
/// 0/1/2 mask written as OUT/regions/NNNNNN.png — the layout of a drive's
/// annotation folder, so AnnotationStore(OUT) reads the result. Since every
/// frame of one class gets the same mask, each class's PNG is encoded once;
/// frames are only decoded for the overlay. Every file is written atomically,
/// so a cancelled run (JobCancelled) leaves only whole files.
/// @throws std::invalid_argument if the set's size differs from the drive's frames
DriveAnnotationResult annotateDrive(const Drive& drive, const PGridSet& set, const FrameShifts& shifts,
                                    const std::filesystem::path& out, const DriveAnnotationOptions& options,
                                    const JobControl& job = {});

}  // namespace digihead
