#pragma once

#include <filesystem>
#include <map>
#include <vector>

#include "annotate/frame_annotator.h"
#include "common/frame_range.h"
#include "common/progress.h"
#include "drive/drive.h"
#include "drive/unreadable_frames.h"
#include "pgrid/frame_classes.h"

namespace digihead {

struct DriveAnnotationOptions {
  FrameRange range;         ///< only these frames (half-open): shards of one drive with tiling ranges give exactly the files of one run
  bool confidence = false;  ///< also write OUT/confidence/NNNNNN.png (255 = safe)
  bool overlay = false;     ///< also write OUT/overlay/NNNNNN.jpg (frame blended with the classes)
  /// zlib level of the PNGs, or −1: OpenCV's fast default (SUB row filter,
  /// level 1, RLE strategy), measured 2.3× faster than an explicit level 1
  /// (which turns on libpng's adaptive filtering) and a little smaller for
  /// these masks; either way the decoded pixels are the same.
  int pngCompression = -1;
  int workers = 0;  ///< 0 = all cores
  /// Frames that cannot be decoded: recorded and skipped (an annotator that
  /// reads pixels writes nothing for them; the grids still write the mask,
  /// only the preview is skipped); null = the first one is an InputError.
  UnreadableFrames* unreadable = nullptr;
};

struct DriveAnnotationResult {
  std::size_t frames = 0;              ///< frames in the range
  std::size_t framesWithoutClass = 0;  ///< no movement estimate: annotated as Center
  std::size_t framesUnreadable = 0;    ///< skipped by the unreadable-frame policy (no mask from a pixel annotator)
  std::map<MovementClass, std::size_t> framesPerClass;
  double seconds = 0;
};

/// The overlay preview of a frame's region mask: safe tinted blue, unsafe
/// red (40 %), unannotated pixels left as they are. `bgr` CV_8UC3, `labels`
/// CV_8UC1 of the same size with values 0/1/2.
cv::Mat regionOverlay(const cv::Mat& bgr, const cv::Mat& labels);
/// The preview encoded as JPEG (quality 85), as annotate writes it.
std::vector<unsigned char> encodeRegionOverlay(const cv::Mat& bgr, const cv::Mat& labels);

/// Auto-annotates every present frame of `options.range` with any annotator
/// (the one drive loop of `annotate`, the benchmarks and the workbench): a
/// frame's class comes from `shifts` (classified with the annotator's bands;
/// Center without one), its mask is written as OUT/regions/NNNNNN.png — the
/// layout of a drive's annotation folder, so AnnotationStore(OUT) reads it.
/// Frames run in parallel, one per worker, streamed; an annotator that does
/// not read pixels is asked once per class and each class's PNG encoded once.
/// Every file is written atomically (deferred durability, one syncOutputs()
/// at the end), so a cancelled run (JobCancelled) leaves only whole files.
/// @throws std::invalid_argument if the annotator does not fit the drive's
///         frame size; InputError for a bad frame (unless options.unreadable skips it)
DriveAnnotationResult annotateDrive(const Drive& drive, const FrameAnnotator& annotator, const FrameShifts& shifts,
                                    const std::filesystem::path& out, const DriveAnnotationOptions& options,
                                    const JobControl& job = {});

}  // namespace digihead
