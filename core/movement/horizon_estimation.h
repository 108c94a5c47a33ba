#pragma once

#include <optional>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>

#include "common/progress.h"
#include "drive/camera_geometry.h"
#include "drive/drive.h"
#include "drive/frame_source.h"

namespace digihead {

/// One frame pair's flow vectors: `from` in the earlier frame, `to` in the
/// later one (pixels of the same frame).
struct FlowVectors {
  std::vector<cv::Point2f> from, to;
};

struct FocusOfExpansion {
  cv::Point2d point;  ///< pixels of the flow's frame
  int inliers = 0;    ///< vectors whose line passes within the inlier distance
};

/// The point the flow vectors' lines meet, by iteratively reweighted least
/// squares (Huber weights on the point-to-line distance, `inlierDistance`
/// pixels): each vector is the line through `from` along `to − from`.
/// Vectors shorter than `minFlow` pixels say nothing of their direction and
/// are left out. nullopt when fewer than `minInliers` lines agree, when their
/// directions are too alike to fix a point, or when most of the flow runs
/// towards the point instead of away from it (the camera was not moving forward).
std::optional<FocusOfExpansion> focusOfExpansion(const FlowVectors& flow, double minFlow = 1.0, double inlierDistance = 6.0,
                                                 int minInliers = 20);

/// The vanishing point of a frame's slanted line segments (Canny, then
/// probabilistic Hough segments of at least 1/16 of the width, 12°–78° from
/// level): where the road's edges and markings meet, pixels of `gray`.
/// nullopt when fewer than `minInliers` segments agree.
std::optional<FocusOfExpansion> vanishingPoint(const cv::Mat& gray, double inlierDistance = 6.0, int minInliers = 8);

struct HorizonEstimateOptions {
  int pairs = 40;        ///< frame pairs sampled evenly over the drive
  int lag = 0;           ///< frames between the two of a pair (0: the drive's movement lag)
  int maxCorners = 400;  ///< goodFeaturesToTrack corners per pair
  int workWidth = 640;   ///< frames are tracked and searched for segments at this width (scaled up or down)
};

struct HorizonEstimate {
  bool found = false;
  std::string method;       ///< "tracks" (focus of expansion) or "segments" (vanishing point)
  double horizonRow = 0;    ///< median row of the method's points, pixels of the drive's frames
  double centreColumn = 0;  ///< median column
  double rowSpread = 0;     ///< median absolute deviation of the points' rows (pixels)
  int pairsTried = 0, pairsUsed = 0;
  /// Each method's median row and spread (for the report; *Found false: fewer than 3 points).
  bool tracksFound = false, segmentsFound = false;
  double tracksRow = 0, tracksSpread = 0, segmentsRow = 0, segmentsSpread = 0;
};

/// The horizon of a drive's camera, by two methods at `options.pairs` frame
/// pairs (t, t + lag) spread over the drive: the focus of expansion of KLT
/// tracks (goodFeaturesToTrack, pyramidal LK forward and back; of the pairs
/// that give a focus, the half with the least yaw — smallest median
/// horizontal flow relative to the flow's size — is kept), and the vanishing
/// point of frame t's line segments. Each method's horizon is the median row
/// of its points; the method whose rows spread less (median absolute
/// deviation) is taken. found is false when neither has 3 points.
/// @throws InputError for an unreadable frame; JobCancelled
HorizonEstimate estimateHorizon(FrameSource& frames, int lag, const HorizonEstimateOptions& options = {},
                                const JobControl& job = {});

/// A drive's camera geometry: "horizon_row" / "centre_column" from drive.json
/// when given (a missing centre column is then the frame's middle column),
/// else estimateHorizon()'s row with the frame's middle column (the estimated
/// column is too unsteady on real drives to align by), else the frame's
/// centre (source FrameCentre).
/// `estimate`, when given, receives the estimate (left default when drive.json gives the horizon).
/// @throws InputError naming drive.json for a horizon outside the frame; for unreadable frames
CameraGeometry driveCameraGeometry(const Drive& drive, const HorizonEstimateOptions& options = {}, const JobControl& job = {},
                                   HorizonEstimate* estimate = nullptr);

/// The geometry of `drive` for annotating it with a grid set or model trained
/// on the camera `reference`: driveCameraGeometry() when the two may differ
/// (another frame size, a horizon in drive.json or in the reference), else
/// `reference` itself, without the cost of estimating (one frame size and
/// no given horizon: one camera, see needsAlignment()).
CameraGeometry driveCameraGeometryFor(const CameraGeometry& reference, const Drive& drive,
                                      const HorizonEstimateOptions& options = {}, const JobControl& job = {});

/// The geometry of a training drive, as the reference of a grid set or model
/// that will annotate `drive`: its driveCameraGeometry() when the two drives
/// may be other cameras (other frame sizes or a horizon in a drive.json), else
/// its frame centre (then driveCameraGeometryFor() gives the same for `drive`).
CameraGeometry referenceCameraGeometry(const Drive& training, const Drive& drive, const HorizonEstimateOptions& options = {},
                                       const JobControl& job = {});

}  // namespace digihead
