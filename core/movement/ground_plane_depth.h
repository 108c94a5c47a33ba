#pragma once

#include <optional>
#include <vector>

namespace digihead {

/// One tracked point for the ground-plane fit: where it was seen in frame
/// t−lag relative to the image centre, in normalised image coordinates
/// ((p − c)/f, y down), and its inverse depth ρ from the relative pose.
struct DepthSample {
  double x = 0, y = 0;
  double rho = 0;
};

/// Inverse depth at the image centre of the surface most tracks near it lie
/// on, read as a plane. Why: the centre of a forward camera looks at the road
/// 20–30 m ahead, whose own tracks are mostly lost (road texture magnified
/// by 1.2–1.5× over the lag fails the forward–backward check), so a mean of
/// the tracks around the centre is a mean of farther things above it and
/// halves ρ (docs/decisions.md, Movement detection). A plane's inverse depth is exactly affine in
/// normalised coordinates (ρ = nᵀx/d), so the tracks that survive, on the
/// road further ahead and beside it, fix it and it can be read at the centre.
///
/// Weighted least squares of ρ = a + b·x + c·y with Gaussian weights around
/// the centre, then Cauchy-reweighted (IRLS) so that off-plane tracks (trees,
/// walls) stop counting; samples above the current plane's horizon (where it
/// would put them at negative ρ: far hills, sky-line trees) get no weight.
struct GroundPlaneDepthOptions {
  /// Only samples at most this far above the centre (normalised; ≈ 6°):
  /// the ground is below the horizon, and a camera is rarely pitched down more.
  double maxAbove = 0.105;
  double sigma = 0.22;          ///< Gaussian weight around the centre (normalised)
  double residualScale = 0.03;  ///< Cauchy scale of the ρ residuals (baselines)
  int minSupport = 8;           ///< samples within residualScale of the plane
  int iterations = 8;
};

/// a (ρ at the centre), or nothing when there are too few samples, the fit
/// is singular, fewer than minSupport samples lie on it, or it is not ground
/// seen from above (ρ must grow downwards, c > 0, and be positive at the centre).
std::optional<double> groundPlaneInverseDepth(const std::vector<DepthSample>& samples,
                                              const GroundPlaneDepthOptions& options = {});

}  // namespace digihead
