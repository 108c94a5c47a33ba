#pragma once

#include <cstdint>
#include <vector>

#include "synth/scene_panel.h"
#include "synth/synth_options.h"
#include "synth/synth_world.h"
#include "synth/vehicle_trajectory.h"

namespace digihead {

/// Cars coming the other way in the opposite lanes. Each car is planned to
/// meet the vehicle at a random time (from the drive seed), drives at its own
/// speed along the route, and is a moving box: it is drawn and labelled
/// unsafe, but the movement truth ignores it (a person annotating movement
/// follows the static scene, not a passing car). In the suburb a car also
/// drives ahead in the vehicle's own lane now and then, coming closer and
/// falling back: unsafe pixels where the lane is otherwise safe.
class OncomingTraffic {
 public:
  OncomingTraffic(const SynthWorld& world, const SynthOptions& options, const std::vector<VehicleFrame>& frames);
  /// Panels of the cars at frame `frame`.
  std::vector<Panel> panelsAt(int frame) const;

 private:
  struct Car {
    double sMeet = 0, tMeet = 0, speed = 0, lane = 0, length = 4.5, height = 1.45;
    float colour[3] = {0.5f, 0.5f, 0.5f};
    std::uint32_t seed = 0;
  };
  const SynthWorld& m_world;
  const std::vector<VehicleFrame>& m_frames;
  int m_sigma = 1;
  std::vector<Car> m_cars;
  struct Lead {
    double t0 = 0, t1 = 0, nearest = 15, length = 4.5, height = 1.5;
    float colour[3] = {0.5f, 0.5f, 0.5f};
    std::uint32_t seed = 0;
  };
  std::vector<Lead> m_leads;
  double m_ownLane = 0;
};

}  // namespace digihead
