// COCO's run-length encoding against examples worked out by hand from its
// definition (pycocotools maskApi: column-major runs starting with 0s; the
// string form stores each count from the third on as the difference to the
// count two before, in 5-bit groups, least significant first, char = 48 + group,
// 0x20 = more groups follow, 0x10 of the last group = the sign).
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "interop/coco_rle.h"

namespace digihead {
namespace {

cv::Mat maskOf(int rows, int cols, std::initializer_list<unsigned char> values) {
  cv::Mat m(rows, cols, CV_8UC1);
  std::copy(values.begin(), values.end(), m.begin<unsigned char>());
  return m;
}

// 3 wide × 2 high:
//   row 0: 0 1 1
//   row 1: 0 0 1
// Column-major: (col 0) 0 0, (col 1) 1 0, (col 2) 1 1 → 0 0 1 0 1 1
// Runs: two 0s, one 1, one 0, two 1s → counts [2, 1, 1, 2].
// String: 2 → '2'; 1 → '1'; 1 → '1'; the fourth is stored as 2 − counts[1] = 1 → '1'. "2111".
TEST(CocoRle, ThreeByTwoByHand) {
  const cv::Mat m = maskOf(2, 3, {0, 1, 1, 0, 0, 1});
  const CocoRle rle = encodeCocoRle(m, 1);
  EXPECT_EQ(rle.height, 2);
  EXPECT_EQ(rle.width, 3);
  EXPECT_EQ(rle.counts, (std::vector<std::uint32_t>{2, 1, 1, 2}));
  EXPECT_EQ(cocoRleToString(rle.counts), "2111");
  EXPECT_EQ(cocoRleFromString("2111"), rle.counts);
  EXPECT_EQ(cv::countNonZero(decodeCocoRle(rle) != m), 0);
}

// Pixel (0, 0) set: the first run of 0s is empty. 4 wide × 2 high:
//   row 0: 1 1 1 1
//   row 1: 1 1 0 1
// Column-major: 1 1 | 1 1 | 1 0 | 1 1 → five 1s, one 0, two 1s → counts [0, 5, 1, 2].
// String: 0 → '0' (48); 5 → '5'; 1 → '1'; the fourth: 2 − counts[1] = 2 − 5 = −3.
//   −3 & 0x1f = 29 (0b11101), −3 >> 5 = −1; the group's sign bit 0x10 is set and
//   what remains is all sign (−1), so no more groups: 48 + 29 = 77 = 'M'. "051M".
TEST(CocoRle, NegativeDifferenceByHand) {
  const cv::Mat m = maskOf(2, 4, {1, 1, 1, 1, 1, 1, 0, 1});
  const CocoRle rle = encodeCocoRle(m, 1);
  EXPECT_EQ(rle.counts, (std::vector<std::uint32_t>{0, 5, 1, 2}));
  EXPECT_EQ(cocoRleToString(rle.counts), "051M");
  EXPECT_EQ(cocoRleFromString("051M"), rle.counts);
}

// A count above 15 needs two groups. 8 wide × 5 high, all set but (0, 0):
// counts [1, 39]. 39 = 0b100111: low group 7 (0b00111), then 39 >> 5 = 1 is
// left, so 7 | 0x20 = 39 → 48 + 39 = 87 = 'W', then 1 → '1'. "1W1".
// And 16 alone (first group 0b10000 has the sign bit, so a second group 0 must
// say "positive"): 16 | 0x20 = 48, written 48 + 48 = 96 = '`', then 0 → '0'.
TEST(CocoRle, MultiGroupCountsByHand) {
  cv::Mat m(5, 8, CV_8UC1, cv::Scalar(1));
  m.at<unsigned char>(0, 0) = 0;
  const CocoRle rle = encodeCocoRle(m, 1);
  EXPECT_EQ(rle.counts, (std::vector<std::uint32_t>{1, 39}));
  EXPECT_EQ(cocoRleToString(rle.counts), "1W1");
  EXPECT_EQ(cocoRleToString({16}), "`0");
  EXPECT_EQ(cocoRleFromString("`0"), (std::vector<std::uint32_t>{16}));
  EXPECT_EQ(cocoRleFromString("1W1"), rle.counts);
}

// Nothing set: one run of 0s covering all W×H pixels (3 × 2 = 6 → '6').
TEST(CocoRle, EmptyMask) {
  const CocoRle rle = encodeCocoRle(cv::Mat(2, 3, CV_8UC1, cv::Scalar(0)), 1);
  EXPECT_EQ(rle.counts, (std::vector<std::uint32_t>{6}));
  EXPECT_EQ(cocoRleToString(rle.counts), "6");
}

TEST(CocoRle, RoundTripOfARandomMask) {
  cv::Mat m(37, 53, CV_8UC1);
  cv::RNG rng(7);
  rng.fill(m, cv::RNG::UNIFORM, 0, 3);
  for (unsigned char v : {0, 1, 2}) {
    const CocoRle rle = encodeCocoRle(m, v);
    EXPECT_EQ(cocoRleFromString(cocoRleToString(rle.counts)), rle.counts);
    EXPECT_EQ(cv::countNonZero(decodeCocoRle(rle) != (m == v) / 255), 0);
  }
}

TEST(CocoRle, BadStringsAreRefused) {
  EXPECT_THROW(cocoRleFromString("2\x7f"), std::invalid_argument);  // outside '0'…'o'
  EXPECT_THROW(cocoRleFromString("W"), std::invalid_argument);      // 'W' says more groups follow
  CocoRle short_{2, 3, {2, 1}};
  EXPECT_THROW(decodeCocoRle(short_), std::invalid_argument);      // sums to 3, not 6
}

}  // namespace
}  // namespace digihead
