#include "synth/route.h"

#include <algorithm>
#include <cmath>

#include "synth/synth_random.h"

namespace digihead {
namespace {

RoutePose poseOnPiece(const RoutePiece& p, double l) {
  RoutePose r;
  r.curvature = p.curvature;
  if (std::abs(p.curvature) < 1e-12) {
    r.x = p.x0 + l * std::cos(p.heading0);
    r.y = p.y0 + l * std::sin(p.heading0);
    r.heading = p.heading0;
  } else {
    const double h = p.heading0 + p.curvature * l;
    r.x = p.x0 + (std::sin(h) - std::sin(p.heading0)) / p.curvature;
    r.y = p.y0 - (std::cos(h) - std::cos(p.heading0)) / p.curvature;
    r.heading = h;
  }
  return r;
}

}  // namespace

void Route::append(double length, double curvature) {
  if (length <= 1e-9) return;
  RoutePiece p;
  if (m_pieces.empty()) {
    p.x0 = p.y0 = p.heading0 = 0;
  } else {
    const RoutePiece& last = m_pieces.back();
    const RoutePose e = poseOnPiece(last, last.length);
    p.x0 = e.x;
    p.y0 = e.y;
    p.heading0 = e.heading;
  }
  p.s0 = m_length;
  p.length = length;
  p.curvature = curvature;
  m_pieces.push_back(p);
  m_length += length;
}

RoutePose Route::at(double s) const {
  s = std::clamp(s, 0.0, m_length);
  auto it = std::upper_bound(m_pieces.begin(), m_pieces.end(), s,
                             [](double v, const RoutePiece& p) { return v < p.s0; });
  const RoutePiece& p = it == m_pieces.begin() ? m_pieces.front() : *(it - 1);
  return poseOnPiece(p, s - p.s0);
}

bool Route::projectOnPiece(const RoutePiece& p, double x, double y, double& s, double& d) {
  const double dx = x - p.x0, dy = y - p.y0;
  if (std::abs(p.curvature) < 1e-12) {
    const double c = p.cosH, sn = p.sinH;
    const double t = dx * c + dy * sn;
    if (t < 0 || t > p.length) return false;
    s = p.s0 + t;
    d = -dx * sn + dy * c;
    return true;
  }
  const double radius = 1.0 / p.curvature;  // signed
  const double rx = x - p.centreX, ry = y - p.centreY;
  const double r = std::sqrt(rx * rx + ry * ry);
  if (r < 1e-9) return false;
  // Cheap rejections before any trigonometry: far from the circle, or
  // outside the wedge between the radial vectors of the start and the end.
  if (std::abs(std::abs(radius) - r) > 40) return false;
  const double sgn = p.curvature > 0 ? 1.0 : -1.0;
  const double s0x = (p.x0 - p.centreX) * p.curvature * sgn, s0y = (p.y0 - p.centreY) * p.curvature * sgn;  // unit
  if (sgn * (s0x * ry - s0y * rx) < 0 || sgn * (rx * p.endRadialY - ry * p.endRadialX) < 0) {
    if (std::abs(p.curvature * p.length) < M_PI) return false;
  }
  const double h = p.curvature > 0 ? std::atan2(rx, -ry) : std::atan2(-rx, ry);
  const double half = 0.5 * p.curvature * p.length;
  const double delta = std::remainder(h - p.heading0 - half, 2 * M_PI) + half;
  const double l = delta / p.curvature;
  if (l < 0 || l > p.length) return false;
  s = p.s0 + l;
  d = (p.curvature > 0 ? 1.0 : -1.0) * (std::abs(radius) - r);
  return true;
}

Route Route::city(std::uint64_t seed, double minLength, const CityGrid& grid, const RoadProfile& road) {
  Route route;
  SynthRandom rng(seed, 0xC17E);
  const double B = grid.pitch;
  // The centre line turns on an arc concentric with the inner curb corner.
  const double turnRadius = road.halfAsphalt() + grid.cornerRadius;
  const int dx[4] = {1, 0, -1, 0}, dy[4] = {0, 1, 0, -1};  // east, north, west, south
  int dir = 1;
  double gx = 0, gy = 0.5 * B;  // current point, always on a street centre line
  std::vector<std::pair<double, double>> plan;  // (length, curvature), frame-independent
  double length = 0, pending = 0;               // built length; straight not yet appended
  while (length + pending < minLength) {
    const double along = dx[dir] != 0 ? gx * dx[dir] : gy * dy[dir];
    const double toX = (std::floor(along / B + 1e-9) + 1) * B - along;
    const double xx = gx + dx[dir] * toX, xy = gy + dy[dir] * toX;  // the crossing point
    const long long ix = std::llround(xx / B), iy = std::llround(xy / B);
    SynthRandom local(seed, static_cast<std::uint64_t>(ix + 100000) * 1000003ULL + static_cast<std::uint64_t>(iy + 100000), 0x57);
    const int turn = rng.chance(grid.turnChance) ? (rng.chance(0.5) ? 1 : -1) : 0;
    RouteIntersection x;
    x.turn = turn;
    // Stops are properties of the intersection and its manoeuvre, so the
    // same road driven the other way stops at the same places.
    x.stop = local.chance(turn != 0 ? 0.55 : 0.25);
    x.dwellSeconds = 1.5 + 3.0 * local.uniform();
    if (turn == 0) {
      pending += toX;
      const double sX = length + pending;
      x.sBegin = sX - turnRadius;
      x.sEnd = sX + turnRadius;
      gx = xx;
      gy = xy;
    } else {
      pending += toX - turnRadius;
      plan.emplace_back(pending, 0.0);
      length += pending;
      pending = 0;
      x.sBegin = length;
      plan.emplace_back(turnRadius * M_PI / 2, turn / turnRadius);
      length += turnRadius * M_PI / 2;
      x.sEnd = length;
      dir = (dir + (turn > 0 ? 1 : 3)) % 4;
      gx = xx + dx[dir] * turnRadius;
      gy = xy + dy[dir] * turnRadius;
    }
    route.m_intersections.push_back(x);
  }
  if (pending > 0) plan.emplace_back(pending, 0.0);
  for (const auto& [len, k] : plan) route.append(len, k);
  // append() starts at the origin heading east; the plan starts at (0, B/2)
  // heading north: rotate by 90° and shift.
  for (RoutePiece& p : route.m_pieces) {
    const double x = p.x0, y = p.y0;
    p.x0 = -y;
    p.y0 = x + 0.5 * B;
    p.heading0 += M_PI / 2;
  }
  route.finalise();
  return route;
}

Route Route::mountain(std::uint64_t seed, double minLength) {
  Route route;
  SynthRandom rng(seed, 0x30E7);
  int lastSign = rng.chance(0.5) ? 1 : -1;
  // Coarse samples of what has been built, to keep the road from crossing itself.
  std::vector<std::pair<double, double>> samples;  // every 5 m
  auto tooClose = [&](const Route& r, double fromS) {
    for (double s = fromS; s <= r.length(); s += 5) {
      const RoutePose p = r.at(s);
      const std::size_t limit = static_cast<std::size_t>(std::max(0.0, (s - 220) / 5));
      for (std::size_t i = 0; i < std::min(limit, samples.size()); ++i)
        if (std::hypot(samples[i].first - p.x, samples[i].second - p.y) < 45) return true;
    }
    return false;
  };
  while (route.length() < minLength) {
    const double straight = rng.chance(0.3) ? rng.uniform(25, 110) : rng.uniform(0, 25);
    const bool hairpin = rng.chance(0.08);
    const double radius = hairpin ? rng.uniform(20, 32) : rng.uniform(24, 120);
    const double angle = (hairpin ? rng.uniform(130, 170) : rng.uniform(20, 105)) * M_PI / 180;
    int sign = rng.chance(0.7) ? -lastSign : lastSign;
    const double kmax = 1.0 / radius;
    double transition = std::clamp(0.6 * radius, 15.0, 40.0);
    if (kmax * transition > 0.8 * angle) transition = 0.8 * angle / kmax;
    const int steps = 6;
    double arc = (angle - kmax * transition) / kmax;
    for (int attempt = 0; attempt < 3; ++attempt) {
      Route trial = route;
      const double from = trial.length();
      trial.append(straight, 0);
      for (int k = 0; k < steps; ++k) trial.append(transition / steps, sign * kmax * (k + 0.5) / steps);
      trial.append(arc, sign * kmax);
      for (int k = steps - 1; k >= 0; --k) trial.append(transition / steps, sign * kmax * (k + 0.5) / steps);
      if (!tooClose(trial, from) || attempt == 2) {
        route = std::move(trial);
        break;
      }
      if (attempt == 0) sign = -sign;
      else arc *= 0.3;
    }
    lastSign = sign;
    samples.clear();
    for (double s = 0; s <= route.length(); s += 5) {
      const RoutePose p = route.at(s);
      samples.emplace_back(p.x, p.y);
    }
  }
  route.finalise();
  return route;
}

Route Route::fromPieces(const std::vector<std::pair<double, double>>& pieces) {
  Route r;
  for (const auto& [len, k] : pieces) r.append(len, k);
  r.finalise();
  return r;
}

void Route::finalise() {
  for (RoutePiece& p : m_pieces) {
    p.cosH = std::cos(p.heading0);
    p.sinH = std::sin(p.heading0);
    if (std::abs(p.curvature) >= 1e-12) {
      const double radius = 1.0 / p.curvature;
      p.centreX = p.x0 - radius * p.sinH;
      p.centreY = p.y0 + radius * p.cosH;
      const RoutePose e = poseOnPiece(p, p.length);
      const double ex = e.x - p.centreX, ey = e.y - p.centreY, en = std::hypot(ex, ey);
      p.endRadialX = ex / en;
      p.endRadialY = ey / en;
    }
  }
}

}  // namespace digihead
