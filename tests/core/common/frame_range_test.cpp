#include "common/frame_range.h"

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace digihead {
namespace {

TEST(FrameRange, HalfOpenWithOpenEnds) {
  EXPECT_EQ(parseFrameRange(""), FrameRange{});
  EXPECT_EQ(parseFrameRange("5:12"), (FrameRange{5, 12}));
  EXPECT_EQ(parseFrameRange(":13"), (FrameRange{std::nullopt, 13}));
  EXPECT_EQ(parseFrameRange("26:"), (FrameRange{26, std::nullopt}));
  const FrameRange r{5, 12};
  EXPECT_FALSE(r.contains(4));
  EXPECT_TRUE(r.contains(5));
  EXPECT_TRUE(r.contains(11));
  EXPECT_FALSE(r.contains(12));  // B is not in A:B
  EXPECT_TRUE(FrameRange{}.whole());
  EXPECT_TRUE(FrameRange{}.contains(-7));
  for (const char* text : {"", "5:12", ":13", "26:"}) EXPECT_EQ(frameRangeText(parseFrameRange(text)), text);
}

TEST(FrameRange, BadTextNamesTheOptionAndTheValue) {
  auto message = [](const std::string& text) {
    try {
      parseFrameRange(text, "--frames");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("7"), "--frames '7' is not A:B (frames A to B−1; A: or :B leave an end open)");
  EXPECT_EQ(message("5:x"), "--frames '5:x': 'x' is not a frame number");
  EXPECT_EQ(message("4:4"), "--frames '4:4' is empty (B must be greater than A: frames A to B−1)");
  EXPECT_EQ(message("9:3"), "--frames '9:3' is empty (B must be greater than A: frames A to B−1)");
}

}  // namespace
}  // namespace digihead
