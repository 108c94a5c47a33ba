#include "drive/camera_geometry.h"

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "common/enum_names.h"
#include "common/error.h"
#include "drive/atomic_file.h"
#include "drive/json_file.h"

namespace digihead {

constexpr EnumName<HorizonSource> kHorizonSourceNames[] = {{HorizonSource::DriveJson, "drive.json"},
                                                           {HorizonSource::Estimated, "estimated"},
                                                           {HorizonSource::FrameCentre, "frame centre"}};

std::string horizonSourceName(HorizonSource s) { return enumName(kHorizonSourceNames, s); }

CameraGeometry CameraGeometry::frameCentre(cv::Size frame) {
  return {frame, (frame.height - 1) / 2.0, (frame.width - 1) / 2.0, HorizonSource::FrameCentre};
}

nlohmann::json CameraGeometry::toJson() const {
  return {{"width", frame.width},
          {"height", frame.height},
          {"horizon_row", horizonRow},
          {"centre_column", centreColumn},
          {"horizon_from", horizonSourceName(source)}};
}

CameraGeometry CameraGeometry::fromJson(const nlohmann::json& j, const std::string& file) {
  if (!j.is_object()) throw InputError(file, "", "a camera geometry must be a JSON object");
  const auto number = [&](const char* key) {
    if (!j.contains(key) || !j[key].is_number()) throw InputError(file, std::string("key '") + key + "'", "missing or not a number");
    return j[key].get<double>();
  };
  CameraGeometry g;
  const double w = number("width"), h = number("height");
  if (!(w >= 1 && w <= 20000 && h >= 1 && h <= 20000) || w != std::floor(w) || h != std::floor(h))
    throw InputError(file, "keys 'width'/'height'", "must be whole numbers of pixels, 1 to 20000");
  g.frame = {static_cast<int>(w), static_cast<int>(h)};
  g.horizonRow = number("horizon_row");
  g.centreColumn = number("centre_column");
  if (!std::isfinite(g.horizonRow) || !std::isfinite(g.centreColumn) || std::abs(g.horizonRow) > 4 * h ||
      std::abs(g.centreColumn) > 4 * w)
    throw InputError(file, "keys 'horizon_row'/'centre_column'", "out of range for the frame size");
  g.source = HorizonSource::FrameCentre;
  if (j.contains("horizon_from")) {
    const std::string s = j["horizon_from"].is_string() ? j["horizon_from"].get<std::string>() : "";
    if (s == "drive.json") g.source = HorizonSource::DriveJson;
    else if (s == "estimated") g.source = HorizonSource::Estimated;
    else if (s != "frame centre")
      throw InputError(file, "key 'horizon_from'", "must be \"drive.json\", \"estimated\" or \"frame centre\"");
  }
  return g;
}

std::filesystem::path geometrySidecarPath(const std::filesystem::path& file) {
  return std::filesystem::path(file.string() + ".geometry.json");
}

void saveGeometrySidecar(const std::filesystem::path& file, const CameraGeometry& g) {
  nlohmann::json j = g.toJson();
  j["format"] = "digihead-camera-geometry";
  j["version"] = 1;
  writeFileAtomically(geometrySidecarPath(file), j.dump(2) + "\n");
}

std::optional<CameraGeometry> loadGeometrySidecar(const std::filesystem::path& file) {
  const std::filesystem::path p = geometrySidecarPath(file);
  std::error_code ec;
  if (!std::filesystem::exists(p, ec)) return std::nullopt;
  const nlohmann::json j = readJsonFile(p, "camera geometry");
  requireFormatAndVersion(j, p.string(), "digihead-camera-geometry", 1, "not a camera geometry");
  return CameraGeometry::fromJson(j, p.string());
}

// ------------------------------------------------------------ FrameAlignment

FrameAlignment::FrameAlignment(const CameraGeometry& reference, const CameraGeometry& drive)
    : m_reference(reference), m_drive(drive) {
  if (reference.frame.area() <= 0 || drive.frame.area() <= 0)
    throw std::invalid_argument("camera alignment: a frame size is empty");
  m_scale = static_cast<double>(drive.frame.width) / reference.frame.width;
  m_identity = reference.frame == drive.frame && reference.horizonRow == drive.horizonRow &&
               reference.centreColumn == drive.centreColumn;
  const double k = 1 / m_scale;
  m_driveToReference = (cv::Mat_<double>(2, 3) << k, 0, reference.centreColumn - k * drive.centreColumn,  //
                        0, k, reference.horizonRow - k * drive.horizonRow);
  m_referenceToDrive = (cv::Mat_<double>(2, 3) << m_scale, 0, drive.centreColumn - m_scale * reference.centreColumn,  //
                        0, m_scale, drive.horizonRow - m_scale * reference.horizonRow);
}

cv::Point2d FrameAlignment::toReference(cv::Point2d p) const {
  return {m_reference.centreColumn + (p.x - m_drive.centreColumn) / m_scale,
          m_reference.horizonRow + (p.y - m_drive.horizonRow) / m_scale};
}

cv::Point2d FrameAlignment::toDrive(cv::Point2d p) const {
  return {m_drive.centreColumn + (p.x - m_reference.centreColumn) * m_scale,
          m_drive.horizonRow + (p.y - m_reference.horizonRow) * m_scale};
}

// warpAffine with WARP_INVERSE_MAP takes the destination → source map.
cv::Mat FrameAlignment::frameToReference(const cv::Mat& driveFrame) const {
  if (m_identity) return driveFrame;
  cv::Mat out;
  cv::warpAffine(driveFrame, out, m_referenceToDrive, m_reference.frame, cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                 cv::BORDER_REPLICATE);
  return out;
}

cv::Mat FrameAlignment::maskToReference(const cv::Mat& driveMask) const {
  if (m_identity) return driveMask;
  cv::Mat out;
  cv::warpAffine(driveMask, out, m_referenceToDrive, m_reference.frame, cv::INTER_NEAREST | cv::WARP_INVERSE_MAP,
                 cv::BORDER_CONSTANT, cv::Scalar(0));
  return out;
}

cv::Mat FrameAlignment::referenceCoverage() const {
  return maskToReference(cv::Mat(m_drive.frame, CV_8UC1, cv::Scalar(255)));
}

cv::Mat FrameAlignment::toDriveFrame(const cv::Mat& referenceImage, int interpolation, double outside) const {
  if (m_identity) return referenceImage;
  cv::Mat out;
  cv::warpAffine(referenceImage, out, m_driveToReference, m_drive.frame, interpolation | cv::WARP_INVERSE_MAP,
                 cv::BORDER_CONSTANT, cv::Scalar::all(outside));
  return out;
}

bool needsAlignment(const CameraGeometry& reference, const CameraGeometry& drive) {
  if (reference.frame != drive.frame) return true;
  const bool given = reference.source == HorizonSource::DriveJson || drive.source == HorizonSource::DriveJson;
  return given && (reference.horizonRow != drive.horizonRow || reference.centreColumn != drive.centreColumn);
}

}  // namespace digihead
