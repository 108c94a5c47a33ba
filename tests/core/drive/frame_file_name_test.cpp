#include "drive/frame_file_name.h"

#include <gtest/gtest.h>

#include "drive/annotation_store.h"

namespace digihead {
namespace {

TEST(FrameFileName, SixDigitsThenTheExtension) {
  EXPECT_EQ(frameFileName(0, "jpg"), "000000.jpg");
  EXPECT_EQ(frameFileName(42, "png"), "000042.png");
  EXPECT_EQ(frameFileName(999999, "png"), "999999.png");
  // An hour at 30 fps is 108,000 frames; ten hours and more still get a name, just wider.
  EXPECT_EQ(frameFileName(1080000, "jpg"), "1080000.jpg");
}

}  // namespace
}  // namespace digihead
