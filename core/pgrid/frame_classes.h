#pragma once

#include <filesystem>
#include <map>
#include <vector>

#include <opencv2/core/types.hpp>

#include "drive/annotation_store.h"
#include "movement/movement_classifier.h"

namespace digihead {

/// Horizontal movement per frame: shiftX = dot_x − imageCentre(size).x, in
/// pixels of the full-resolution frame (positive = the earlier centre is seen
/// to the right). Frames without a usable estimate are absent.
using FrameShifts = std::map<int, double>;

/// Shifts of movement dots (hand annotations or truth).
FrameShifts shiftsFromDots(const MovementDots& dots, cv::Size frameSize);

/// Reads a per-frame detection CSV (e.g. the output of `digihead-cli detect`):
/// a header with `frame` and one of `shift_x`, `shiftX`, `shift`, `dot_x`
/// (dot_x is converted with the image centre). Empty or "nan" cells mean no
/// estimate; rows whose `flags` column (if any) has the no-estimate bit (8) are skipped.
/// @throws InputError naming the file and line for anything else malformed
FrameShifts readDetectionShifts(const std::filesystem::path& csv, cv::Size frameSize);

/// A frame with its Discrete Movement Class.
struct ClassifiedFrame {
  int frame = 0;
  MovementClass cls = 0;
};

/// Classes for `frames`: from `primary` where it has the frame, else from
/// `fallback`; frames in neither are left out and counted in `missing`.
std::vector<ClassifiedFrame> classifyFrames(const std::vector<int>& frames, const FrameShifts& primary,
                                            const FrameShifts& fallback, const MovementClassifier& classifier,
                                            int frameWidth, std::size_t* missing = nullptr);

}  // namespace digihead
