#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>
#include <opencv2/core/mat.hpp>

namespace digihead {

/// Where a camera geometry's horizon (and centre column) came from.
enum class HorizonSource {
  DriveJson,    ///< "horizon_row" in drive.json
  Estimated,    ///< focus of expansion of the drive's point tracks (movement/horizon_estimation.h)
  FrameCentre,  ///< neither: the frame's middle row (old grid and model files, drives too short to estimate)
};
std::string horizonSourceName(HorizonSource s);

/// A camera as the grids and the appearance model see it. Coordinates are
/// pixels of a frame of `frame` size, pixel centres at integers (row 0 is the
/// centre of the top row), so the frame's middle row is (height − 1) / 2.
struct CameraGeometry {
  cv::Size frame;
  double horizonRow = 0;    ///< row of the horizon (the focus of expansion of straight driving)
  double centreColumn = 0;  ///< column straight ahead
  HorizonSource source = HorizonSource::FrameCentre;

  /// The frame's middle row and column, source FrameCentre.
  static CameraGeometry frameCentre(cv::Size frame);
  bool operator==(const CameraGeometry& o) const = default;

  /// {"width", "height", "horizon_row", "centre_column", "horizon_from"}.
  nlohmann::json toJson() const;
  /// @throws InputError naming `file` and the key for a missing or bad key
  static CameraGeometry fromJson(const nlohmann::json& j, const std::string& file);
};

/// The sidecar that records the geometry a grid set or model file was trained
/// on: `FILE.geometry.json` beside it (docs/formats.md, "Camera geometry sidecar").
std::filesystem::path geometrySidecarPath(const std::filesystem::path& file);
/// Writes the sidecar of `file` atomically.
void saveGeometrySidecar(const std::filesystem::path& file, const CameraGeometry& g);
/// The sidecar of `file`; nullopt when there is none (files written before it existed).
/// @throws InputError naming the sidecar for a bad one
std::optional<CameraGeometry> loadGeometrySidecar(const std::filesystem::path& file);

/// Maps the pixels of a drive's camera onto a reference camera (the one a
/// grid set or model was trained on), assuming both have the same field of
/// view: scale s = drive width / reference width, then a shift that makes the
/// horizons and the centre columns coincide. A drive pixel (x, y) is the
/// reference pixel (c_ref + (x − c) / s, h_ref + (y − h) / s).
class FrameAlignment {
 public:
  FrameAlignment(const CameraGeometry& reference, const CameraGeometry& drive);

  const CameraGeometry& reference() const { return m_reference; }
  const CameraGeometry& drive() const { return m_drive; }
  /// True when the two geometries are the same (the mapping is the identity).
  bool identity() const { return m_identity; }
  /// Drive pixels per reference pixel.
  double scale() const { return m_scale; }

  cv::Point2d toReference(cv::Point2d drivePixel) const;
  cv::Point2d toDrive(cv::Point2d referencePixel) const;

  /// A drive frame (any type) resampled into the reference frame size,
  /// bilinearly; reference pixels outside the drive's frame repeat its edge,
  /// so blocks at the edge see no artificial border (referenceCoverage() says
  /// which pixels are real).
  cv::Mat frameToReference(const cv::Mat& driveFrame) const;
  /// A drive label mask (CV_8UC1) in the reference frame size, nearest
  /// neighbour; 0 (no label) outside the drive's frame.
  cv::Mat maskToReference(const cv::Mat& driveMask) const;
  /// CV_8UC1, reference size: 255 where the reference pixel lies inside the drive's frame.
  cv::Mat referenceCoverage() const;
  /// A reference-size image (mask: nearest, confidence: bilinear, by
  /// `interpolation`) back at the drive's frame size; drive pixels outside
  /// the reference frame get `outside` (no value).
  cv::Mat toDriveFrame(const cv::Mat& referenceImage, int interpolation, double outside) const;

 private:
  CameraGeometry m_reference, m_drive;
  double m_scale = 1;
  bool m_identity = true;
  cv::Mat m_driveToReference;  // 2×3 affine
  cv::Mat m_referenceToDrive;
};

/// Whether a drive must be aligned to a reference: when the frame sizes
/// differ, or when either horizon was given in drive.json and they differ.
/// Two estimated horizons of one frame size are taken as one camera (the
/// estimate's few pixels of noise would otherwise shift every same-camera result).
bool needsAlignment(const CameraGeometry& reference, const CameraGeometry& drive);

}  // namespace digihead
