#include "movement/klt_detector.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "movement/corner_response.h"
#include "movement/ground_plane_depth.h"
#include "movement/movement_classifier.h"

namespace digihead {

namespace {

constexpr unsigned char kGlareLevel = 250;  // compared as bytes, so the count vectorises
constexpr double kGlareFraction = 0.25;
constexpr double kRelativeCornerQuality = 0.01;
constexpr int kCornerSuppression = 2;  // radius of the corner non-maximum suppression

cv::Mat toGrey(const cv::Mat& m) {
  if (m.channels() == 1) return m;
  cv::Mat g;
  cv::cvtColor(m, g, m.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
  return g;
}

// Vote weight of a track starting at row y of an h-row frame: full above a
// little below the middle (horizon and beyond), falling to 0.2 at the bottom
// edge, where the near road and roadside grass are.
double rowWeight(double y, int h) {
  const double knee = 0.55 * h;
  if (y <= knee) return 1.0;
  return 1.0 - 0.8 * (y - knee) / (h - knee);
}

// And towards the centre column: driving forward, horizontal parallax grows
// with the distance from the focus of expansion (near the centre), so tracks
// near the centre column move most like the centre's content.
double columnWeight(double x, int w) {
  const double u = (x - (w - 1) / 2.0) / (0.25 * w);
  return 1.0 / (1.0 + u * u);
}

struct Track {
  cv::Point2f from, to;
  double centreShift = 0;  // shift this track predicts for the image centre (work px)
  double dy = 0;
  double weight = 1;
};

// Corners of `grey`, strongest first within each grid cell: local maxima
// (over a (2·kCornerSuppression+1)² square) of the Shi–Tomasi response.
std::vector<cv::Point2f> findCorners(const cv::Mat& grey, bool& uniform) {
  cv::Mat eig;
  const float maxVal = minEigenvalueResponse(grey, eig);
  uniform = maxVal < KltDetector::kMinCornerStrength;
  std::vector<cv::Point2f> corners;
  if (uniform) return corners;
  const float thr = static_cast<float>(std::max<double>(KltDetector::kMinCornerStrength, kRelativeCornerQuality * maxVal));
  const int border = KltDetector::kLkWindow / 2 + 1;
  const int cols = KltDetector::kGridColumns, rows = KltDetector::kGridRows;
  std::vector<std::vector<std::pair<float, cv::Point>>> cells(static_cast<std::size_t>(cols * rows));
  cv::Mat dil;
  const int k = 2 * kCornerSuppression + 1;
  cv::dilate(eig, dil, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(k, k)));
  for (int y = border; y < grey.rows - border; ++y) {
    const float* e = eig.ptr<float>(y);
    const float* d = dil.ptr<float>(y);
    const int cy = y * rows / grey.rows;
    // One test, true only at the few local maxima: it predicts well.
    for (int x = border; x < grey.cols - border; ++x)
      if (e[x] >= std::max(thr, d[x]))
        cells[static_cast<std::size_t>(cy * cols + x * cols / grey.cols)].push_back({e[x], {x, y}});
  }
  for (std::size_t ci = 0; ci < cells.size(); ++ci) {
    auto& c = cells[ci];
    // The movement is that of the centre's content, and step 6 reads the
    // centre's parallax from the tracks around it: the 2×2 cells at the
    // centre take more corners.
    const int gx = static_cast<int>(ci) % cols, gy = static_cast<int>(ci) / cols;
    const bool central = (gx == cols / 2 - 1 || gx == cols / 2) && (gy == rows / 2 - 1 || gy == rows / 2);
    const auto n = std::min<std::size_t>(
        c.size(), static_cast<std::size_t>(central ? KltDetector::kCentreCornersPerCell : KltDetector::kCornersPerCell));
    std::partial_sort(c.begin(), c.begin() + static_cast<std::ptrdiff_t>(n), c.end(), [](const auto& a, const auto& b) {
      if (a.first != b.first) return a.first > b.first;
      return a.second.y != b.second.y ? a.second.y < b.second.y : a.second.x < b.second.x;
    });
    for (std::size_t i = 0; i < n; ++i) corners.emplace_back(static_cast<float>(c[i].second.x), static_cast<float>(c[i].second.y));
  }
  return corners;
}

// More than kGlareFraction of the pixels at kGlareLevel or above.
bool isGlare(const cv::Mat& grey) {
  std::size_t bright = 0;
  for (int y = 0; y < grey.rows; ++y) {
    const unsigned char* row = grey.ptr<unsigned char>(y);
    unsigned inRow = 0;
    for (int x = 0; x < grey.cols; ++x) inRow += row[x] >= kGlareLevel ? 1u : 0u;
    bright += inRow;
  }
  return static_cast<double>(bright) > kGlareFraction * static_cast<double>(grey.total());
}

// Global shift of the central part of `a` in `b` (both small), in their pixels.
cv::Point2f coarseShift(const cv::Mat& a, const cv::Mat& b, double fx, double fy) {
  const int mx = std::max(1, static_cast<int>(std::lround(fx * a.cols)));
  const int my = std::max(1, static_cast<int>(std::lround(fy * a.rows)));
  const int bottom = static_cast<int>(0.75 * a.rows);
  if (a.cols - 2 * mx < 4 || bottom - my < 4) return {0, 0};
  cv::Mat templ = a(cv::Rect(mx, my, a.cols - 2 * mx, bottom - my));
  cv::Mat search = b(cv::Rect(0, 0, b.cols, std::min(b.rows, bottom + my)));
  cv::Mat score;
  cv::matchTemplate(search, templ, score, cv::TM_CCOEFF_NORMED);
  cv::Point best;
  cv::minMaxLoc(score, nullptr, nullptr, nullptr, &best);
  return {static_cast<float>(best.x - mx), static_cast<float>(best.y - my)};
}

}  // namespace

// What prepare() keeps of one frame (work pixels unless said otherwise).
struct KltPreparedFrame final : PreparedFrame {
  cv::Size inputSize;
  int inputType = 0;
  unsigned roles = 0;
  bool glare = false;                 // kAsLater only
  double scale = 1;                   // full-resolution pixels per work pixel
  cv::Size workSize;
  bool uniform = false;               // kAsEarlier only
  std::vector<cv::Point2f> corners;   // kAsEarlier only
  cv::Mat coarse;                     // the level about kCoarseWidth wide …
  double coarseFactor = 1;            // … and work pixels per pixel of it
  std::vector<cv::Mat> pyramid;       // buildOpticalFlowPyramid (with derivatives)
  // How the view moved from the previous frame to this one (prepareAfter()):
  // a similarity taking positions in the previous frame to this one.
  std::optional<cv::Matx23d> step;
};

namespace {

const KltPreparedFrame& kltPrepared(const PreparedFrame& p) {
  const auto* k = dynamic_cast<const KltPreparedFrame*>(&p);
  if (!k) throw std::invalid_argument("movement detector: frame prepared by another detector");
  return *k;
}

// The cross-product matrix of v: skew(v)·x = v × x.
cv::Matx33d skew(const cv::Vec3d& v) { return {0, -v[2], v[1], v[2], 0, -v[0], -v[1], v[0], 0}; }

// Rotation matrix of the rotation vector w (Rodrigues' formula; cv::Rodrigues
// goes through cv::Mat and allocates, and this runs ~70 times a pair).
cv::Matx33d rotationOf(const cv::Vec3d& w) {
  const double th = cv::norm(w);
  if (th < 1e-12) return cv::Matx33d::eye();
  const cv::Matx33d K = skew(w / th);
  return cv::Matx33d::eye() + std::sin(th) * K + (1 - std::cos(th)) * (K * K);
}

// Signed Sampson distance of the pair (x1, x2) (normalised coordinates) from
// the epipolar geometry E: first-order distance to the nearest consistent pair.
double sampsonDistance(const cv::Matx33d& E, const cv::Vec3d& x1, const cv::Vec3d& x2) {
  const cv::Vec3d ex1 = E * x1, etx2 = E.t() * x2;
  const double den = ex1[0] * ex1[0] + ex1[1] * ex1[1] + etx2[0] * etx2[0] + etx2[1] * etx2[1];
  return x2.dot(ex1) / std::sqrt(std::max(den, 1e-30));
}

// Inverse depth ρ (in baselines) of the point seen along x1 that lands on x2:
// (R·x1 + ρ·t) projects to x2, two equations linear in ρ, least squares.
// 0 when the pair is on the epipole (no depth information).
double inverseDepth(const cv::Matx33d& R, const cv::Vec3d& t, const cv::Vec3d& x1, const cv::Vec3d& x2) {
  const cv::Vec3d q = R * x1;
  const double c1 = x2[0] * t[2] - t[0], c2 = x2[1] * t[2] - t[1];
  const double b1 = q[0] - x2[0] * q[2], b2 = q[1] - x2[1] * q[2];
  const double den = c1 * c1 + c2 * c2;
  return den < 1e-12 ? 0.0 : (c1 * b1 + c2 * b2) / den;
}

// The relative pose (camera t from camera t−lag: X2 = R·X1 + t, |t| = 1) by
// Gauss–Newton on the Sampson distances with Cauchy weights of scale `sigma`
// (IRLS), started at step 4's yaw and straight ahead. Five parameters: the
// rotation vector and the translation direction (a, b, −1) normalised, so the
// camera is taken to move forward. A local fit from a good start instead of
// five-point RANSAC: a tenth of the cost (OpenCV's solver took 1–1.5 ms a
// pair) and no random sampling; step 4 has already found the dominant motion.
void fitPoseLocally(const std::vector<cv::Vec3d>& x1, const std::vector<cv::Vec3d>& x2, double yaw, double sigma,
                    cv::Matx33d& rotation, cv::Vec3d& translation) {
  using Params = cv::Vec<double, 5>;
  auto pose = [](const Params& q, cv::Matx33d& R, cv::Vec3d& t) {
    R = rotationOf({q[0], q[1], q[2]});
    t = cv::normalize(cv::Vec3d(q[3], q[4], -1));
  };
  auto residuals = [&](const Params& q, std::vector<double>& r) {
    cv::Matx33d R;
    cv::Vec3d t;
    pose(q, R, t);
    const cv::Matx33d E = skew(t) * R;
    r.resize(x1.size());
    for (std::size_t i = 0; i < x1.size(); ++i) r[i] = sampsonDistance(E, x1[i], x2[i]);
  };
  Params p(0, yaw, 0, 0, 0);
  std::vector<double> r, rh;
  std::vector<Params> J(x1.size());
  for (int iter = 0; iter < 12; ++iter) {
    residuals(p, r);
    for (int k = 0; k < 5; ++k) {  // forward differences: the residuals are smooth
      Params q = p;
      constexpr double h = 1e-6;
      q[k] += h;
      residuals(q, rh);
      for (std::size_t i = 0; i < x1.size(); ++i) J[i][k] = (rh[i] - r[i]) / h;
    }
    cv::Matx<double, 5, 5> A = cv::Matx<double, 5, 5>::zeros();
    Params g(0, 0, 0, 0, 0);
    for (std::size_t i = 0; i < x1.size(); ++i) {
      const double u = r[i] / sigma, w = 1 / (1 + u * u);
      A += w * (J[i] * J[i].t());
      g += w * r[i] * J[i];
    }
    for (int k = 0; k < 5; ++k) A(k, k) *= 1 + 1e-6;  // a touch of damping: t is weakly fixed without parallax
    Params d;
    if (!cv::solve(A, -g, d, cv::DECOMP_CHOLESKY)) break;
    p += d;
    if (cv::norm(d) < 1e-10) break;
  }
  pose(p, rotation, translation);
}

// What steps 5 and 6 give: the centre's shift (work px, x and y) and the
// horizontal part of it the rotation alone explains.
struct PoseShift {
  cv::Point2d shift;
  double rotationX = 0;
};

// Steps 5 and 6 of the class comment: the centre's shift from the relative
// pose of the two frames and the tracks' depths near the centre, or nothing
// when the pose is not trustworthy. `consensus` is step 4's horizontal
// estimate; f the focal length and c the centre, work px.
std::optional<PoseShift> poseCentreShift(const std::vector<Track>& tracks, double f, cv::Point2d c, double consensus) {
  if (static_cast<int>(tracks.size()) < KltDetector::kMinPoseInliers) return std::nullopt;
  // Normalised coordinates (pinhole: (p − c)/f, 1).
  std::vector<cv::Vec3d> x1(tracks.size()), x2(tracks.size());
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    x1[i] = {(tracks[i].from.x - c.x) / f, (tracks[i].from.y - c.y) / f, 1.0};
    x2[i] = {(tracks[i].to.x - c.x) / f, (tracks[i].to.y - c.y) / f, 1.0};
  }
  const double inlierDistance = KltDetector::kPoseInlierPx / f;
  cv::Matx33d R;
  cv::Vec3d t;
  fitPoseLocally(x1, x2, std::atan(consensus / f), inlierDistance, R, t);
  // Inliers: within kPoseInlierPx of their epipolar line, with their inverse
  // depths. Those in front of the camera and nearer than kMaxDepthBaselines
  // carry the translation (farther ones fit any t); too few of them and the
  // pose is not trusted.
  const cv::Matx33d E = skew(t) * R;
  std::vector<std::pair<std::size_t, double>> inliers;  // (track, ρ)
  int near = 0;
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    if (std::abs(sampsonDistance(E, x1[i], x2[i])) > inlierDistance) continue;
    const double rho = inverseDepth(R, t, x1[i], x2[i]);
    inliers.emplace_back(i, rho);
    if (rho > 1.0 / KltDetector::kMaxDepthBaselines) ++near;
  }
  if (near < KltDetector::kMinPoseInliers) return std::nullopt;
  // Driving forward, scene points come nearer: t (camera 2 from camera 1) points backwards.
  if (-t[2] < KltDetector::kMinForwardTranslation) return std::nullopt;
  const cv::Vec3d axis(R(0, 2), R(1, 2), R(2, 2));  // R·(0,0,1): where the centre's direction went
  if (axis[2] <= 0) return std::nullopt;
  const cv::Point2d rotationOnly(f * axis[0] / axis[2], f * axis[1] / axis[2]);
  if (std::abs(rotationOnly.x - consensus) > KltDetector::kPoseGatePx) return std::nullopt;

  double weight = 0, weightedRho = 0;
  const double s2 = 2 * KltDetector::kCentreSigmaPx * KltDetector::kCentreSigmaPx;
  for (const auto& [i, rho] : inliers) {
    const double dx = tracks[i].from.x - c.x, dy = tracks[i].from.y - c.y;
    const double w = std::exp(-(dx * dx + dy * dy) / s2);
    weight += w;
    weightedRho += w * std::max(0.0, rho);
  }
  double rho = weight >= KltDetector::kMinCentreWeight ? weightedRho / weight : 0.0;
  // Where the centre looks at the road, the road's own plane says more than
  // the mean of the (mostly farther) tracks around it.
  std::vector<DepthSample> samples;
  samples.reserve(inliers.size());
  for (const auto& [i, r] : inliers) samples.push_back({x1[i][0], x1[i][1], r});
  if (const auto ground = groundPlaneInverseDepth(samples)) rho = *ground;
  const cv::Vec3d p = axis + rho * t;
  // A parallax beyond kMaxParallaxPx comes from a poorly fixed t, not from the scene.
  if (p[2] <= 1e-6 || std::abs(f * p[0] / p[2] - rotationOnly.x) > KltDetector::kMaxParallaxPx)
    return PoseShift{rotationOnly, rotationOnly.x};
  return PoseShift{{f * p[0] / p[2], f * p[1] / p[2]}, rotationOnly.x};
}


// One track that survived the forward–backward check: `from` in the earlier frame, `to` in the later.
struct TrackedPair {
  cv::Point2f from, to;
};

// Pyramidal LK from `from` (started at `seeds`) into the later frame, then
// back; a point whose return misses its start by more than
// kForwardBackwardPx is dropped.
std::vector<TrackedPair> trackBothWays(const std::vector<cv::Mat>& earlier, const std::vector<cv::Mat>& later,
                                       const std::vector<cv::Point2f>& from, std::vector<cv::Point2f> seeds) {
  const cv::Size win(KltDetector::kLkWindow, KltDetector::kLkWindow);
  std::vector<unsigned char> okF;
  std::vector<float> err;
  const cv::TermCriteria term(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 20, 0.03);
  cv::calcOpticalFlowPyrLK(earlier, later, from, seeds, okF, err, win, KltDetector::kLkLevels, term,
                           cv::OPTFLOW_USE_INITIAL_FLOW);
  // Back only from the points that were tracked forward: LK treats each point
  // on its own, so this is exactly the full backward pass for those.
  std::vector<std::size_t> tracked;
  std::vector<cv::Point2f> fromB, toB;
  for (std::size_t i = 0; i < from.size(); ++i)
    if (okF[i]) {
      tracked.push_back(i);
      fromB.push_back(seeds[i]);
      toB.push_back(from[i]);
    }
  std::vector<TrackedPair> pairs;
  if (tracked.empty()) return pairs;
  std::vector<unsigned char> okB;
  cv::calcOpticalFlowPyrLK(later, earlier, fromB, toB, okB, err, win, KltDetector::kLkLevels, term,
                           cv::OPTFLOW_USE_INITIAL_FLOW);
  for (std::size_t k = 0; k < tracked.size(); ++k) {
    const std::size_t i = tracked[k];
    if (!okB[k]) continue;
    const cv::Point2f fb = toB[k] - from[i];
    if (fb.x * fb.x + fb.y * fb.y > KltDetector::kForwardBackwardPx * KltDetector::kForwardBackwardPx) continue;
    pairs.push_back({from[i], seeds[i]});
  }
  return pairs;
}

// Step 4: the weighted one-point consensus of the tracks.
struct Consensus {
  double shift = 0, dy = 0;          // work px
  double agreeingWeight = 0, totalWeight = 0;
  int inliers = 0;
  std::vector<bool> agrees;          // per track
};

Consensus trackConsensus(const std::vector<Track>& tracks) {
  auto agrees = [](const Track& t, double s, double dy) {
    return std::abs(t.centreShift - s) <= KltDetector::kInlierPx && std::abs(t.dy - dy) <= KltDetector::kInlierYPx;
  };
  Consensus c;
  double bestScore = -1;
  for (const Track& h : tracks) {
    double score = 0;
    for (const Track& t : tracks)
      if (agrees(t, h.centreShift, h.dy)) score += t.weight;
    if (score > bestScore) {
      bestScore = score;
      c.shift = h.centreShift;
      c.dy = h.dy;
    }
  }
  // Refine on the agreeing tracks (twice, so the set settles around the mean).
  c.agrees.assign(tracks.size(), false);
  for (int iter = 0; iter < 3; ++iter) {
    double ws = 0, wy = 0, w = 0;
    c.inliers = 0;
    for (std::size_t i = 0; i < tracks.size(); ++i) {
      c.agrees[i] = agrees(tracks[i], c.shift, c.dy);
      if (!c.agrees[i]) continue;
      ws += tracks[i].weight * tracks[i].centreShift;
      wy += tracks[i].weight * tracks[i].dy;
      w += tracks[i].weight;
      ++c.inliers;
    }
    if (w <= 0) break;
    c.shift = ws / w;
    c.dy = wy / w;
    c.agreeingWeight = w;
  }
  for (const Track& t : tracks) c.totalWeight += t.weight;
  return c;
}

// How the view moved from `before` to `next` (consecutive frames): the
// corners of `before` tracked into `next` from the coarse guess, and a
// similarity (rotation, scale, translation) fitted to them by RANSAC. None
// where too few tracks hold.
std::optional<cv::Matx23d> oneFrameStep(const KltPreparedFrame& before, const KltPreparedFrame& next,
                                        const MovementDetectorOptions& options) {
  if (before.uniform || static_cast<int>(before.corners.size()) < KltDetector::kMinTracks) return std::nullopt;
  const cv::Point2f guess =
      coarseShift(before.coarse, next.coarse, options.maxShiftFraction, options.maxShiftYFraction) * before.coarseFactor;
  // A similarity needs far fewer tracks than the pair's pose: every k-th
  // corner (they are listed cell by cell, so the subset still spans the frame).
  const std::size_t stride = std::max<std::size_t>(1, before.corners.size() / KltDetector::kStepCorners);
  std::vector<cv::Point2f> from, seeds;
  for (std::size_t i = 0; i < before.corners.size(); i += stride) {
    from.push_back(before.corners[i]);
    seeds.push_back(before.corners[i] + guess);
  }
  const std::vector<TrackedPair> pairs = trackBothWays(before.pyramid, next.pyramid, from, seeds);
  if (static_cast<int>(pairs.size()) < KltDetector::kMinTracks) return std::nullopt;
  std::vector<cv::Point2f> to;
  from.clear();
  for (const TrackedPair& p : pairs) {
    from.push_back(p.from);
    to.push_back(p.to);
  }
  std::vector<unsigned char> inliers;
  // OpenCV's RANSAC seeds its generator the same way on every call: reproducible.
  const cv::Mat m = cv::estimateAffinePartial2D(from, to, inliers, cv::RANSAC, KltDetector::kStepInlierPx, 2000, 0.99, 10);
  if (m.empty() || cv::countNonZero(inliers) < KltDetector::kMinTracks) return std::nullopt;
  return cv::Matx23d(m);
}

// The one-frame steps from frame t−lag to frame t composed.
struct StepChain {
  cv::Matx23d map;          // positions in t−lag to positions in t (work px): seeds for LK
  cv::Point2d centreShift;  // where the chain moves the centre (work px)
};

// None when a frame between is missing or a step did not hold. With a focal
// length the centre's shift is composed as yaw angles (each step's centre
// shift is the tangent of its yaw): a sum of shifts would miss the tangent's
// growth, 8 px of 244 at KITTI's lag 7.
std::optional<StepChain> composeSteps(std::span<const PreparedFrame* const> chain, double focalPx) {
  cv::Matx33d m = cv::Matx33d::eye();
  double yaw = 0, dy = 0;
  const KltPreparedFrame& first = kltPrepared(*chain.front());
  const cv::Point2d c((first.workSize.width - 1) / 2.0, (first.workSize.height - 1) / 2.0);
  const double f = focalPx > 0 ? focalPx / first.scale : 0.0;
  for (std::size_t i = 1; i < chain.size(); ++i) {
    if (!chain[i]) return std::nullopt;
    const auto& step = kltPrepared(*chain[i]).step;
    if (!step) return std::nullopt;
    const cv::Matx23d& a = *step;
    m = cv::Matx33d(a(0, 0), a(0, 1), a(0, 2), a(1, 0), a(1, 1), a(1, 2), 0, 0, 1) * m;
    const double sx = a(0, 0) * c.x + a(0, 1) * c.y + a(0, 2) - c.x;
    dy += a(1, 0) * c.x + a(1, 1) * c.y + a(1, 2) - c.y;
    yaw += f > 0 ? std::atan(sx / f) : sx;
  }
  StepChain out;
  out.map = cv::Matx23d(m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1), m(1, 2));
  out.centreShift = {f > 0 ? f * std::tan(yaw) : yaw, dy};
  return out;
}

// The chance that the estimate's class is right (MovementClassifier's bands)
// if its error is normal with a spread that grows with what it had to rely on:
// a floor of kBaseErrorPx, half its disagreement with the composed one-frame
// steps (two independent routes to one answer) and half the parallax it added
// to the rotation (the least certain part). Full-resolution px; the floor
// scales with the width like the bands, so it means the same angle.
double classConfidence(double shiftX, double disagreementPx, double parallaxPx, int fullWidth) {
  const double floor = KltDetector::kBaseErrorPx * fullWidth / 640.0;
  const double sigma = std::sqrt(floor * floor + 0.25 * disagreementPx * disagreementPx + 0.25 * parallaxPx * parallaxPx);
  return MovementClassifier{}.classProbability(shiftX, sigma, fullWidth);
}

// A detection from the prepared pair and, where they hold, the one-frame
// steps between them.
MovementDetection detectKlt(const KltPreparedFrame& pa, const KltPreparedFrame& pb,
                            const std::optional<StepChain>& steps, const MovementDetectorOptions& options) {
  if (pa.inputSize != pb.inputSize || pa.inputType != pb.inputType)
    throw std::invalid_argument("movement detector: the two frames differ in size or type");
  if (!(pa.roles & kAsEarlier) || !(pb.roles & kAsLater))
    throw std::invalid_argument("movement detector: frame not prepared for its role in the pair");
  MovementDetection out;
  MovementEstimate& e = out.estimate;
  if (pb.glare) e.flags |= kGlare;

  const double scale = pa.scale;
  if (pa.uniform) {
    e.flags |= kUniformTexture | kNoEstimate;
    return out;
  }
  const cv::Size work = pa.workSize;
  const double cx = (work.width - 1) / 2.0;
  const cv::Point2d centre(cx, (work.height - 1) / 2.0);
  const double f = options.focalPx > 0 ? options.focalPx / scale : 0.0;
  // Where the pair holds too few tracks, the steps' composition answers (a
  // turn faster than LK's reach at this lag): low confidence, flagged.
  auto fromSteps = [&](MovementDetection& d) {
    if (!steps) {
      d.estimate.flags |= kNoEstimate;
      return;
    }
    d.estimate.flags |= kFromSteps;
    d.estimate.shiftX = steps->centreShift.x * scale;
    d.estimate.shiftY = steps->centreShift.y * scale;
    d.estimate.confidence = KltDetector::kStepsOnlyConfidence;
  };
  const std::vector<cv::Point2f>& corners = pa.corners;
  if (static_cast<int>(corners.size()) < KltDetector::kMinTracks) {
    e.flags |= kTooFewPoints;
    e.points = static_cast<int>(corners.size());
    fromSteps(out);
    return out;
  }

  // Seeds: through the composed one-frame steps where they hold (each step is
  // small, so none is beyond LK's reach), else the coarse correlation's guess.
  std::vector<cv::Point2f> seeds(corners.size());
  if (steps) {
    cv::transform(corners, seeds, steps->map);
  } else {
    const cv::Point2f guess =
        coarseShift(pa.coarse, pb.coarse, options.maxShiftFraction, options.maxShiftYFraction) * pa.coarseFactor;
    for (std::size_t i = 0; i < corners.size(); ++i) seeds[i] = corners[i] + guess;
  }
  const std::vector<TrackedPair> pairs = trackBothWays(pa.pyramid, pb.pyramid, corners, seeds);

  // With a known focal length each track's shift becomes the yaw angle that
  // explains it; without one the tracks are taken as a plain translation.
  std::vector<Track> tracks;
  tracks.reserve(pairs.size());
  for (const TrackedPair& pr : pairs) {
    Track t;
    t.from = pr.from;
    t.to = pr.to;
    if (f > 0) {
      const double yaw = std::atan((t.to.x - cx) / f) - std::atan((t.from.x - cx) / f);
      t.centreShift = f * std::tan(yaw);
    } else {
      t.centreShift = t.to.x - t.from.x;
    }
    t.dy = t.to.y - t.from.y;
    t.weight = rowWeight(t.from.y, work.height) * columnWeight(t.from.x, work.width);
    tracks.push_back(t);
  }
  e.points = static_cast<int>(tracks.size());
  if (e.points < KltDetector::kMinTracks) {
    e.flags |= kTooFewPoints;
    fromSteps(out);
    return out;
  }

  const Consensus con = trackConsensus(tracks);
  double s = con.shift, dy = con.dy;
  e.inliers = con.inliers;
  // Few agreeing tracks still beat no answer (the thesis's tracker always
  // answers); the flag and the confidence say how weak it is.
  if (con.inliers < KltDetector::kMinInliers) e.flags |= kTooFewPoints;
  // The cross-checks behind the confidence (work px): how far the answer is
  // from the other route to it, and how much parallax it had to assume.
  double disagreement = steps ? s - steps->centreShift.x : KltDetector::kNoCrossCheck;
  double parallax = 0;
  if (f > 0) {
    if (const auto pose = poseCentreShift(tracks, f, centre, s)) {
      s = pose->shift.x;
      dy = pose->shift.y;
      e.rotationShiftX = pose->rotationX * scale;
      parallax = pose->shift.x - pose->rotationX;
      if (steps) disagreement = s - steps->centreShift.x;
    } else {
      e.flags |= kNoPose;
      // The consensus misses the rotation's growth towards the edges and the
      // tracks' own parallax; the composed steps (yaw angles summed) are the
      // better fallback (mountain_down 2.08 → 1.83 px MAE, KITTI's long-lag
      // turn 11.1 → 9.8 px).
      if (steps) {
        s = steps->centreShift.x;
        dy = steps->centreShift.y;
      }
    }
  }
  e.shiftX = s * scale;
  e.shiftY = dy * scale;
  const int fullWidth = options.fullWidth > 0 ? options.fullWidth
                                              : static_cast<int>(std::lround(pa.inputSize.width * options.inputScale));
  e.confidence = classConfidence(e.shiftX, disagreement * scale, parallax * scale, fullWidth);
  auto full = [scale](cv::Point2f p) { return cv::Point2d((p.x + 0.5) * scale - 0.5, (p.y + 0.5) * scale - 0.5); };
  out.vectors.reserve(tracks.size());
  for (std::size_t i = 0; i < tracks.size(); ++i)
    out.vectors.push_back({full(tracks[i].from), full(tracks[i].to), con.agrees[i]});
  return out;
}

}  // namespace

std::unique_ptr<const PreparedFrame> KltDetector::prepare(const cv::Mat& frame, unsigned roles) const {
  checkFrame(frame);
  return prepareKlt(frame, roles);
}

std::unique_ptr<KltPreparedFrame> KltDetector::prepareKlt(const cv::Mat& frame, unsigned roles) const {
  auto p = std::make_unique<KltPreparedFrame>();
  p->inputSize = frame.size();
  p->inputType = frame.type();
  p->roles = roles;
  cv::Mat g = toGrey(frame);
  if (roles & kAsLater) p->glare = isGlare(g);
  double scale = m_options.inputScale;
  while (g.cols > kWorkWidth && g.rows > kWorkHeight) {
    cv::pyrDown(g, g);
    scale *= 2;
  }
  p->scale = scale;
  p->workSize = g.size();
  if (roles & kAsEarlier) p->corners = findCorners(g, p->uniform);
  const int levels = cv::buildOpticalFlowPyramid(g, p->pyramid, cv::Size(kLkWindow, kLkWindow), kLkLevels);
  // Coarse-to-fine: a global guess from a small pyramid level seeds LK. The
  // LK pyramid's levels are the same pyrDown() halvings, so they are reused
  // (its entries alternate image, derivatives).
  cv::Mat c = g;
  int level = 0;
  double coarse = 1;
  while (c.cols > kCoarseWidth) {
    if (level < levels) c = p->pyramid[static_cast<std::size_t>(2 * (level + 1))];
    else cv::pyrDown(c, c);
    ++level;
    coarse *= 2;
  }
  p->coarse = c;
  p->coarseFactor = coarse;
  return p;
}

std::unique_ptr<const PreparedFrame> KltDetector::prepareAfter(const cv::Mat& frame, const PreparedFrame* previous) const {
  checkFrame(frame);
  auto p = prepareKlt(frame, kAsBoth);
  if (!previous) return p;
  const KltPreparedFrame& before = kltPrepared(*previous);
  if (before.inputSize == p->inputSize && before.inputType == p->inputType && (before.roles & kAsEarlier))
    p->step = oneFrameStep(before, *p, m_options);
  return p;
}

MovementDetection KltDetector::detect(const cv::Mat& earlierIn, const cv::Mat& laterIn) const {
  checkPair(earlierIn, laterIn);
  return detectPrepared(*prepare(earlierIn, kAsEarlier), *prepare(laterIn, kAsLater));
}

MovementDetection KltDetector::detectPrepared(const PreparedFrame& earlier, const PreparedFrame& later) const {
  return detectKlt(kltPrepared(earlier), kltPrepared(later), std::nullopt, m_options);
}

MovementDetection KltDetector::detectPreparedChain(std::span<const PreparedFrame* const> chain) const {
  if (chain.size() < 2 || !chain.front() || !chain.back())
    throw std::invalid_argument("movement detector: a chain needs its two end frames");
  return detectKlt(kltPrepared(*chain.front()), kltPrepared(*chain.back()), composeSteps(chain, m_options.focalPx), m_options);
}

}  // namespace digihead
