#include "synth/synth_world.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "synth/synth_random.h"

namespace digihead {
namespace {

constexpr int kFarSteps = 4096;

Eigen::Vector2d pointAt(const Route& r, double s, double d, Eigen::Vector2d* tangent = nullptr) {
  const RoutePose p = r.at(s);
  const Eigen::Vector2d t(std::cos(p.heading), std::sin(p.heading));
  if (tangent) *tangent = t;
  return Eigen::Vector2d(p.x, p.y) + d * Eigen::Vector2d(-t.y(), t.x());
}

void setColour(float* c, double b, double g, double r) {
  c[0] = static_cast<float>(b);
  c[1] = static_cast<float>(g);
  c[2] = static_cast<float>(r);
}

}  // namespace

RoadProfile SynthWorld::roadFor(SynthStyle style) {
  RoadProfile r;
  if (style == SynthStyle::Suburb) {
    // One lane each way and an unmarked kerbside strip where cars park: the strip is part of the
    // own lane's safe asphalt wherever no car stands on it.
    r.laneWidth = 3.4;
    r.lanesPerDirection = 1;
    r.parkingWidth = 2.2;
    r.edgeMargin = 0;
    r.shoulderWidth = 0;
  } else if (isStreetGrid(style)) {
    r.laneWidth = 3.3;
    r.lanesPerDirection = 2;
    r.parkingWidth = 2.2;
    r.edgeMargin = 0;
    r.shoulderWidth = 0;
  } else {
    r.laneWidth = 3.2;
    r.lanesPerDirection = 1;
    r.parkingWidth = 0;
    r.edgeMargin = 0.35;
    r.shoulderWidth = 1.0;
  }
  return r;
}

CityGrid SynthWorld::gridFor(SynthStyle style) {
  CityGrid g;
  if (style == SynthStyle::Suburb) {
    g.pitch = 60;
    g.turnChance = 0.6;
  }
  return g;
}

SynthWorld::SynthWorld(SynthStyle style, std::uint64_t seed, Route route, double sLo, double sHi, SynthConditions conditions)
    : m_style(style), m_conditions(style == SynthStyle::Suburb ? conditions : SynthConditions::Day), m_seed(seed),
      m_route(std::move(route)), m_road(roadFor(style)), m_grid(gridFor(style)) {
  m_index = RouteIndex(m_route, 16.0);
  m_textures = TextureBank::generate(seed);
  SynthRandom rng(seed, 0x5A5);
  const double sunAz = rng.uniform(0, 2 * M_PI);
  double sunEl = (style == SynthStyle::Mountain ? rng.uniform(9, 15) : rng.uniform(18, 30)) * M_PI / 180;
  // Dusk: a low sun, so every tree and house throws a shadow across the street.
  // A suburb day: a higher sun (25°–42°), so shadows fall part-way across the street, not over all of it.
  if (style == SynthStyle::Suburb) sunEl = SynthRandom(seed, 0x5B5).uniform(25, 42) * M_PI / 180;
  if (m_conditions == SynthConditions::Dusk) sunEl = SynthRandom(seed, 0xD05C).uniform(3, 7) * M_PI / 180;
  m_sun = Eigen::Vector3d(std::cos(sunEl) * std::cos(sunAz), std::cos(sunEl) * std::sin(sunAz), std::sin(sunEl));
  // Far landscape, one elevation profile per layer, at infinity (pure rotation).
  for (int l = 0; l < kFarLayers; ++l) {
    m_far[l].resize(kFarSteps);
    const std::uint64_t ls = hashSeed(seed, 0xFA5, static_cast<std::uint64_t>(l));
    for (int i = 0; i < kFarSteps; ++i) {
      const double x = static_cast<double>(i) / kFarSteps;
      double e;
      if (style == SynthStyle::Mountain) {
        const double base[3] = {3.5, 2.2, 0.9}, amp[3] = {9.0, 6.0, 4.0}, freq[3] = {10, 20, 40};
        e = base[l] + amp[l] * std::pow(fractalNoise(ls, x * freq[l], 0.5, 5, static_cast<long long>(freq[l])), 1.6);
      } else {
        // Distant skyline: blocks of towers of constant height.
        const int block = static_cast<int>(x * 700 / (l + 1));
        SynthRandom b(ls, static_cast<std::uint64_t>(block));
        e = b.chance(0.55 - 0.15 * l) ? b.uniform(0.4, 2.2 + 2.5 * (kFarLayers - l)) : b.uniform(0.0, 0.5);
      }
      m_far[l][static_cast<std::size_t>(i)] = static_cast<float>(e * M_PI / 180);
    }
  }
  if (style == SynthStyle::Mountain) buildMountain(seed, sLo, sHi);
  else buildCity(seed, sLo, sHi);
  // Bumps: route property, so up and down hit the same ones.
  SynthRandom br(seed, 0xB0B);
  const double mean = isStreetGrid(style) ? 25.0 : 45.0;
  for (double s = 0; s < m_route.length();) {
    s += -std::log(1 - br.uniform()) * mean;
    RoadBump b;
    b.s = s;
    b.strength = (isStreetGrid(style) ? br.uniform(0.002, 0.012) : br.uniform(0.002, 0.008)) * (br.chance(0.1) ? 2.5 : 1.0);
    b.side = br.uniform(-1, 1);
    m_bumps.push_back(b);
  }
}

double SynthWorld::forest(double s) const {
  if (m_forest.empty()) return 0;
  const long long i = std::clamp<long long>(static_cast<long long>(s), 0, static_cast<long long>(m_forest.size()) - 1);
  return m_forest[static_cast<std::size_t>(i)];
}

double SynthWorld::shade(double s) const {
  const double f = forest(s);
  return std::clamp((f - 0.62) / 0.2, 0.0, 1.0);
}

void SynthWorld::farLayerElevations(double azimuth, double (&out)[kFarLayers]) const {
  double x = azimuth / (2 * M_PI);
  x -= std::floor(x);
  const double f = x * kFarSteps;
  const int i = static_cast<int>(f) % kFarSteps, j = (i + 1) % kFarSteps;
  const double t = f - std::floor(f);
  for (int l = 0; l < kFarLayers; ++l) {
    const auto& v = m_far[l];
    out[l] = v[static_cast<std::size_t>(i)] * (1 - t) + v[static_cast<std::size_t>(j)] * t;
  }
}

void SynthWorld::addPanel(const Panel& p) {
  const Eigen::Vector3d c = p.origin + 0.5 * p.u + 0.5 * p.v;
  const int cx = static_cast<int>(std::floor(c.x() / kCell)), cy = static_cast<int>(std::floor(c.y() / kCell));
  m_cells[cellKey(cx, cy)].push_back(static_cast<std::uint32_t>(m_panels.size()));
  m_panels.push_back(p);
}

void SynthWorld::panelsNear(double x, double y, double radius, std::vector<std::uint32_t>& out) const {
  out.clear();
  const double r = radius + 20;  // the largest panel half-width
  const int x0 = static_cast<int>(std::floor((x - r) / kCell)), x1 = static_cast<int>(std::floor((x + r) / kCell));
  const int y0 = static_cast<int>(std::floor((y - r) / kCell)), y1 = static_cast<int>(std::floor((y + r) / kCell));
  for (int cy = y0; cy <= y1; ++cy)
    for (int cx = x0; cx <= x1; ++cx) {
      const auto it = m_cells.find(cellKey(cx, cy));
      if (it != m_cells.end()) out.insert(out.end(), it->second.begin(), it->second.end());
    }
  std::sort(out.begin(), out.end());
}

void SynthWorld::addTree(std::uint64_t seed, const Eigen::Vector2d& at, const Eigen::Vector2d& along, double height, bool conifer) {
  SynthRandom r(seed);
  const double width = height * (conifer ? r.uniform(0.32, 0.45) : r.uniform(0.55, 0.85));
  Panel p;
  p.material = conifer ? PanelMaterial::Conifer : PanelMaterial::Tree;
  p.param = static_cast<float>(conifer ? r.uniform(0.08, 0.2) : r.uniform(0.25, 0.4));
  const double tint = r.uniform(0.75, 1.25);
  setColour(p.colour, tint * r.uniform(0.7, 1.0), tint, tint * r.uniform(0.8, 1.2));
  p.seed = static_cast<std::uint32_t>(r.next());
  if (m_style == SynthStyle::Suburb) {
    // The crown (a spheroid) throws an ellipse stretched away from the sun; the trunk a thin strip to it.
    const Eigen::Vector2d away = -Eigen::Vector2d(m_sun.x(), m_sun.y()).normalized(), across(-away.y(), away.x());
    const double cot = std::hypot(m_sun.x(), m_sun.y()) / m_sun.z();
    const double trunkTop = p.param * height, crownMid = 0.5 * (height + trunkTop), rx = 0.5 * width;
    const double ry = 0.5 * (height - trunkTop);
    const Eigen::Vector2d c = at + away * crownMid * cot;
    const double stretch = std::min(std::sqrt(rx * rx + ry * cot * ry * cot), 60.0);
    std::vector<Eigen::Vector2d> crown;
    for (int k = 0; k < 16; ++k) {
      const double a = 2 * M_PI * k / 16;
      crown.push_back(c + across * rx * std::cos(a) + away * stretch * std::sin(a));
    }
    addShadow(std::move(crown), true);
    const Eigen::Vector2d top = at + away * trunkTop * cot;
    addShadow({at - 0.12 * across, at + 0.12 * across, top + 0.12 * across, top - 0.12 * across}, false);
  }
  const Eigen::Vector2d dirs[2] = {along, Eigen::Vector2d(-along.y(), along.x())};
  for (const auto& d : dirs) {
    p.origin = Eigen::Vector3d(at.x() - 0.5 * width * d.x(), at.y() - 0.5 * width * d.y(), 0);
    p.u = Eigen::Vector3d(width * d.x(), width * d.y(), 0);
    p.v = Eigen::Vector3d(0, 0, height);
    addPanel(p);
    p.seed += 977;
  }
}

void SynthWorld::addBox(const Eigen::Vector2d& c, double heading, double length, double width, double height,
                        PanelMaterial side, PanelMaterial end, const float colour[3], std::uint32_t seed, float param) {
  std::vector<Panel> faces;
  appendBoxPanels(faces, c, heading, length, width, height, side, end, colour, seed, param);
  for (const Panel& p : faces) addPanel(p);
  if (m_style == SynthStyle::Suburb) {
    // A box's shadow: the hull of its footprint and of its roof moved along the sun's rays to the ground.
    const Eigen::Vector2d t(std::cos(heading), std::sin(heading)), n(-t.y(), t.x());
    const Eigen::Vector2d shift = -Eigen::Vector2d(m_sun.x(), m_sun.y()) / m_sun.z() * height;
    const Eigen::Vector2d off = shift.norm() > 150 ? Eigen::Vector2d(shift.normalized() * 150) : shift;
    std::vector<Eigen::Vector2d> pts;
    for (const double a : {-0.5, 0.5})
      for (const double b : {-0.5, 0.5}) {
        const Eigen::Vector2d q = c + a * length * t + b * width * n;
        pts.push_back(q);
        pts.push_back(q + off);
      }
    addShadow(std::move(pts), false);
  }
}

void SynthWorld::addShadow(std::vector<Eigen::Vector2d> points, bool foliage) {
  // Convex hull (monotone chain), counter-clockwise.
  std::sort(points.begin(), points.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Eigen::Vector2d> hull(2 * points.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
    hull[k++] = points[i];
  }
  for (std::size_t i = points.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && cross(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
    hull[k++] = points[i];
  }
  hull.resize(k > 1 ? k - 1 : k);
  GroundShadow g;
  for (const auto& q : hull) g.centre += q;
  g.centre /= static_cast<double>(std::max<std::size_t>(1, hull.size()));
  for (const auto& q : hull) g.radius = std::max(g.radius, (q - g.centre).norm());
  g.outline = std::move(hull);
  g.foliage = foliage;
  m_shadows.push_back(std::move(g));
}

void SynthWorld::addPerson(const Eigen::Vector2d& at, const Eigen::Vector2d& facing, SynthRandom& r) {
  // Two crossed panels, like a tree: a person is seen from the front and from the side.
  const float shirts[6][3] = {{0.55f, 0.2f, 0.1f}, {0.1f, 0.1f, 0.6f}, {0.75f, 0.75f, 0.75f},
                              {0.1f, 0.45f, 0.15f}, {0.1f, 0.5f, 0.75f}, {0.12f, 0.12f, 0.12f}};
  Panel p;
  p.material = PanelMaterial::Person;
  const auto& sc = shirts[r.integer(0, 5)];
  setColour(p.colour, sc[0], sc[1], sc[2]);
  p.seed = static_cast<std::uint32_t>(r.next());
  const double height = r.uniform(1.1, 1.9), width = height * r.uniform(0.26, 0.32);
  p.param = static_cast<float>(r.uniform(0.35, 0.75));  // skin tone
  const Eigen::Vector2d dirs[2] = {Eigen::Vector2d(-facing.y(), facing.x()), facing};
  for (int k = 0; k < 2; ++k) {
    const Eigen::Vector2d d = dirs[k];
    const double w = k == 0 ? width : 0.6 * width;
    p.origin = Eigen::Vector3d(at.x() - 0.5 * w * d.x(), at.y() - 0.5 * w * d.y(), 0);
    p.u = Eigen::Vector3d(w * d.x(), w * d.y(), 0);
    p.v = Eigen::Vector3d(0, 0, height);
    addPanel(p);
  }
  if (m_style == SynthStyle::Suburb) {
    const Eigen::Vector2d away = -Eigen::Vector2d(m_sun.x(), m_sun.y()) / m_sun.z() * height * 0.9;
    const Eigen::Vector2d n = Eigen::Vector2d(-away.y(), away.x()).normalized() * 0.5 * width;
    addShadow({at - n, at + n, at + away - 0.6 * n, at + away + 0.6 * n}, false);
  }
}

bool SynthWorld::nearRoad(double x, double y, double clearance) const {
  RouteCoordinates rc;
  return m_index.locate(x, y, 0, m_route.length(), std::min(clearance, m_index.reach()), rc);
}

void SynthWorld::buildMountain(std::uint64_t seed, double sLo, double sHi) {
  const Route& R = m_route;
  const double L = R.length();
  m_forest.resize(static_cast<std::size_t>(L) + 2);
  const std::uint64_t fs = hashSeed(seed, 0xF0);
  for (std::size_t i = 0; i < m_forest.size(); ++i)
    m_forest[i] = static_cast<float>(std::clamp(fractalNoise(fs, static_cast<double>(i) / 180.0, 0.3, 3) * 1.5 - 0.2, 0.0, 1.0));
  const double edge = m_road.halfAsphalt();
  const double clear = edge + m_road.shoulderWidth + 0.8;
  SynthRandom rng(seed, 0x7EE);
  const double lo = std::max(0.0, sLo), hi = std::min(L, sHi);
  // Trees on both sides, denser and closer in forest; a few far ones for parallax.
  for (int side = -1; side <= 1; side += 2) {
    for (double s = lo; s < hi;) {
      const double f = forest(s);
      const double rate = 0.03 + 0.32 * f * f;
      s += -std::log(1 - rng.uniform()) / rate;
      const bool tunnel = f > 0.62;
      const double off = clear + (tunnel ? rng.uniform(0.3, 4.0) : std::min(60.0, -std::log(1 - rng.uniform()) * 9.0 + 0.5));
      Eigen::Vector2d t;
      const Eigen::Vector2d at = pointAt(R, s, side * off, &t);
      if (nearRoad(at.x(), at.y(), clear)) continue;
      const double h = tunnel ? rng.uniform(10, 20) : rng.uniform(5, 16);
      addTree(rng.next(), at, t, h, rng.chance(0.65));
    }
    for (double s = lo; s < hi;) {
      s += -std::log(1 - rng.uniform()) / 0.08;
      const double off = rng.uniform(45, 160);
      Eigen::Vector2d t;
      const Eigen::Vector2d at = pointAt(R, s, side * off, &t);
      if (nearRoad(at.x(), at.y(), 16)) continue;
      addTree(rng.next(), at, t, rng.uniform(8, 22), rng.chance(0.75));
    }
  }
  // Grass walls and guard rails on bends; the wall on the outside fills the
  // view ahead while turning (the thesis's hard case).
  const auto& pieces = R.pieces();
  std::size_t i = 0;
  while (i < pieces.size()) {
    if (std::abs(pieces[i].curvature) < 1.0 / 90) { ++i; continue; }
    std::size_t j = i;
    while (j < pieces.size() && std::abs(pieces[j].curvature) >= 1.0 / 90 && pieces[j].curvature * pieces[i].curvature > 0) ++j;
    const double b0 = pieces[i].s0 - 12, b1 = pieces[j - 1].s0 + pieces[j - 1].length + 12;
    const int outside = pieces[i].curvature > 0 ? -1 : 1;
    SynthRandom br(seed, 0xBE7D, i);
    if (b1 > lo && b0 < hi) {
      for (int k = 0; k < 2; ++k) {
        const int side = k == 0 ? outside : -outside;
        if (!br.chance(k == 0 ? 0.6 : 0.35)) continue;
        const double off = edge + br.uniform(0.6, 1.4);
        const double height = br.uniform(1.3, 2.6);
        for (double s = b0; s < b1; s += 2.0) {
          const Eigen::Vector2d a = pointAt(R, s, side * off), b = pointAt(R, s + 2.05, side * off);
          Panel p;
          p.material = PanelMaterial::GrassWall;
          const double tint = br.uniform(0.9, 1.1);
          setColour(p.colour, tint, tint, tint);
          p.seed = static_cast<std::uint32_t>(br.next());
          p.origin = Eigen::Vector3d(a.x(), a.y(), 0);
          p.u = Eigen::Vector3d(b.x() - a.x(), b.y() - a.y(), 0);
          p.v = Eigen::Vector3d(0, 0, height * br.uniform(0.85, 1.15));
          addPanel(p);
        }
      }
      if (std::abs(pieces[i].curvature) > 1.0 / 70 || br.chance(0.3)) {
        const double off = edge + 0.45;
        for (double s = b0; s < b1; s += 4.0) {
          const Eigen::Vector2d a = pointAt(R, s, outside * off), b = pointAt(R, s + 4.0, outside * off);
          Panel rail;
          rail.material = PanelMaterial::GuardRail;
          setColour(rail.colour, 0.55, 0.55, 0.55);
          rail.origin = Eigen::Vector3d(a.x(), a.y(), 0.45);
          rail.u = Eigen::Vector3d(b.x() - a.x(), b.y() - a.y(), 0);
          rail.v = Eigen::Vector3d(0, 0, 0.32);
          addPanel(rail);
          Panel post = rail;
          post.material = PanelMaterial::Post;
          setColour(post.colour, 0.35, 0.35, 0.35);
          const Eigen::Vector2d dir = (b - a).normalized();
          post.origin = Eigen::Vector3d(a.x(), a.y(), 0);
          post.u = Eigen::Vector3d(0.12 * dir.x(), 0.12 * dir.y(), 0);
          post.v = Eigen::Vector3d(0, 0, 0.75);
          addPanel(post);
        }
      }
    }
    i = j;
  }
  // Delineator posts every 50 m, rocks, curve signs.
  for (double s = std::ceil(lo / 50) * 50; s < hi; s += 50)
    for (int side = -1; side <= 1; side += 2) {
      Eigen::Vector2d t;
      const Eigen::Vector2d a = pointAt(R, s, side * (edge + 0.7), &t);
      Panel p;
      p.material = PanelMaterial::Post;
      setColour(p.colour, 0.85, 0.85, 0.85);
      p.param = 1;  // reflector band
      p.origin = Eigen::Vector3d(a.x() - 0.05 * t.x(), a.y() - 0.05 * t.y(), 0);
      p.u = Eigen::Vector3d(0.1 * t.x(), 0.1 * t.y(), 0);
      p.v = Eigen::Vector3d(0, 0, 1.0);
      addPanel(p);
    }
  for (double s = lo; s < hi;) {
    s += -std::log(1 - rng.uniform()) * 35;
    const int side = rng.chance(0.5) ? 1 : -1;
    Eigen::Vector2d t;
    const double size = rng.uniform(0.5, 2.2);
    const Eigen::Vector2d a = pointAt(R, s, side * (clear + rng.uniform(0.5, 10)), &t);
    if (nearRoad(a.x(), a.y(), clear)) continue;
    Panel p;
    p.material = PanelMaterial::Rock;
    const double g = rng.uniform(0.25, 0.45);
    setColour(p.colour, g, g * 1.02, g * 1.05);
    p.seed = static_cast<std::uint32_t>(rng.next());
    p.origin = Eigen::Vector3d(a.x() - 0.5 * size * t.x(), a.y() - 0.5 * size * t.y(), 0);
    p.u = Eigen::Vector3d(size * t.x(), size * t.y(), 0);
    p.v = Eigen::Vector3d(0, 0, size * rng.uniform(0.5, 0.9));
    addPanel(p);
  }
  for (double s = lo + 80; s < hi; s += rng.uniform(200, 400)) {
    const int side = rng.chance(0.5) ? 1 : -1;
    Eigen::Vector2d t;
    const Eigen::Vector2d a = pointAt(R, s, side * (edge + 1.2), &t);
    Panel pole;
    pole.material = PanelMaterial::Pole;
    setColour(pole.colour, 0.4, 0.4, 0.42);
    pole.origin = Eigen::Vector3d(a.x(), a.y(), 0);
    pole.u = Eigen::Vector3d(0.08 * t.x(), 0.08 * t.y(), 0);
    pole.v = Eigen::Vector3d(0, 0, 2.6);
    addPanel(pole);
    Panel sign;
    sign.material = PanelMaterial::Sign;
    setColour(sign.colour, 0.05, 0.62, 0.75);  // yellow
    const Eigen::Vector2d n(-t.y(), t.x());
    sign.origin = Eigen::Vector3d(a.x() - 0.4 * n.x(), a.y() - 0.4 * n.y(), 1.9);
    sign.u = Eigen::Vector3d(0.8 * n.x(), 0.8 * n.y(), 0);
    sign.v = Eigen::Vector3d(0, 0, 0.8);
    sign.seed = static_cast<std::uint32_t>(rng.next());
    addPanel(sign);
  }
}

void SynthWorld::buildCity(std::uint64_t seed, double sLo, double sHi) {
  const double B = m_grid.pitch, ha = m_road.halfAsphalt(), sw = m_grid.sidewalk, rc = m_grid.cornerRadius;
  // Blocks and street segments the drive can see.
  std::set<std::pair<int, int>> blocks;
  for (double s = std::max(0.0, sLo); s <= std::min(m_route.length(), sHi); s += 20) {
    const RoutePose p = m_route.at(s);
    const int bx = static_cast<int>(std::floor(p.x / B)), by = static_cast<int>(std::floor(p.y / B));
    const int r = static_cast<int>(std::ceil(kViewDistance / B));
    for (int y = by - r; y <= by + r; ++y)
      for (int x = bx - r; x <= bx + r; ++x) blocks.insert({x, y});
  }
  const float palette[8][3] = {{0.55f, 0.60f, 0.65f}, {0.35f, 0.40f, 0.55f}, {0.30f, 0.33f, 0.36f}, {0.62f, 0.66f, 0.70f},
                               {0.20f, 0.30f, 0.52f}, {0.45f, 0.52f, 0.60f}, {0.50f, 0.45f, 0.40f}, {0.28f, 0.36f, 0.45f}};
  const float carColours[7][3] = {{0.1f, 0.1f, 0.6f}, {0.7f, 0.7f, 0.7f}, {0.08f, 0.08f, 0.08f}, {0.55f, 0.3f, 0.1f},
                                  {0.85f, 0.85f, 0.85f}, {0.2f, 0.35f, 0.2f}, {0.4f, 0.4f, 0.45f}};
  const bool suburb = m_style == SynthStyle::Suburb;
  for (const auto& [bx, by] : blocks) {
    SynthRandom br(seed, 0xB10C, static_cast<std::uint64_t>(bx + 50000) * 100003ULL + static_cast<std::uint64_t>(by + 50000));
    const double x0 = bx * B + ha + sw, x1 = (bx + 1) * B - ha - sw;
    const double y0 = by * B + ha + sw, y1 = (by + 1) * B - ha - sw;
    const double tall = br.uniform(0.3, 1.0);
    // Four frontages: south (facing −y), north, west, east.
    for (int side = 0; side < 4; ++side) {
      const bool horizontal = side < 2;
      const double depth = br.uniform(12, 18) * (suburb ? 0.6 : 1.0);  // the suburb's houses are shallower
      const double from = horizontal ? x0 + 1 : y0 + depth + 2, to = horizontal ? x1 - 1 : y1 - depth - 2;
      const double setback = br.uniform(0.5, 4.0) + (suburb ? 6.0 : 0.0);  // the suburb's front gardens
      for (double a = from; a < to - 6;) {
        if (br.chance(0.12)) { a += br.uniform(6, 16); continue; }  // a gap or a parking lot
        const double w = std::min(to - a, br.uniform(8, 28));
        // The suburb's houses are low (4–10 m), so their shadows fall part-way across the street.
        const double h = (br.uniform(5, 8) + tall * br.uniform(0, 26)) * (suburb ? 0.2 : 1.0) + (suburb ? 3.0 : 0.0);
        float col[3];
        const auto& pc = palette[br.integer(0, 7)];
        const double v = br.uniform(0.8, 1.2);
        setColour(col, pc[0] * v, pc[1] * v, pc[2] * v);
        Eigen::Vector2d c;
        double heading;
        if (side == 0) { c = {a + 0.5 * w, y0 + setback + 0.5 * depth}; heading = 0; }
        else if (side == 1) { c = {a + 0.5 * w, y1 - setback - 0.5 * depth}; heading = 0; }
        else if (side == 2) { c = {x0 + setback + 0.5 * depth, a + 0.5 * w}; heading = M_PI / 2; }
        else { c = {x1 - setback - 0.5 * depth, a + 0.5 * w}; heading = M_PI / 2; }
        addBox(c, heading, w, depth, h, PanelMaterial::Facade, PanelMaterial::Facade, col,
               static_cast<std::uint32_t>(br.next()), static_cast<float>(br.uniform(2.9, 3.6)));
        a += w + (br.chance(0.5) ? 0 : br.uniform(0.5, 3));
      }
    }
    // Street furniture on this block's south and west streets (each street
    // segment belongs to exactly one block, so nothing is made twice).
    for (int st = 0; st < 2; ++st) {
      SynthRandom sr(seed, 0x57EE7 + st, static_cast<std::uint64_t>(bx + 50000) * 100003ULL + static_cast<std::uint64_t>(by + 50000));
      // Street along x at y = by·B (st 0) or along y at x = bx·B (st 1); 'along' runs over the segment.
      auto world = [&](double along, double lateral) {
        return st == 0 ? Eigen::Vector2d(bx * B + along, by * B + lateral) : Eigen::Vector2d(bx * B + lateral, by * B + along);
      };
      const double heading = st == 0 ? 0 : M_PI / 2;
      const Eigen::Vector2d t = st == 0 ? Eigen::Vector2d(1, 0) : Eigen::Vector2d(0, 1);
      const double a0 = ha + rc + 4, a1 = B - ha - rc - 4;
      const bool trees = sr.chance(0.55);
      for (int side = -1; side <= 1; side += 2) {
        if (trees)
          for (double a = a0 + sr.uniform(0, 5); a < a1; a += sr.uniform(8, 13))
            addTree(sr.next(), world(a, side * (ha + sw - 1.1)), t, sr.uniform(5, 10), false);
        for (double a = a0 + sr.uniform(0, 10); a < a1; a += 30) {
          const Eigen::Vector2d p = world(a, side * (ha + 0.5));
          Panel pole;
          pole.material = PanelMaterial::Pole;
          setColour(pole.colour, 0.25, 0.27, 0.28);
          pole.origin = Eigen::Vector3d(p.x() - 0.09 * t.x(), p.y() - 0.09 * t.y(), 0);
          pole.u = Eigen::Vector3d(0.18 * t.x(), 0.18 * t.y(), 0);
          pole.v = Eigen::Vector3d(0, 0, 7.5);
          addPanel(pole);
          const Eigen::Vector2d n(-t.y(), t.x());
          pole.origin = Eigen::Vector3d(p.x() - 0.09 * n.x(), p.y() - 0.09 * n.y(), 0);
          pole.u = Eigen::Vector3d(0.18 * n.x(), 0.18 * n.y(), 0);
          addPanel(pole);
        }
        // Parked cars in the parking strip.
        const double lateral = side * (m_road.travelHalfWidth() + 0.5 * m_road.parkingWidth);
        for (double a = a0; a < a1 - 5; a += 6.2) {
          if (!sr.chance(0.55)) continue;
          const auto& cc = carColours[sr.integer(0, 6)];
          float col[3];
          setColour(col, cc[0], cc[1], cc[2]);
          double protrude = 0;
          if (suburb) {
            // Parked carelessly: a third of the suburb's cars stick up to 0.6 m into the travel lane
            // (from their own stream, so the city's draws stay as they were).
            SynthRandom pr(seed, 0xCA2B, static_cast<std::uint64_t>(a * 16) * 7919ULL + static_cast<std::uint64_t>(side + 1 + 3 * st) +
                                             static_cast<std::uint64_t>(bx + 50000) * 100003ULL * 31ULL + static_cast<std::uint64_t>(by + 50000) * 613ULL);
            if (pr.chance(0.35)) protrude = side * pr.uniform(0.25, 0.6);
          }
          // One expression as before: the order its arguments draw in is the city's.
          addBox(world(a + 3, lateral + sr.uniform(-0.15, 0.15) - protrude), heading + (side > 0 ? M_PI : 0), sr.uniform(4.2, 4.8),
                 1.8, sr.uniform(1.4, 1.6), PanelMaterial::CarBody, PanelMaterial::CarFront, col,
                 static_cast<std::uint32_t>(sr.next()), 0);
        }
        if (suburb) {
          // Pedestrians: most on the sidewalk, some between the parked cars, some stepping onto the lane's edge.
          SynthRandom pr(seed, 0x9ED + static_cast<std::uint64_t>(st * 2 + (side + 1) / 2),
                         static_cast<std::uint64_t>(bx + 50000) * 100003ULL + static_cast<std::uint64_t>(by + 50000));
          const double th = m_road.travelHalfWidth();
          for (double a = a0 + pr.uniform(0, 12); a < a1; a += pr.uniform(4, 20)) {
            const double where = pr.uniform();
            const double lat = where < 0.55 ? ha + pr.uniform(0.3, 2.8) : where < 0.8 ? th + pr.uniform(0.3, 1.9) : th - pr.uniform(0.05, 0.5);
            addPerson(world(a, side * lat), t, pr);
          }
        }
      }
    }
  }
}

RayHit SynthWorld::castRay(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir) const {
  RayHit hit;
  hit.direction = dir.normalized();
  double best = std::numeric_limits<double>::infinity();
  if (dir.z() < -1e-12) {
    const double lambda = -origin.z() / dir.z();
    if (lambda * dir.norm() < kGroundRange) {
      best = lambda;
      hit.kind = RayHit::Ground;
    }
  }
  std::vector<std::uint32_t> near;
  panelsNear(origin.x(), origin.y(), kViewDistance, near);
  for (const std::uint32_t i : near) {
    const Panel& p = m_panels[i];
    const Eigen::Vector3d n = p.u.cross(p.v);
    const double den = n.dot(dir);
    if (std::abs(den) < 1e-12) continue;
    const double lambda = n.dot(p.origin - origin) / den;
    if (lambda <= 0.05 || lambda >= best) continue;
    const Eigen::Vector3d q = origin + lambda * dir - p.origin;
    const double a = q.dot(p.u) / p.u.squaredNorm(), b = q.dot(p.v) / p.v.squaredNorm();
    if (!panelCovers(p, m_textures, a, b)) continue;
    best = lambda;
    hit.kind = RayHit::Object;
  }
  if (hit.kind != RayHit::Sky) {
    hit.point = origin + best * dir;
    hit.distance = best * dir.norm();
  }
  return hit;
}

}  // namespace digihead
