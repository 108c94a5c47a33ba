#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core/mat.hpp>

namespace digihead {

/// A binary mask as COCO's run-length encoding (the `segmentation` of an
/// annotation with `iscrowd`-style RLE, as pycocotools' maskApi defines it):
/// the pixels are read in column-major order (down the first column x = 0
/// from y = 0 to H−1, then the next column), and `counts` holds the lengths of
/// alternating runs of 0s and 1s, starting with a run of 0s (which is 0 long
/// when pixel (0, 0) is set). The counts sum to width × height.
struct CocoRle {
  int height = 0;  ///< H, COCO's size[0]
  int width = 0;   ///< W, COCO's size[1]
  std::vector<std::uint32_t> counts;

  bool operator==(const CocoRle&) const = default;
};

/// Encodes the pixels of `mask` (CV_8UC1, W×H) that equal `value`.
CocoRle encodeCocoRle(const cv::Mat& mask, unsigned char value);

/// Encodes the pixels equal to `value` of a mask given already transposed
/// (`maskT` is H columns × W rows, i.e. cv::transpose of the W×H mask), so one
/// transpose serves several values: row-major over maskT is column-major over
/// the mask.
CocoRle encodeCocoRleTransposed(const cv::Mat& maskT, unsigned char value);

/// The W×H CV_8UC1 mask of `rle`: 1 where set, 0 elsewhere.
/// @throws std::invalid_argument if the counts do not sum to width × height
cv::Mat decodeCocoRle(const CocoRle& rle);

/// COCO's compressed string form of `counts` (maskApi's rleToString): each
/// count, from the third on, is replaced by its difference to the count two
/// before it; each value is then written as 5-bit groups, least significant
/// first, each group as one character 48 + (group | 0x20 if more groups
/// follow), where a value ends when the remaining bits are all copies of the
/// sign bit (0x10) of the last group written.
std::string cocoRleToString(const std::vector<std::uint32_t>& counts);

/// The counts of a compressed COCO string (maskApi's rleFrString).
/// @throws std::invalid_argument on a character outside '0'…'o', a value cut
///         short at the end of the string, or a count that decodes negative
std::vector<std::uint32_t> cocoRleFromString(std::string_view text);

}  // namespace digihead
