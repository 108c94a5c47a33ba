#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "common/error.h"
#include "drive/annotation_store.h"
#include "test_support.h"

using namespace digihead;
using digihead::test::TempDir;
using digihead::test::writeText;

TEST(MovementDots, RoundTrip) {
  TempDir tmp;
  AnnotationStore store(tmp / "annotations");
  MovementDots dots;
  dots.set({10, 331.25, 240.5, {}});
  dots.set({20, 0.1, 0.2, {}});
  store.writeMovement(dots);
  const MovementDots back = store.readMovement(cv::Size(640, 480));
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back.find(10)->x, 331.25);
  EXPECT_EQ(back.find(20)->y, 0.2);
  EXPECT_EQ(back.find(15), nullptr);
}

TEST(MovementDots, ExtraColumnsSurvive) {
  TempDir tmp;
  writeText(tmp / "m.csv", "frame,dot_x,dot_y,yaw_change_deg\n10,320,240,-1.5\n");
  const MovementDots d = MovementDots::read(tmp / "m.csv");
  d.write(tmp / "m2.csv");
  EXPECT_EQ(digihead::test::readText(tmp / "m2.csv"), "frame,dot_x,dot_y,yaw_change_deg\n10,320,240,-1.5\n");
}

TEST(MovementDots, DotOutsideFrameAndDuplicatesAreErrors) {
  TempDir tmp;
  writeText(tmp / "m.csv", "frame,dot_x,dot_y\n10,320,240\n11,700,240\n");
  try {
    MovementDots::read(tmp / "m.csv", cv::Size(640, 480));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "line 3");
    EXPECT_NE(std::string(e.what()).find("outside the 640x480 frame"), std::string::npos);
  }
  writeText(tmp / "m.csv", "frame,dot_x,dot_y\n10,320,240\n10,321,240\n");
  EXPECT_THROW(MovementDots::read(tmp / "m.csv"), InputError);
}

TEST(RegionMask, RoundTripIsExact) {
  TempDir tmp;
  AnnotationStore store(tmp / "annotations");
  cv::Mat m(48, 64, CV_8UC1, cv::Scalar(0));
  m(cv::Rect(0, 24, 64, 24)).setTo(1);
  m(cv::Rect(0, 0, 10, 24)).setTo(2);
  store.writeMask(7, m);
  store.writeMask(1200, m);
  EXPECT_EQ(store.maskFrames(), (std::vector<int>{7, 1200}));
  const cv::Mat back = store.readMask(7, cv::Size(64, 48));
  EXPECT_EQ(cv::countNonZero(back != m), 0);
  EXPECT_TRUE(std::filesystem::exists(tmp / "annotations/regions/000007.png"));
}

TEST(RegionMask, BadValuesSizeAndChannelsNameTheFile) {
  TempDir tmp;
  const auto p = tmp / "bad.png";
  cv::Mat m(4, 6, CV_8UC1, cv::Scalar(1));
  m.at<uchar>(2, 3) = 7;
  cv::imwrite(p.string(), m);
  try {
    readRegionMask(p, cv::Size(6, 4));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), p.string() + ": pixel (3, 2): value 7 is not 0 (unannotated), 1 (safe) or 2 (unsafe)");
  }
  cv::imwrite(p.string(), cv::Mat(4, 6, CV_8UC1, cv::Scalar(1)));
  EXPECT_THROW(readRegionMask(p, cv::Size(8, 4)), InputError);
  cv::imwrite(p.string(), cv::Mat(4, 6, CV_8UC3, cv::Scalar(1, 1, 1)));
  EXPECT_THROW(readRegionMask(p, cv::Size(6, 4)), InputError);
  writeText(p, "\x89PNG garbage");
  EXPECT_THROW(readRegionMask(p), InputError);
  EXPECT_THROW(writeRegionMask(tmp / "w.png", cv::Mat(4, 4, CV_8UC1, cv::Scalar(3))), std::invalid_argument);
}
