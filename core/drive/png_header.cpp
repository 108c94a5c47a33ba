#include "drive/png_header.h"

#include <cstdint>
#include <cstring>

namespace digihead {

std::optional<cv::Size> pngImageSize(std::span<const unsigned char> b) {
  static constexpr unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  // Signature, IHDR length (4), "IHDR", width (4), height (4): 24 bytes.
  if (b.size() < 24 || std::memcmp(b.data(), kSignature, 8) != 0 || std::memcmp(b.data() + 12, "IHDR", 4) != 0)
    return std::nullopt;
  const auto be32 = [&](std::size_t at) {
    return static_cast<std::uint32_t>(b[at]) << 24 | static_cast<std::uint32_t>(b[at + 1]) << 16 |
           static_cast<std::uint32_t>(b[at + 2]) << 8 | static_cast<std::uint32_t>(b[at + 3]);
  };
  const std::uint32_t w = be32(16), h = be32(20);
  // PNG limits both to 2³¹−1; zero is invalid.
  if (w == 0 || h == 0 || w > 0x7fffffffu || h > 0x7fffffffu) return std::nullopt;
  return cv::Size(static_cast<int>(w), static_cast<int>(h));
}

}  // namespace digihead
