#include "synth_test_scene.h"

#include <cmath>

namespace digihead::test {

std::unique_ptr<SynthWorld> makeWorld(const std::vector<std::pair<double, double>>& pieces, std::uint64_t seed) {
  Route r = Route::fromPieces(pieces);
  const double len = r.length();
  return std::make_unique<SynthWorld>(SynthStyle::Mountain, seed, std::move(r), 0, len);
}

CameraPose handPose(double x, double y, double height, double headingDeg, double pitchDeg) {
  const double h = headingDeg * M_PI / 180, p = pitchDeg * M_PI / 180;
  const Eigen::Vector3d fwd(std::cos(p) * std::cos(h), std::cos(p) * std::sin(h), std::sin(p));
  const Eigen::Vector3d right(std::sin(h), -std::cos(h), 0);
  const Eigen::Vector3d down = fwd.cross(right);
  CameraPose c;
  c.rotation.col(0) = right;
  c.rotation.col(1) = down;
  c.rotation.col(2) = fwd;
  c.position = Eigen::Vector3d(x, y, height);
  return c;
}

VehicleFrame stillFrame(const CameraPose& camera, double s) {
  VehicleFrame f;
  f.camera = camera;
  f.s = s;
  f.speed = 0;
  f.exposureGain = 1;
  f.exposureTime = 0.002;
  return f;
}

}  // namespace digihead::test
