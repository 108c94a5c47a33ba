#include <algorithm>
#include <iostream>

#include <gtest/gtest.h>

#include "interop/labelme_shapes.h"
#include "interop_test_masks.h"

namespace digihead {
namespace {

double disagreement(const cv::Mat& a, const cv::Mat& b) {
  return static_cast<double>(cv::countNonZero(a != b)) / static_cast<double>(a.total());
}

cv::Mat paint(const std::vector<LabelmeShape>& shapes, cv::Size size) {
  std::vector<std::vector<cv::Point>> polygons;
  std::vector<unsigned char> values;
  for (const LabelmeShape& s : shapes) {
    polygons.push_back(s.points);
    values.push_back(s.label == "safe" ? 1 : s.label == "unsafe" ? 2 : 0);
  }
  return paintLabelmeShapes(polygons, values, size);
}

// A hole is drawn by what fills it, painted after the polygon around it.
TEST(LabelmeShapes, HolesAreDrawnByLaterShapes) {
  cv::Mat m(20, 20, CV_8UC1, cv::Scalar(0));
  m(cv::Rect(2, 2, 16, 16)).setTo(1);
  m(cv::Rect(6, 6, 8, 8)).setTo(0);  // an unannotated hole in safe
  m(cv::Rect(8, 8, 4, 4)).setTo(2);  // unsafe inside the hole
  const std::vector<LabelmeShape> shapes = maskToLabelmeShapes(m, 0);
  ASSERT_EQ(shapes.size(), 3u);
  EXPECT_EQ(shapes[0].label, "safe");
  EXPECT_EQ(shapes[1].label, kLabelmeBackground);
  EXPECT_EQ(shapes[2].label, "unsafe");
  EXPECT_EQ(shapes[0].points, (std::vector<cv::Point>{{2, 2}, {2, 17}, {17, 17}, {17, 2}}));
  EXPECT_EQ(cv::countNonZero(paint(shapes, m.size()) != m), 0);
}

TEST(LabelmeShapes, WithinTolerance) {
  for (const cv::Size size : {cv::Size(320, 240), cv::Size(640, 480)}) {
    for (double tolerance : {0.0, 0.5, 1.0, 2.0}) {
      double worst = 0;
      for (int frame : {0, 3, 5}) {
        const cv::Mat m = test::interopTestMask(size, frame);
        worst = std::max(worst, disagreement(paint(maskToLabelmeShapes(m, tolerance), size), m));
      }
      // The figure docs/formats.md quotes.
      std::cout << "[ measured ] labelme " << size.width << "x" << size.height << " tolerance " << tolerance
                << ": worst pixel disagreement " << 100 * worst << " %\n";
      EXPECT_LE(worst, tolerance == 0 ? 0.0005 : 0.005);
    }
  }
}

}  // namespace
}  // namespace digihead
