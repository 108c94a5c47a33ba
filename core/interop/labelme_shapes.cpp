#include "interop/labelme_shapes.h"

#include <algorithm>
#include <numeric>

#include <opencv2/imgproc.hpp>

namespace digihead {

std::vector<LabelmeShape> maskToLabelmeShapes(const cv::Mat& mask, double tolerance) {
  CV_Assert(mask.type() == CV_8UC1);
  struct Candidate {
    LabelmeShape shape;
    double area;
  };
  std::vector<Candidate> candidates;
  const std::pair<unsigned char, const char*> labels[] = {{1, "safe"}, {2, "unsafe"}, {0, kLabelmeBackground}};
  for (const auto& [value, name] : labels) {
    const cv::Mat binary = mask == value;
    std::vector<std::vector<cv::Point>> contours;
    std::vector<cv::Vec4i> hierarchy;
    // RETR_CCOMP puts every region's outer boundary at the top level, also
    // the regions inside another's hole; the holes themselves are not needed.
    cv::findContours(binary, contours, hierarchy, cv::RETR_CCOMP, cv::CHAIN_APPROX_SIMPLE);
    for (std::size_t i = 0; i < contours.size(); ++i) {
      if (hierarchy[i][3] >= 0) continue;
      if (value == 0) {
        const cv::Rect r = cv::boundingRect(contours[i]);
        if (r.x == 0 || r.y == 0 || r.x + r.width == mask.cols || r.y + r.height == mask.rows) continue;
      }
      std::vector<cv::Point> polygon;
      cv::approxPolyDP(contours[i], polygon, tolerance, true);
      if (polygon.size() < 3) continue;
      candidates.push_back({{name, std::move(polygon)}, cv::contourArea(contours[i])});
    }
  }
  std::stable_sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) { return a.area > b.area; });
  std::vector<LabelmeShape> shapes;
  shapes.reserve(candidates.size());
  for (Candidate& c : candidates) shapes.push_back(std::move(c.shape));
  return shapes;
}

cv::Mat paintLabelmeShapes(const std::vector<std::vector<cv::Point>>& polygons, const std::vector<unsigned char>& values,
                           cv::Size size) {
  cv::Mat mask(size, CV_8UC1, cv::Scalar(0));
  for (std::size_t i = 0; i < polygons.size(); ++i) {
    const cv::Point* pts = polygons[i].data();
    const int n = static_cast<int>(polygons[i].size());
    cv::fillPoly(mask, &pts, &n, 1, cv::Scalar(values[i]), cv::LINE_8);
    cv::polylines(mask, &pts, &n, 1, true, cv::Scalar(values[i]), 1, cv::LINE_8);
  }
  return mask;
}

}  // namespace digihead
