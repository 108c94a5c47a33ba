#include "synth/vehicle_trajectory.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "synth/synth_random.h"

namespace digihead {
namespace {

constexpr double kG = 9.81;
constexpr double kDq = 0.5;  // speed profile grid (m)

struct Stop {
  double q;
  double dwell;
};

struct SpeedPlan {
  std::vector<double> v;  // per kDq of travelled distance
  std::vector<Stop> stops;
  double at(double q) const {
    const double f = q / kDq;
    const std::size_t i = std::min(v.size() - 2, static_cast<std::size_t>(std::max(0.0, f)));
    const double t = std::clamp(f - static_cast<double>(i), 0.0, 1.0);
    return v[i] * (1 - t) + v[i + 1] * t;
  }
};

SpeedPlan planSpeed(const Route& route, SynthStyle style, bool reverse, double sStart) {
  const int sigma = reverse ? -1 : 1;
  const double qMax = reverse ? sStart : route.length() - sStart;
  const std::size_t n = static_cast<std::size_t>(qMax / kDq) + 2;
  SpeedPlan p;
  p.v.assign(n, 0);
  const bool city = isStreetGrid(style);
  const double cruise = city ? 12.5 : 17.0, aLat = city ? 2.2 : 2.8, aAcc = city ? 1.6 : 1.2, aDec = city ? 2.2 : 2.0;
  const RoadProfile road = SynthWorld::roadFor(style);
  const double dLane = road.ownLaneCentre(reverse);
  for (std::size_t i = 0; i < n; ++i) {
    const double s = sStart + sigma * kDq * static_cast<double>(i);
    const double k = route.at(s).curvature;
    const double kl = std::abs(k) < 1e-9 ? 0 : std::abs(k / (1 - k * dLane));  // the lane's own curvature
    p.v[i] = std::min(cruise, kl > 0 ? std::sqrt(aLat / kl) : cruise);
  }
  if (city)
    for (const RouteIntersection& x : route.intersections()) {
      if (!x.stop) continue;
      // Stop before the stop line (which is 6 m before a turn arc begins).
      const double sStop = reverse ? x.sEnd + 6.0 : x.sBegin - 6.0;
      const double q = sigma * (sStop - sStart);
      if (q < 5 || q > qMax) continue;
      p.stops.push_back({q, x.dwellSeconds});
      p.v[static_cast<std::size_t>(q / kDq)] = 0;
    }
  std::sort(p.stops.begin(), p.stops.end(), [](const Stop& a, const Stop& b) { return a.q < b.q; });
  p.v[0] = std::min(p.v[0], cruise * 0.7);
  for (std::size_t i = 1; i < n; ++i) p.v[i] = std::min(p.v[i], std::sqrt(p.v[i - 1] * p.v[i - 1] + 2 * aAcc * kDq));
  for (std::size_t i = n - 1; i-- > 0;) p.v[i] = std::min(p.v[i], std::sqrt(p.v[i + 1] * p.v[i + 1] + 2 * aDec * kDq));
  return p;
}

struct Oscillator {
  double amp, freq, phase;
};
std::vector<Oscillator> oscillators(SynthRandom& r, int n, double ampLo, double ampHi, double fLo, double fHi) {
  std::vector<Oscillator> o;
  for (int i = 0; i < n; ++i) o.push_back({r.uniform(ampLo, ampHi), r.uniform(fLo, fHi), r.uniform(0, 2 * M_PI)});
  return o;
}
double sumOf(const std::vector<Oscillator>& o, double x) {
  double s = 0;
  for (const auto& k : o) s += k.amp * std::sin(2 * M_PI * k.freq * x + k.phase);
  return s;
}

Eigen::Matrix3d rotZ(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }
Eigen::Matrix3d rotY(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix(); }
Eigen::Matrix3d rotX(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix(); }

}  // namespace

double VehicleTrajectory::distanceCovered(const Route& route, SynthStyle style, const SynthOptions& o, double sStart) {
  const SpeedPlan plan = planSpeed(route, style, o.reverse, sStart);
  const double qMax = kDq * static_cast<double>(plan.v.size() - 2);
  const double dt = 1.0 / (o.fps * kSubsteps);
  double q = 0, t = 0;
  std::size_t nextStop = 0;
  const double tEnd = (o.frames - 1) / o.fps;
  while (t < tEnd && q < qMax) {
    if (nextStop < plan.stops.size() && q >= plan.stops[nextStop].q) {
      t += plan.stops[nextStop].dwell;
      ++nextStop;
      continue;
    }
    q += std::max(0.5, plan.at(q)) * dt;
    t += dt;
  }
  return q;
}

VehicleTrajectory::VehicleTrajectory(const SynthWorld& world, const SynthOptions& o, const CameraIntrinsics& k, double sStart) {
  const Route& route = world.route();
  const bool city = isStreetGrid(world.style());
  const int sigma = o.reverse ? -1 : 1;
  const SpeedPlan plan = planSpeed(route, world.style(), o.reverse, sStart);
  const double qMax = kDq * static_cast<double>(plan.v.size() - 2);
  const double dLane = world.road().ownLaneCentre(o.reverse);
  SynthRandom rng(o.seed, 0xD21E);
  // Steering corrections as a function of distance (so they vanish at a stop).
  // Amplitude grows with wavelength (≈ 0.03–0.05 % of it): heading errors stay
  // within a few tenths of a degree, as a driver holding a lane keeps them.
  auto wander = oscillators(rng, 4, 0, 0, 1.0 / 200, 1.0 / 30);
  for (auto& w : wander) w.amp = rng.uniform(city ? 0.00025 : 0.0003, city ? 0.0004 : 0.0005) / w.freq;
  const auto rough = oscillators(rng, 5, 0.0002, 0.0007, 1.0 / 12, 1.0 / 2.5);    // road roughness → pitch, per metre
  const auto roughRoll = oscillators(rng, 4, 0.0001, 0.0005, 1.0 / 10, 1.0 / 2);
  const auto jitterYaw = oscillators(rng, 3, 0.0002, 0.0006, 6, 14);  // tripod vibration, per second
  const auto jitterPitch = oscillators(rng, 3, 0.0003, 0.0008, 6, 14);
  // Suburb: the driver keeps less exactly to the lane's centre, and the camera's exposure and white
  // balance drift (a consumer AE/AWB hunting over seconds). Their own stream, so the other styles'
  // draws are unchanged.
  const bool suburb = world.style() == SynthStyle::Suburb;
  SynthRandom srng(o.seed, 0x5B2B);
  const auto drift = oscillators(srng, 3, 0.15, 0.3, 1.0 / 200, 1.0 / 70);  // lateral, m, per metre
  const auto exposureDrift = oscillators(srng, 3, 0.06, 0.14, 1.0 / 9, 1.0 / 2.5);  // log gain, per second
  // Grade and camber changes of a hilly suburb, felt as body pitch and roll (radians, per metre).
  const auto grade = oscillators(srng, 3, 0.007, 0.014, 1.0 / 150, 1.0 / 40);
  const auto camber = oscillators(srng, 2, 0.003, 0.006, 1.0 / 120, 1.0 / 35);
  std::vector<Oscillator> balanceDrift[3];
  for (auto& b : balanceDrift) b = oscillators(srng, 2, 0.025, 0.06, 1.0 / 12, 1.0 / 3);  // log gain, per second
  // Bumps sorted along the travel direction.
  std::vector<RoadBump> bumps = world.bumps();
  for (auto& b : bumps) b.s = sigma * (b.s - sStart);
  std::sort(bumps.begin(), bumps.end(), [](const RoadBump& a, const RoadBump& b) { return a.s < b.s; });
  std::size_t nextBump = 0;
  struct Active { double t0, strength, side; };
  std::vector<Active> active;

  const double dt = 1.0 / (o.fps * kSubsteps);
  const double yawC = o.cameraYawDeg * M_PI / 180, pitchC = o.cameraPitchDeg * M_PI / 180;
  Eigen::Matrix3d axes;  // camera axes (x right, y down, z forward) in the vehicle frame (x fwd, y left, z up)
  axes << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  const Eigen::Matrix3d mount = rotZ(yawC) * rotY(-pitchC) * axes;
  const Eigen::Vector3d mountOffset(1.0, -o.cameraLateral, o.cameraHeight);

  double q = 0, t = 0, v = plan.at(0), prevV = v, heading = 0, prevHeading = 0, gain = 1;
  std::size_t nextStop = 0;
  double holdUntil = -1;
  bool first = true;
  double prevHeave = 0, prevHeaveRate = 0;
  Eigen::Matrix3d prevRot = Eigen::Matrix3d::Identity();
  const int totalSteps = (o.frames - 1) * kSubsteps;
  for (int step = 0; step <= totalSteps; ++step) {
    t = step * dt;
    // Longitudinal motion.
    bool stopped = false;
    if (t < holdUntil) {
      v = 0;
      stopped = true;
    } else if (step > 0) {
      if (nextStop < plan.stops.size() && q >= plan.stops[nextStop].q) {
        holdUntil = t + plan.stops[nextStop].dwell;
        ++nextStop;
        v = 0;
        stopped = true;
      } else {
        v = std::max(0.5, plan.at(q));
        q = std::min(qMax, q + v * dt);
      }
    }
    const double accel = step == 0 ? 0 : (v - prevV) / dt;
    prevV = v;
    const double s = sStart + sigma * q;
    const RoutePose rp = route.at(s);
    const double e = sumOf(wander, q);
    double de = (sumOf(wander, q + 0.05) - sumOf(wander, q - 0.05)) / 0.1;
    if (suburb)
      de += (dLane > 0 ? -sigma : sigma) * (std::clamp(sumOf(drift, q + 0.05), -0.3, 0.7) - std::clamp(sumOf(drift, q - 0.05), -0.3, 0.7)) / 0.1;
    const double roadHeading = rp.heading + (o.reverse ? M_PI : 0);
    heading = roadHeading + std::atan(de);
    if (first) prevHeading = heading;
    const double yawRate = std::remainder(heading - prevHeading, 2 * M_PI) / dt;
    prevHeading = heading;
    const double aLeft = v * yawRate;
    const Eigen::Vector2d n(-std::sin(rp.heading), std::cos(rp.heading));
    // Suburb drift: up to 0.7 m towards the centre line (away from the parked cars), 0.3 m towards them.
    const double towardsCentre = dLane > 0 ? -1.0 : 1.0;
    const double dVehicle = dLane + sigma * e + (suburb ? towardsCentre * std::clamp(sumOf(drift, q), -0.3, 0.7) : 0.0);
    const double px = rp.x + dVehicle * n.x(), py = rp.y + dVehicle * n.y();
    // Bumps passed now start a damped body oscillation.
    while (nextBump < bumps.size() && bumps[nextBump].s <= q) {
      if (bumps[nextBump].s > 0) active.push_back({t, bumps[nextBump].strength * std::min(1.0, v / 10 + 0.2), bumps[nextBump].side});
      ++nextBump;
    }
    double bumpPitch = 0, bumpRoll = 0, heave = 0;
    const double w = 2 * M_PI * 1.6, zeta = 0.3;
    active.erase(std::remove_if(active.begin(), active.end(), [&](const Active& a) { return t - a.t0 > 3; }), active.end());
    for (const Active& a : active) {
      const double tau = t - a.t0;
      const double r = std::exp(-zeta * w * tau) * std::sin(w * tau);
      bumpPitch += a.strength * r;
      bumpRoll += 0.6 * a.side * a.strength * r;
      heave += 2.0 * a.strength * r;  // metres per radian of pitch, roughly half a wheelbase
    }
    const double kappaTravel = sigma * rp.curvature;
    const double bank = std::clamp(0.02 - (city ? 0.0 : 3.5) * kappaTravel, -0.07, 0.07);
    double roll = bank + 0.008 * aLeft + bumpRoll + sumOf(roughRoll, q);
    double pitch = 0.006 * accel + bumpPitch + sumOf(rough, q) + sumOf(jitterPitch, t) * (0.3 + v / 15);
    if (suburb) {
      roll += sumOf(camber, q);
      pitch += sumOf(grade, q);
    }
    const double yawJitter = sumOf(jitterYaw, t) * (0.3 + v / 15);
    const Eigen::Matrix3d body = rotZ(heading + yawJitter) * rotY(-pitch) * rotX(roll);
    CameraPose cam;
    cam.rotation = body * mount;
    cam.position = Eigen::Vector3d(px, py, heave) + body * mountOffset;
    // Specific force on the sensor axes (the accelerometer sits in the camera head).
    const double heaveRate = step == 0 ? 0 : (heave - prevHeave) / dt;
    const double heaveAcc = step <= 1 ? 0 : (heaveRate - prevHeaveRate) / dt;
    prevHeave = heave;
    prevHeaveRate = heaveRate;
    const Eigen::Vector3d fwd(std::cos(heading), std::sin(heading), 0), left(-fwd.y(), fwd.x(), 0);
    const Eigen::Vector3d specific = accel * fwd + aLeft * left + Eigen::Vector3d(0, 0, heaveAcc + kG);
    AccelTruth at;
    at.time = t;
    at.lateral = specific.dot(cam.rotation.col(0));
    at.longitudinal = specific.dot(cam.rotation.col(2)) + (city ? 0 : sigma * 0.05 * kG);
    m_accel.push_back(at);

    if (step % kSubsteps == 0) {
      VehicleFrame f;
      f.frame = step / kSubsteps;
      f.time = t;
      f.s = s;
      f.travelled = q;
      f.speed = v;
      f.accel = accel;
      f.yawRate = yawRate;
      f.lateralAccel = -aLeft;
      f.heading = heading;
      f.x = px;
      f.y = py;
      f.roll = roll;
      f.pitch = pitch;
      f.camera = cam;
      f.stopped = stopped;
      if (!first) {
        const Eigen::Matrix3d rel = prevRot.transpose() * cam.rotation;  // camera-frame rotation over one frame
        f.cameraYawRate = std::atan2(rel(0, 2), rel(2, 2)) * o.fps;
        f.cameraPitchRate = std::atan2(rel(1, 2), rel(2, 2)) * o.fps;
      }
      prevRot = cam.rotation;
      f.shade = world.shade(s);
      // Auto-exposure on a brightness estimate (shade darkens, the sun in view brightens).
      const double c = cam.rotation.col(2).dot(world.sun());
      const double sunInView = std::clamp((c - std::cos(40 * M_PI / 180)) / (1 - std::cos(40 * M_PI / 180)), 0.0, 1.0);
      double brightness = (1 - 0.65 * f.shade) * (1 + 0.9 * sunInView);
      if (suburb) {
        const SynthConditions light = world.conditions();
        brightness *= (light == SynthConditions::Dusk ? 0.42 : light == SynthConditions::Wet ? 0.6 : 1.0) *
                      std::exp(sumOf(exposureDrift, f.time));
        for (int ch = 0; ch < 3; ++ch) f.whiteBalance[ch] = std::exp(sumOf(balanceDrift[ch], f.time) - sumOf(balanceDrift[1], f.time));
      }
      const double target = std::clamp(1.0 / brightness, 0.55, 3.2);
      gain = first ? target : gain + (target - gain) * (1 - std::exp(-1.0 / (o.fps * 0.5)));
      f.exposureGain = gain;
      f.exposureTime = std::min(1.0 / 30, 0.004 * gain * (city ? 1.0 : 1.2));
      m_frames.push_back(f);
      first = false;
    }
  }
  (void)k;
}

}  // namespace digihead
