#include "common/frame_range.h"

#include <stdexcept>

namespace digihead {

FrameRange parseFrameRange(const std::string& text, const std::string& option) {
  FrameRange r;
  if (text.empty()) return r;
  const auto colon = text.find(':');
  if (colon == std::string::npos)
    throw std::invalid_argument(option + " '" + text + "' is not A:B (frames A to B−1; A: or :B leave an end open)");
  auto number = [&](const std::string& part) -> std::optional<int> {
    if (part.empty()) return std::nullopt;
    std::size_t used = 0;
    int v = 0;
    try {
      v = std::stoi(part, &used);
    } catch (const std::logic_error&) {  // std::stoi says only "stoi"
      used = 0;
    }
    if (used == 0 || used != part.size()) throw std::invalid_argument(option + " '" + text + "': '" + part + "' is not a frame number");
    return v;
  };
  r.begin = number(text.substr(0, colon));
  r.end = number(text.substr(colon + 1));
  if (r.begin && r.end && *r.end <= *r.begin)
    throw std::invalid_argument(option + " '" + text + "' is empty (B must be greater than A: frames A to B−1)");
  return r;
}

std::string frameRangeText(const FrameRange& range) {
  if (range.whole()) return "";
  return (range.begin ? std::to_string(*range.begin) : "") + ":" + (range.end ? std::to_string(*range.end) : "");
}

}  // namespace digihead
