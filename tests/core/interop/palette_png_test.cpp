#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "common/error.h"
#include "interop/label_classes.h"
#include "interop/palette_png.h"

namespace digihead {
namespace {

TEST(VocPalette, HasVocDevkitColours) {
  const std::vector<cv::Vec3b> p = vocPalette();
  ASSERT_EQ(p.size(), 256u);
  EXPECT_EQ(p[0], cv::Vec3b(0, 0, 0));
  EXPECT_EQ(p[1], cv::Vec3b(128, 0, 0));
  EXPECT_EQ(p[2], cv::Vec3b(0, 128, 0));
  EXPECT_EQ(p[3], cv::Vec3b(128, 128, 0));
  EXPECT_EQ(p[15], cv::Vec3b(192, 128, 128));  // person
  EXPECT_EQ(p[255], cv::Vec3b(224, 224, 192));  // void
}

TEST(PalettePng, RoundTripKeepsIndicesAndPalette) {
  cv::Mat indices(7, 9, CV_8UC1);
  cv::RNG rng(3);
  rng.fill(indices, cv::RNG::UNIFORM, 0, 256);
  const std::vector<cv::Vec3b> palette = vocPalette();
  const std::vector<unsigned char> bytes = encodePalettePng(indices, palette);
  const PalettePng back = decodePalettePng(bytes, "test.png");
  EXPECT_EQ(cv::countNonZero(back.indices != indices), 0);
  EXPECT_EQ(back.palette, palette);
  // Any PNG reader sees the palette's colours (OpenCV expands to BGR).
  const cv::Mat bgr = cv::imdecode(bytes, cv::IMREAD_COLOR);
  const cv::Vec3b rgb = palette[indices.at<unsigned char>(2, 3)];
  EXPECT_EQ(bgr.at<cv::Vec3b>(2, 3), cv::Vec3b(rgb[2], rgb[1], rgb[0]));
}

TEST(PalettePng, RefusesOtherPngsAndNonPngs) {
  std::vector<unsigned char> grey;
  cv::imencode(".png", cv::Mat(4, 4, CV_8UC1, cv::Scalar(1)), grey);
  try {
    decodePalettePng(grey, "grey.png");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "grey.png: is not an indexed-colour (palette) PNG (colour type 0)");
  }
  const std::vector<unsigned char> junk = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  EXPECT_THROW(decodePalettePng(junk, "junk.png"), InputError);
  std::vector<unsigned char> cut = encodePalettePng(cv::Mat(40, 40, CV_8UC1, cv::Scalar(2)), vocPalette());
  cut.resize(cut.size() - 30);
  EXPECT_THROW(decodePalettePng(cut, "cut.png"), InputError);
}

}  // namespace
}  // namespace digihead
