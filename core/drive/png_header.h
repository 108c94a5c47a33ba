#pragma once

#include <optional>
#include <span>

#include <opencv2/core/types.hpp>

namespace digihead {

/// The image size in a PNG's header (IHDR), without decoding: lets loaders
/// reject a wrong-sized or non-PNG file before a decoder allocates for it
/// (a forged header may claim gigapixels). Empty if `bytes` do not start with
/// the PNG signature and an IHDR chunk.
std::optional<cv::Size> pngImageSize(std::span<const unsigned char> bytes);

}  // namespace digihead
