#pragma once

#include <cmath>

#include <Eigen/Core>
#include <opencv2/core/types.hpp>

#include "common/image_geometry.h"

namespace digihead {

/// Pinhole intrinsics in pixels (pixel centres on integers, principal point
/// at imageCentre(), square pixels).
struct CameraIntrinsics {
  double fx = 0, fy = 0, cx = 0, cy = 0;
  cv::Size size;

  /// Focal length from the horizontal field of view: fx = (W/2) / tan(fov/2).
  static CameraIntrinsics fromFov(cv::Size size, double horizontalFovDeg) {
    CameraIntrinsics k;
    k.size = size;
    k.fx = k.fy = 0.5 * size.width / std::tan(0.5 * horizontalFovDeg * M_PI / 180.0);
    const cv::Point2d c = imageCentre(size);
    k.cx = c.x;
    k.cy = c.y;
    return k;
  }
};

/// A camera pose in the world frame (x east, y north, z up, metres).
/// `rotation` maps camera axes to world axes; its columns are the camera's
/// x (image right), y (image down) and z (optical axis) in world coordinates.
struct CameraPose {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d position = Eigen::Vector3d::Zero();

  /// World direction of the ray through pixel (u, v); its camera-z component
  /// is 1, so a point at ray parameter λ has camera depth λ.
  Eigen::Vector3d ray(const CameraIntrinsics& k, double u, double v) const {
    return rotation * Eigen::Vector3d((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
  }
  /// Projects a world point; false if it is not in front of the camera.
  bool project(const CameraIntrinsics& k, const Eigen::Vector3d& world, cv::Point2d& px) const {
    const Eigen::Vector3d c = rotation.transpose() * (world - position);
    if (c.z() <= 1e-6) return false;
    px = {k.cx + k.fx * c.x() / c.z(), k.cy + k.fy * c.y() / c.z()};
    return true;
  }
  /// Projects a direction (a point at infinity); false if it points backwards.
  bool projectDirection(const CameraIntrinsics& k, const Eigen::Vector3d& dir, cv::Point2d& px) const {
    const Eigen::Vector3d c = rotation.transpose() * dir;
    if (c.z() <= 1e-9) return false;
    px = {k.cx + k.fx * c.x() / c.z(), k.cy + k.fy * c.y() / c.z()};
    return true;
  }
  /// Heading of the optical axis (radians, counter-clockwise from +x).
  double yaw() const { return std::atan2(rotation(1, 2), rotation(0, 2)); }
};

}  // namespace digihead
