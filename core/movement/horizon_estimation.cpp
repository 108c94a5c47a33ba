#include "movement/horizon_estimation.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "common/error.h"

namespace digihead {

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  const std::size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(m), v.end());
  const double hi = v[m];
  if (v.size() % 2 == 1) return hi;
  return 0.5 * (hi + *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(m)));
}

// LK forward, then back; a track whose return misses its start by more than a pixel is dropped.
FlowVectors trackPair(const cv::Mat& earlier, const cv::Mat& later, int maxCorners) {
  FlowVectors out;
  std::vector<cv::Point2f> from;
  cv::goodFeaturesToTrack(earlier, from, maxCorners, 0.01, 8);
  if (from.empty()) return out;
  std::vector<cv::Point2f> to, back;
  std::vector<unsigned char> okF, okB;
  std::vector<float> err;
  const cv::Size win(21, 21);
  cv::calcOpticalFlowPyrLK(earlier, later, from, to, okF, err, win, 4);
  cv::calcOpticalFlowPyrLK(later, earlier, to, back, okB, err, win, 4);
  for (std::size_t i = 0; i < from.size(); ++i) {
    const cv::Point2f fb = back[i] - from[i];
    if (okF[i] && okB[i] && fb.dot(fb) <= 1.0f) {
      out.from.push_back(from[i]);
      out.to.push_back(to[i]);
    }
  }
  return out;
}

}  // namespace

namespace {

struct FlowLine {
  cv::Point2d p, n;  // a point on it and the unit normal of its flow
  cv::Point2d d;     // the flow
};

// Distance of e from the line through p along the flow less the sideways flow r.
double residual(const FlowLine& l, cv::Point2d e, double r) {
  const cv::Point2d d = l.d - cv::Point2d(r, 0);
  const double len = std::hypot(d.x, d.y);
  if (len <= 0) return 0;
  return (d.x * (e.y - l.p.y) - d.y * (e.x - l.p.x)) / len;
}

}  // namespace

namespace {

// Where `lines` meet; with `sideways`, allowing a constant sideways flow; with
// `forward`, only when most agreeing lines' flow runs away from the point.
std::optional<FocusOfExpansion> meetingPoint(const std::vector<FlowLine>& lines, bool sideways_, bool forward,
                                             double inlierDistance, int minInliers) {
  using Line = FlowLine;
  if (static_cast<int>(lines.size()) < minInliers) return std::nullopt;
  // Each line: (d − (r, 0)) ∥ (p − e), i.e. d_y·e_x − d_x·e_y − r·p_y + q = d_y·p_x − d_x·p_y with
  // q = r·e_y, linear in (e_x, e_y, r, q); divided by |d| it is the distance of e from the line
  // when r = 0. The constant sideways flow r takes up a turn's first-order (yaw) flow, which
  // would otherwise drag the lines' meeting point. Plain least squares first, then Huber weights.
  cv::Point2d e;
  double sideways = 0;
  std::vector<double> w(lines.size(), 1.0);
  for (int iteration = 0; iteration < 20; ++iteration) {
    cv::Matx44d a = cv::Matx44d::zeros();
    cv::Vec4d b(0, 0, 0, 0);
    double nxx = 0, nxy = 0, nyy = 0, wsum = 0;
    for (std::size_t i = 0; i < lines.size(); ++i) {
      const cv::Point2d& n = lines[i].n;  // (−d_y, d_x) / |d|
      const double len = std::hypot(lines[i].d.x, lines[i].d.y);
      const cv::Vec4d row(-n.x, -n.y, sideways_ ? -lines[i].p.y / len : 0, sideways_ ? 1 / len : 0);
      const double rhs = -n.dot(lines[i].p);
      for (int r = 0; r < 4; ++r) {
        b[r] += w[i] * row[r] * rhs;
        for (int c = 0; c < 4; ++c) a(r, c) += w[i] * row[r] * row[c];
      }
      nxx += w[i] * n.x * n.x;
      nxy += w[i] * n.x * n.y;
      nyy += w[i] * n.y * n.y;
      wsum += w[i];
    }
    // Lines of nearly one direction cross anywhere along it: no point.
    const double tr = nxx + nyy, det = nxx * nyy - nxy * nxy;
    const double smallest = 0.5 * (tr - std::sqrt(std::max(0.0, tr * tr - 4 * det)));
    if (!(smallest > 0.02 * tr) || wsum <= 0) return std::nullopt;
    cv::Vec4d x;
    if (!cv::solve(a, b, x, cv::DECOMP_SVD)) return std::nullopt;
    const cv::Point2d next(x[0], x[1]);
    const bool settled = std::hypot(next.x - e.x, next.y - e.y) < 1e-3;
    e = next;
    sideways = x[2];
    for (std::size_t i = 0; i < lines.size(); ++i) {
      const double r = std::abs(residual(lines[i], e, sideways));
      w[i] = r <= inlierDistance ? 1.0 : inlierDistance / r;
    }
    if (settled && iteration > 0) break;
  }
  int inliers = 0, outward = 0;
  for (const Line& l : lines) {
    if (std::abs(residual(l, e, sideways)) > inlierDistance) continue;
    ++inliers;
    outward += (l.p - e).dot(l.d - cv::Point2d(sideways, 0)) > 0;
  }
  if (inliers < minInliers || (forward && 2 * outward < inliers)) return std::nullopt;
  return FocusOfExpansion{e, inliers};
}

std::vector<FlowLine> linesOf(const std::vector<cv::Point2f>& from, const std::vector<cv::Point2f>& to, double minLength) {
  std::vector<FlowLine> lines;
  for (std::size_t i = 0; i < from.size() && i < to.size(); ++i) {
    const cv::Point2d d(to[i].x - from[i].x, to[i].y - from[i].y);
    const double len = std::hypot(d.x, d.y);
    if (!(len >= minLength) || len <= 0) continue;
    lines.push_back({cv::Point2d(from[i]), {-d.y / len, d.x / len}, d});
  }
  return lines;
}

}  // namespace

std::optional<FocusOfExpansion> focusOfExpansion(const FlowVectors& flow, double minFlow, double inlierDistance, int minInliers) {
  return meetingPoint(linesOf(flow.from, flow.to, minFlow), true, true, inlierDistance, minInliers);
}

std::optional<FocusOfExpansion> vanishingPoint(const cv::Mat& gray, double inlierDistance, int minInliers) {
  cv::Mat edges;
  cv::Canny(gray, edges, 60, 180);
  std::vector<cv::Vec4i> segments;
  cv::HoughLinesP(edges, segments, 1, CV_PI / 180, 40, gray.cols / 16.0, 4);
  std::vector<cv::Point2f> from, to;
  for (const cv::Vec4i& v : segments) {
    // Lines along the road slant; level and upright ones (kerbs across, poles, facades) meet elsewhere.
    const double angle = std::abs(std::atan2(v[3] - v[1], v[2] - v[0])) * 180 / CV_PI;
    const double slant = std::min(angle, 180 - angle);
    if (slant < 12 || slant > 78) continue;
    from.emplace_back(static_cast<float>(v[0]), static_cast<float>(v[1]));
    to.emplace_back(static_cast<float>(v[2]), static_cast<float>(v[3]));
  }
  return meetingPoint(linesOf(from, to, 1), false, false, inlierDistance, minInliers);
}

namespace {

// Median row and column of a method's points, and the median absolute deviation of the rows.
struct PointSummary {
  bool found = false;
  double row = 0, column = 0, spread = 0;
  int used = 0;
};
PointSummary summarise(const std::vector<cv::Point2d>& points) {
  PointSummary out;
  if (points.size() < 3) return out;
  std::vector<double> rows, cols, dev;
  for (const cv::Point2d& p : points) {
    rows.push_back(p.y);
    cols.push_back(p.x);
  }
  out.found = true;
  out.row = median(rows);
  out.column = median(cols);
  for (double r : rows) dev.push_back(std::abs(r - out.row));
  out.spread = median(dev);
  out.used = static_cast<int>(points.size());
  return out;
}

}  // namespace

HorizonEstimate estimateHorizon(FrameSource& frames, int lag, const HorizonEstimateOptions& options, const JobControl& job) {
  HorizonEstimate out;
  if (lag < 1) lag = 1;
  const std::vector<int> present = frames.presentFrames();
  std::vector<int> starts;
  for (int f : present)
    if (frames.has(f + lag)) starts.push_back(f);
  if (starts.empty()) return out;
  const int n = std::min<int>(options.pairs, static_cast<int>(starts.size()));
  const cv::Size size = frames.frameSize();
  // Every camera is tracked and searched for edges at one width, so that the Hough and corner
  // thresholds (in pixels) mean the same on a 480- and a 960-pixel-wide drive.
  const double k = static_cast<double>(options.workWidth) / size.width;
  struct PairFocus {
    cv::Point2d focus;
    double yaw;  // |median horizontal flow| / median flow length
  };
  std::vector<PairFocus> foci;
  std::vector<cv::Point2d> vanishing;
  for (int i = 0; i < n; ++i) {
    if (job.stopRequested()) throw JobCancelled{};
    const int t = starts[static_cast<std::size_t>((static_cast<long long>(i) * static_cast<long long>(starts.size())) / n)];
    cv::Mat a = frames.read(t, FrameMode::Gray), b = frames.read(t + lag, FrameMode::Gray);
    if (k != 1) {
      const int interpolation = k < 1 ? cv::INTER_AREA : cv::INTER_LINEAR;
      cv::resize(a, a, cv::Size(), k, k, interpolation);
      cv::resize(b, b, cv::Size(), k, k, interpolation);
    }
    ++out.pairsTried;
    if (const auto v = vanishingPoint(a)) vanishing.push_back(v->point * (1 / k));
    const FlowVectors flow = trackPair(a, b, options.maxCorners);
    const auto focus = focusOfExpansion(flow);
    job.report(static_cast<std::size_t>(i + 1), static_cast<std::size_t>(n));
    if (!focus) continue;
    std::vector<double> dx, len;
    for (std::size_t j = 0; j < flow.from.size(); ++j) {
      const cv::Point2f d = flow.to[j] - flow.from[j];
      dx.push_back(d.x);
      len.push_back(std::hypot(d.x, d.y));
    }
    const double typical = median(len);
    foci.push_back({focus->point * (1 / k), typical > 0 ? std::abs(median(dx)) / typical : 1e9});
  }
  // A turn adds a sideways flow that drags the lines' meeting point; keep the straighter half.
  std::sort(foci.begin(), foci.end(), [](const PairFocus& x, const PairFocus& y) { return x.yaw < y.yaw; });
  foci.resize(foci.size() >= 3 ? (foci.size() + 1) / 2 : foci.size());
  std::vector<cv::Point2d> expansion;
  for (const PairFocus& p : foci) expansion.push_back(p.focus);
  const PointSummary tracks = summarise(expansion), segments = summarise(vanishing);
  out.tracksFound = tracks.found;
  out.tracksRow = tracks.row;
  out.tracksSpread = tracks.spread;
  out.segmentsFound = segments.found;
  out.segmentsRow = segments.row;
  out.segmentsSpread = segments.spread;
  // The two methods fail differently (tracks: frames far apart, standing; segments: few
  // slanted edges): the one whose points agree better wins.
  const bool useTracks = tracks.found && (!segments.found || tracks.spread <= segments.spread);
  const PointSummary& best = useTracks ? tracks : segments;
  if (!best.found) return out;
  out.found = true;
  out.method = useTracks ? "tracks" : "segments";
  out.horizonRow = best.row;
  out.centreColumn = best.column;
  out.rowSpread = best.spread;
  out.pairsUsed = best.used;
  return out;
}

CameraGeometry driveCameraGeometry(const Drive& drive, const HorizonEstimateOptions& options, const JobControl& job,
                                   HorizonEstimate* estimate) {
  const std::unique_ptr<FrameSource> frames = drive.openFrames();
  const cv::Size size = frames->frameSize();
  CameraGeometry g = CameraGeometry::frameCentre(size);
  if (drive.horizonRow()) {
    if (*drive.horizonRow() > size.height - 1)
      throw InputError(drive.jsonPath().string(), "key 'horizon_row'",
                       "row " + std::to_string(*drive.horizonRow()) + " is below the frames' last row (" +
                           std::to_string(size.height - 1) + ")");
    if (drive.centreColumn() && *drive.centreColumn() > size.width - 1)
      throw InputError(drive.jsonPath().string(), "key 'centre_column'",
                       "column " + std::to_string(*drive.centreColumn()) + " is right of the frames' last column (" +
                           std::to_string(size.width - 1) + ")");
    g.horizonRow = *drive.horizonRow();
    if (drive.centreColumn()) g.centreColumn = *drive.centreColumn();
    g.source = HorizonSource::DriveJson;
    return g;
  }
  if (drive.centreColumn())
    throw InputError(drive.jsonPath().string(), "key 'centre_column'", "is given without 'horizon_row'");
  const HorizonEstimate e = estimateHorizon(*frames, options.lag > 0 ? options.lag : drive.movementLag(), options, job);
  if (estimate) *estimate = e;
  if (e.found && e.horizonRow >= 0 && e.horizonRow <= size.height - 1) {
    // The estimated column is reported, not used: on real drives it wanders with every bend of
    // the road (±25 px on CamVid where the row moves ±5), and a mount's yaw is rarely large.
    g.horizonRow = e.horizonRow;
    g.source = HorizonSource::Estimated;
  }
  return g;
}

CameraGeometry driveCameraGeometryFor(const CameraGeometry& reference, const Drive& drive, const HorizonEstimateOptions& options,
                                      const JobControl& job) {
  if (reference.source != HorizonSource::DriveJson && !drive.horizonRow() && drive.frameSize() == reference.frame)
    return reference;
  return driveCameraGeometry(drive, options, job);
}

CameraGeometry referenceCameraGeometry(const Drive& training, const Drive& drive, const HorizonEstimateOptions& options,
                                       const JobControl& job) {
  const cv::Size size = training.frameSize();
  if (!training.horizonRow() && !drive.horizonRow() && size == drive.frameSize()) return CameraGeometry::frameCentre(size);
  return driveCameraGeometry(training, options, job);
}

}  // namespace digihead
