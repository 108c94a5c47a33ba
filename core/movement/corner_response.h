#pragma once

#include <opencv2/core/mat.hpp>

namespace digihead {

/// Shi–Tomasi corner strength of an 8-bit greyscale image: the smaller
/// eigenvalue of the 3×3-summed gradient covariance, with 3×3 Sobel
/// gradients and reflected borders, in the units of
/// cv::cornerMinEigenVal(grey, eig, 3, 3) (gradients scaled by 1/(4·3·255)).
///
/// Why not OpenCV's: that one runs five full-image passes (two Sobels, the
/// products, a float box filter, the eigenvalues) and takes ~14 % of a klt
/// pair here; this is one pass over row buffers. The gradient products and
/// their 3×3 sums are exact integers, so the result is the same on every CPU
/// (OpenCV's float filters round differently with and without FMA) and
/// differs from OpenCV's only in the last bits.
///
/// @param grey CV_8UC1, at least 2×2
/// @param eig  out: CV_32FC1 of grey's size
/// @return the largest value of eig
float minEigenvalueResponse(const cv::Mat& grey, cv::Mat& eig);

}  // namespace digihead
