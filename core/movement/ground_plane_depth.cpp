#include "movement/ground_plane_depth.h"

#include <cmath>

#include <opencv2/core.hpp>

namespace digihead {

std::optional<double> groundPlaneInverseDepth(const std::vector<DepthSample>& samples,
                                              const GroundPlaneDepthOptions& o) {
  struct Weighted {
    DepthSample s;
    double prior;
  };
  std::vector<Weighted> pts;
  const double s2 = 2 * o.sigma * o.sigma;
  for (const DepthSample& s : samples)
    if (s.y >= -o.maxAbove) pts.push_back({s, std::exp(-(s.x * s.x + s.y * s.y) / s2)});
  if (static_cast<int>(pts.size()) < o.minSupport) return std::nullopt;
  auto residual = [](const cv::Vec3d& p, const DepthSample& s) { return s.rho - (p[0] + p[1] * s.x + p[2] * s.y); };
  cv::Vec3d plane;
  for (int it = 0; it < o.iterations; ++it) {
    cv::Matx33d A = cv::Matx33d::zeros();
    cv::Vec3d b(0, 0, 0);
    for (const Weighted& w : pts) {
      double weight = w.prior;
      if (it > 0) {
        // Above the plane's own horizon nothing can lie on it.
        if (plane[0] + plane[1] * w.s.x + plane[2] * w.s.y <= 0) continue;
        const double u = residual(plane, w.s) / o.residualScale;
        weight /= 1 + u * u;
      }
      const cv::Vec3d v(1, w.s.x, w.s.y);
      A += weight * (v * v.t());
      b += weight * w.s.rho * v;
    }
    if (!cv::solve(A, b, plane, cv::DECOMP_CHOLESKY)) return std::nullopt;
  }
  int support = 0;
  for (const Weighted& w : pts)
    if (std::abs(residual(plane, w.s)) < o.residualScale) ++support;
  if (support < o.minSupport || plane[0] <= 0 || plane[2] <= 0) return std::nullopt;
  return plane[0];
}

}  // namespace digihead
