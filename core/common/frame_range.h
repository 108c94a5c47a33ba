#pragma once

#include <optional>
#include <string>

namespace digihead {

/// Frames begin … end − 1: half-open, like "A:B" on every command's
/// --range, so ranges that tile a drive ("0:500", "500:1000", "1000:") cover
/// each frame once. An end that is not given is open.
struct FrameRange {
  std::optional<int> begin, end;

  bool whole() const { return !begin && !end; }
  bool contains(int frame) const { return (!begin || frame >= *begin) && (!end || frame < *end); }
  bool operator==(const FrameRange&) const = default;
};

/// "A:B", "A:", ":B" or "" (the whole drive) → FrameRange.
/// @throws std::invalid_argument naming `option` and `text` for anything else,
///         and for an empty range (B ≤ A)
FrameRange parseFrameRange(const std::string& text, const std::string& option = "--range");
/// The text parseFrameRange() reads back ("" for the whole drive).
std::string frameRangeText(const FrameRange& range);

}  // namespace digihead
