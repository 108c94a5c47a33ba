#include "synth/truth_movement.h"

#include <cmath>

namespace digihead {

TruthDot computeTruthDot(const SynthWorld& world, const CameraIntrinsics& k, const CameraPose& a, const CameraPose& b) {
  TruthDot t;
  const cv::Point2d centre = imageCentre(k.size);
  t.hit = world.castRay(a.position, a.ray(k, centre.x, centre.y));
  t.valid = t.hit.kind == RayHit::Sky ? b.projectDirection(k, t.hit.direction, t.dot) : b.project(k, t.hit.point, t.dot);
  t.yawChangeDeg = std::remainder(b.yaw() - a.yaw(), 2 * M_PI) * 180 / M_PI;
  return t;
}

}  // namespace digihead
