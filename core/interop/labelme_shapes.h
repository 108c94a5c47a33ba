#pragma once

#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>

namespace digihead {

/// One labelme polygon: a label and its vertices in pixel coordinates (pixel
/// centres on integers, x right, y down).
struct LabelmeShape {
  std::string label;
  std::vector<cv::Point> points;
};

/// labelme's label for pixels that a later polygon returns to unannotated.
inline constexpr const char* kLabelmeBackground = "_background_";

/// The polygons of a region mask (CV_8UC1, 0/1/2) for labelme.
///
/// Each connected region (8-connected) of safe or unsafe pixels gives one
/// polygon, its outer boundary (cv::findContours) simplified by
/// cv::approxPolyDP to within `tolerance` pixels. labelme polygons have no
/// holes, so a hole is drawn by what fills it: the regions inside a hole are
/// polygons of their own, and an unannotated region enclosed by others (one
/// not touching the image border) becomes a `_background_` polygon. Shapes
/// are listed largest area first, so painting them in file order (as labelme
/// and import-labels do) puts everything inside a hole on top of the polygon
/// around it. Polygons with fewer than three vertices after simplification
/// (one-pixel specks and lines) are left out.
std::vector<LabelmeShape> maskToLabelmeShapes(const cv::Mat& mask, double tolerance);

/// Paints `shapes` in order into a mask of `size`, each with `values[i]`
/// (cv::fillPoly, 8-connected, the boundary included).
cv::Mat paintLabelmeShapes(const std::vector<std::vector<cv::Point>>& polygons, const std::vector<unsigned char>& values,
                           cv::Size size);

}  // namespace digihead
