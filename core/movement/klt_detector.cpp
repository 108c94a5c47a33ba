#include "movement/klt_detector.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>

#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "movement/corner_response.h"
#include "movement/ground_plane_depth.h"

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
};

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

}  // namespace

std::unique_ptr<const PreparedFrame> KltDetector::prepare(const cv::Mat& frame, unsigned roles) const {
  checkFrame(frame);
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

MovementDetection KltDetector::detect(const cv::Mat& earlierIn, const cv::Mat& laterIn) const {
  checkPair(earlierIn, laterIn);
  return detectPrepared(*prepare(earlierIn, kAsEarlier), *prepare(laterIn, kAsLater));
}

MovementDetection KltDetector::detectPrepared(const PreparedFrame& earlier, const PreparedFrame& later) const {
  const KltPreparedFrame& pa = kltPrepared(earlier);
  const KltPreparedFrame& pb = kltPrepared(later);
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
  const std::vector<cv::Point2f>& corners = pa.corners;
  if (static_cast<int>(corners.size()) < kMinTracks) {
    e.flags |= kTooFewPoints | kNoEstimate;
    e.points = static_cast<int>(corners.size());
    return out;
  }

  const cv::Point2f guess =
      coarseShift(pa.coarse, pb.coarse, m_options.maxShiftFraction, m_options.maxShiftYFraction) * pa.coarseFactor;

  const cv::Size win(kLkWindow, kLkWindow);
  std::vector<cv::Point2f> forward(corners.size());
  for (std::size_t i = 0; i < corners.size(); ++i) forward[i] = corners[i] + guess;
  std::vector<unsigned char> okF;
  std::vector<float> err;
  const cv::TermCriteria term(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 20, 0.03);
  cv::calcOpticalFlowPyrLK(pa.pyramid, pb.pyramid, corners, forward, okF, err, win, kLkLevels, term,
                           cv::OPTFLOW_USE_INITIAL_FLOW);
  // Back only from the points that were tracked forward: LK treats each point
  // on its own, so this is exactly the full backward pass for those.
  std::vector<std::size_t> tracked;
  std::vector<cv::Point2f> fromB, toB;
  for (std::size_t i = 0; i < corners.size(); ++i)
    if (okF[i]) {
      tracked.push_back(i);
      fromB.push_back(forward[i]);
      toB.push_back(corners[i]);
    }
  std::vector<unsigned char> okB;
  if (!tracked.empty())
    cv::calcOpticalFlowPyrLK(pb.pyramid, pa.pyramid, fromB, toB, okB, err, win, kLkLevels, term,
                             cv::OPTFLOW_USE_INITIAL_FLOW);

  // With a known focal length each track's shift becomes the yaw angle that
  // explains it; without one the tracks are taken as a plain translation.
  const double f = m_options.focalPx > 0 ? m_options.focalPx / scale : 0.0;
  const cv::Size work = pa.workSize;
  const double cx = (work.width - 1) / 2.0;
  std::vector<Track> tracks;
  for (std::size_t k = 0; k < tracked.size(); ++k) {
    const std::size_t i = tracked[k];
    if (!okB[k]) continue;
    const cv::Point2f fb = toB[k] - corners[i];
    if (fb.x * fb.x + fb.y * fb.y > kForwardBackwardPx * kForwardBackwardPx) continue;
    Track t;
    t.from = corners[i];
    t.to = forward[i];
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
  if (e.points < kMinTracks) {
    e.flags |= kTooFewPoints | kNoEstimate;
    return out;
  }

  auto agrees = [](const Track& t, double s, double dy) {
    return std::abs(t.centreShift - s) <= kInlierPx && std::abs(t.dy - dy) <= kInlierYPx;
  };
  double bestScore = -1, s = 0, dy = 0;
  for (const Track& h : tracks) {
    double score = 0;
    for (const Track& t : tracks)
      if (agrees(t, h.centreShift, h.dy)) score += t.weight;
    if (score > bestScore) {
      bestScore = score;
      s = h.centreShift;
      dy = h.dy;
    }
  }
  // Refine on the agreeing tracks (twice, so the set settles around the mean).
  std::vector<bool> in(tracks.size());
  double inWeight = 0, totalWeight = 0;
  int inCount = 0;
  for (int iter = 0; iter < 3; ++iter) {
    double ws = 0, wy = 0, w = 0;
    inCount = 0;
    for (std::size_t i = 0; i < tracks.size(); ++i) {
      in[i] = agrees(tracks[i], s, dy);
      if (!in[i]) continue;
      ws += tracks[i].weight * tracks[i].centreShift;
      wy += tracks[i].weight * tracks[i].dy;
      w += tracks[i].weight;
      ++inCount;
    }
    if (w <= 0) break;
    s = ws / w;
    dy = wy / w;
    inWeight = w;
  }
  for (const Track& t : tracks) totalWeight += t.weight;
  e.inliers = inCount;
  // Few agreeing tracks still beat no answer (the thesis's tracker always
  // answers); the flag and the confidence say how weak it is.
  if (inCount < kMinInliers) e.flags |= kTooFewPoints;
  if (f > 0) {
    if (const auto pose = poseCentreShift(tracks, f, {cx, (work.height - 1) / 2.0}, s)) {
      s = pose->shift.x;
      dy = pose->shift.y;
      e.rotationShiftX = pose->rotationX * scale;
    } else {
      e.flags |= kNoPose;
    }
  }
  e.shiftX = s * scale;
  e.shiftY = dy * scale;
  e.confidence = inWeight / totalWeight * std::min(1.0, inCount / 15.0);
  auto full = [scale](cv::Point2f p) { return cv::Point2d((p.x + 0.5) * scale - 0.5, (p.y + 0.5) * scale - 0.5); };
  out.vectors.reserve(tracks.size());
  for (std::size_t i = 0; i < tracks.size(); ++i) out.vectors.push_back({full(tracks[i].from), full(tracks[i].to), in[i]});
  return out;
}

}  // namespace digihead
