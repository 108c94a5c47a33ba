#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "synth/camera_pose.h"
#include "synth/scene_panel.h"
#include "synth/synth_options.h"
#include "synth/synth_world.h"
#include "synth/vehicle_trajectory.h"

namespace digihead {

/// Renders one frame of a synthetic drive and its exact region labels.
/// Scene: sky, clouds and far landscape at infinity; the textured ground
/// plane (asphalt, markings, shoulders, sidewalks, grass) with per-pixel
/// ray–plane intersection; roadside panels with a depth buffer, far to near.
/// Camera: auto-exposure gain, motion blur from the camera's rotation during
/// the exposure (and, on the ground, from forward motion via the texture
/// level), lens softness, vignetting, sun glare, sensor noise (shot, read,
/// fixed pattern). Holds scratch buffers: one renderer per worker thread.
class FrameRenderer {
 public:
  /// @param testEveryPanelPixel test every pixel of each panel's screen box
  ///        instead of skipping what cannot be drawn; slower, the same image
  ///        (tests compare the two)
  FrameRenderer(const SynthWorld& world, const CameraIntrinsics& k, bool reverse, bool testEveryPanelPixel = false);

  /// @param moving    panels of moving vehicles at this frame's time
  /// @param noiseSeed seed of this frame's sensor noise
  /// @param bgr       out: CV_8UC3 frame
  /// @param labels    out: CV_8UC1 truth mask, 0 other lanes / 1 own lane / 2 unsafe
  void render(const VehicleFrame& f, const std::vector<Panel>& moving, std::uint64_t noiseSeed, cv::Mat& bgr, cv::Mat& labels);

  /// Route window [sMin, sMax] whose own-lane asphalt counts as safe at vehicle position s.
  static void ownLaneWindow(double s, bool reverse, double& sMin, double& sMax);
  static constexpr double kOwnLaneLookAhead = 150;

 private:
  void renderShadows(const VehicleFrame& f);
  void renderSky(const VehicleFrame& f);
  void renderGround(const VehicleFrame& f);
  void renderPanels(const VehicleFrame& f, const std::vector<Panel>& moving);
  void finish(const VehicleFrame& f, std::uint64_t noiseSeed, cv::Mat& bgr);

  const SynthWorld& m_world;
  CameraIntrinsics m_k;
  bool m_reverse;
  bool m_testEveryPanelPixel;
  cv::Mat m_radiance;  // CV_32FC3
  cv::Mat m_depth;     // CV_32FC1, camera depth (m); +inf for sky
  cv::Mat m_panelDepth;  // CV_64FC1, depth of the nearest panel; +inf where none
  cv::Mat m_labels;    // CV_8UC1
  cv::Mat m_shadow;    // CV_32FC1, 0 sunlit … 1 in full shadow, on the ground (suburb)
  static constexpr int kDepthBlock = 16;  // pixels per block of a row's coarse depth buffer
  int m_blocksPerRow = 0;
  std::vector<float> m_blockMaxDepth;  // farthest m_depth in each block (+inf while any pixel is empty)
  std::vector<float> m_noise, m_noise2;  // N(0,1) tables
  std::vector<float> m_fixedPattern;     // N(0,1) per pixel and channel, the same every frame
  std::vector<float> m_vignette;
  std::vector<std::uint32_t> m_near;
  Eigen::Vector3d m_r0, m_ru, m_rv;  // ray(u, v) = r0 + u·ru + v·rv
};

}  // namespace digihead
