#pragma once

// Test images for the movement detectors, made in code (no fixture files).
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace digihead::test {

/// A textured canvas: blurred noise (fine texture) plus random rectangles and
/// circles (edges and corners), deterministic for a seed.
inline cv::Mat texturedCanvas(cv::Size size, unsigned seed, bool color = true) {
  cv::RNG rng(seed);
  cv::Mat noise(size, CV_8UC3);
  rng.fill(noise, cv::RNG::UNIFORM, cv::Scalar::all(0), cv::Scalar::all(256));
  cv::Mat canvas;
  cv::GaussianBlur(noise, canvas, cv::Size(0, 0), 2.0);
  cv::normalize(canvas, canvas, 0, 255, cv::NORM_MINMAX);
  const int shapes = size.area() / 1500;
  for (int i = 0; i < shapes; ++i) {
    const cv::Scalar c(rng.uniform(0, 256), rng.uniform(0, 256), rng.uniform(0, 256));
    const cv::Point p(rng.uniform(0, size.width), rng.uniform(0, size.height));
    if (i % 2) cv::rectangle(canvas, cv::Rect(p.x, p.y, rng.uniform(6, 40), rng.uniform(6, 40)), c, cv::FILLED);
    else cv::circle(canvas, p, rng.uniform(4, 20), c, cv::FILLED, cv::LINE_AA);
  }
  if (!color) cv::cvtColor(canvas, canvas, cv::COLOR_BGR2GRAY);
  return canvas;
}

/// The window of `canvas` of `size` whose left edge is at `x` (vertically centred).
inline cv::Mat window(const cv::Mat& canvas, int x, cv::Size size) {
  return canvas(cv::Rect(x, (canvas.rows - size.height) / 2, size.width, size.height)).clone();
}

}  // namespace digihead::test
