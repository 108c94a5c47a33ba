#pragma once

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace digihead::test {

/// A region mask (0/1/2) with the cases label formats must keep apart: a top
/// band left unannotated, safe road below, an unsafe blob with a hole holding
/// a safe island, an unannotated hole inside the safe road, one-pixel specks
/// and a diagonal line; shifted by `frame` so frames differ.
inline cv::Mat interopTestMask(cv::Size size, int frame) {
  cv::Mat m(size, CV_8UC1, cv::Scalar(0));
  const int w = size.width, h = size.height, s = frame % 7;
  m(cv::Rect(0, h / 3, w, h - h / 3)).setTo(1);
  cv::circle(m, {w / 2 + s, h * 2 / 3}, h / 5, cv::Scalar(2), cv::FILLED);
  cv::circle(m, {w / 2 + s, h * 2 / 3}, h / 10, cv::Scalar(1), cv::FILLED);
  cv::rectangle(m, cv::Rect(w / 8, h * 3 / 4 - s / 2, w / 10, h / 10), cv::Scalar(0), cv::FILLED);
  cv::line(m, {w * 3 / 4, h / 2}, {w - 3, h - 3}, cv::Scalar(2), 1);
  m.at<unsigned char>(1, 1 + s) = 2;
  m.at<unsigned char>(h - 2, w - 2) = 2;
  return m;
}

}  // namespace digihead::test
