#include "synth/oncoming_traffic.h"

#include <cmath>

#include "synth/synth_random.h"

namespace digihead {

OncomingTraffic::OncomingTraffic(const SynthWorld& world, const SynthOptions& o, const std::vector<VehicleFrame>& frames)
    : m_world(world), m_frames(frames), m_sigma(o.reverse ? -1 : 1) {
  if (frames.empty()) return;
  SynthRandom r(o.seed, 0xCA55);
  const bool city = isStreetGrid(world.style());
  const double mean = city ? 7.0 : 14.0;
  const RoadProfile& road = world.road();
  const float palette[6][3] = {{0.1f, 0.1f, 0.55f}, {0.7f, 0.7f, 0.7f}, {0.06f, 0.06f, 0.06f},
                               {0.6f, 0.35f, 0.1f}, {0.85f, 0.85f, 0.85f}, {0.45f, 0.2f, 0.15f}};
  const double tEnd = frames.back().time + 20;
  for (double t = r.uniform(-5, 5); t < tEnd; t += -std::log(1 - r.uniform()) * mean + 1.5) {
    Car c;
    c.tMeet = t;
    const std::size_t fi = static_cast<std::size_t>(std::clamp(t * o.fps, 0.0, static_cast<double>(frames.size() - 1)));
    c.sMeet = frames[fi].s + (t * o.fps > static_cast<double>(frames.size() - 1) ? m_sigma * frames.back().speed * (t - frames.back().time) : 0.0);
    c.speed = city ? r.uniform(8, 14) : r.uniform(11, 19);
    // Opposite lanes: mirror of our lane, or the inner opposite lane in the city.
    const double own = road.ownLaneCentre(o.reverse);
    c.lane = -own;
    if (road.lanesPerDirection > 1 && r.chance(0.5)) c.lane = -own + (own > 0 ? 1 : -1) * road.laneWidth;
    c.length = r.uniform(4.0, 5.0);
    c.height = r.uniform(1.4, 1.8);
    const auto& p = palette[r.integer(0, 5)];
    const double v = r.uniform(0.8, 1.2);
    for (int k = 0; k < 3; ++k) c.colour[k] = static_cast<float>(p[k] * v);
    c.seed = static_cast<std::uint32_t>(r.next());
    m_cars.push_back(c);
  }
  if (world.style() == SynthStyle::Suburb) {
    // On the suburb's narrow street an oncoming car swings out past the cars parked on its side,
    // up to a metre over the centre line (its own stream: the draws above stay as they were).
    SynthRandom sr(o.seed, 0x5E1B);
    const double towardsUs = road.ownLaneCentre(o.reverse) > 0 ? 1.0 : -1.0;
    for (Car& c : m_cars)
      if (sr.chance(0.6)) c.lane += towardsUs * sr.uniform(0.4, 1.1);
  }
  m_ownLane = road.ownLaneCentre(o.reverse);
  if (world.style() == SynthStyle::Suburb) {
    SynthRandom lr(o.seed, 0x1EAD);  // its own stream: the oncoming cars stay as they were
    for (double t = lr.uniform(-4, 2); t < tEnd;) {
      Lead l;
      l.t0 = t;
      l.t1 = t + lr.uniform(5, 14);
      l.nearest = lr.uniform(6, 18);
      l.length = lr.uniform(4.0, 4.9);
      l.height = lr.uniform(1.4, 1.9);
      const auto& p = palette[lr.integer(0, 5)];
      for (int k = 0; k < 3; ++k) l.colour[k] = p[k];
      l.seed = static_cast<std::uint32_t>(lr.next());
      m_leads.push_back(l);
      t = l.t1 + -std::log(1 - lr.uniform()) * 3.0 + 0.5;
    }
  }
}

std::vector<Panel> OncomingTraffic::panelsAt(int frame) const {
  std::vector<Panel> out;
  const VehicleFrame& f = m_frames[static_cast<std::size_t>(frame)];
  const Route& route = m_world.route();
  for (const Car& c : m_cars) {
    const double s = c.sMeet - m_sigma * c.speed * (f.time - c.tMeet);
    if (std::abs(s - f.s) > 300 || s < 0 || s > route.length()) continue;
    const RoutePose p = route.at(s);
    const Eigen::Vector2d n(-std::sin(p.heading), std::cos(p.heading));
    const Eigen::Vector2d centre = Eigen::Vector2d(p.x, p.y) + c.lane * n;
    appendBoxPanels(out, centre, p.heading, c.length, 1.8, c.height, PanelMaterial::CarBody, PanelMaterial::CarFront, c.colour,
                    c.seed, 0);
  }
  for (const Lead& l : m_leads) {
    if (f.time < l.t0 || f.time >= l.t1) continue;
    // 90 m ahead at either end of its stretch, closest half-way.
    const double phase = std::sin(M_PI * (f.time - l.t0) / (l.t1 - l.t0));
    const double gap = 90 - (90 - l.nearest) * std::sqrt(phase);
    const double s = f.s + m_sigma * gap;
    if (s < 0 || s > route.length()) continue;
    const RoutePose p = route.at(s);
    const Eigen::Vector2d n(-std::sin(p.heading), std::cos(p.heading));
    const Eigen::Vector2d centre = Eigen::Vector2d(p.x, p.y) + m_ownLane * n;
    appendBoxPanels(out, centre, p.heading, l.length, 1.8, l.height, PanelMaterial::CarBody, PanelMaterial::CarFront, l.colour,
                    l.seed, 0);
  }
  return out;
}

}  // namespace digihead
