#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

namespace digihead {

/// An indexed-colour PNG (colour type 3): a palette index per pixel and the
/// palette's RGB entries. OpenCV's imread expands such files to BGR and its
/// imwrite cannot write them, so these go through libpng.
struct PalettePng {
  cv::Mat indices;                  ///< CV_8UC1, one palette index per pixel
  std::vector<cv::Vec3b> palette;   ///< RGB (not BGR), at most 256 entries
};

/// Encodes `indices` (CV_8UC1) with `palette` (RGB, 1 to 256 entries; every
/// index must be below its size) as an 8-bit palette PNG. Written for speed
/// (label images are flat): no row filter, zlib's run-length strategy at level 1.
/// @throws std::invalid_argument on a bad mask or palette, std::runtime_error if libpng fails
std::vector<unsigned char> encodePalettePng(const cv::Mat& indices, std::span<const cv::Vec3b> palette);

/// Encodes an 8-bit grey image (CV_8UC1) as a grey PNG, with the same fast
/// settings (no row filter, zlib's run-length strategy, level 1).
std::vector<unsigned char> encodeGreyPng(const cv::Mat& grey);

/// Decodes a palette PNG (bit depths 1, 2, 4 and 8 are all expanded to one index a byte).
/// @param name the file named in errors
/// @throws InputError naming `name` if the bytes are not a PNG or not indexed colour
PalettePng decodePalettePng(std::span<const unsigned char> bytes, const std::string& name);

/// Reads and decodes the palette PNG at `path`.
/// @throws InputError naming the file
PalettePng readPalettePng(const std::filesystem::path& path);

}  // namespace digihead
