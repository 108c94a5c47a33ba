#pragma once

#include <cstdint>
#include <utility>
#include <vector>

namespace digihead {

/// Cross-section of the road the route follows (metres). Lateral offsets `d`
/// are measured from the route's centre line, positive to the LEFT of the
/// route's own direction (increasing s). Traffic keeps right.
struct RoadProfile {
  double laneWidth = 3.3;
  int lanesPerDirection = 1;
  double parkingWidth = 0;   ///< parking strip beyond the outer lane (city)
  double edgeMargin = 0.35;  ///< asphalt beyond the edge line
  double shoulderWidth = 1;  ///< gravel beyond the asphalt (mountain)

  double travelHalfWidth() const { return lanesPerDirection * laneWidth; }
  double halfAsphalt() const { return travelHalfWidth() + parkingWidth + edgeMargin; }
  /// The lane the vehicle drives in (the outer travel lane on its right), as
  /// [lo, hi] in d: forward it is on the right of the centre line (d < 0).
  void ownLane(bool reverse, double& lo, double& hi) const {
    const double t = travelHalfWidth();
    if (reverse) { lo = t - laneWidth; hi = t; }
    else { lo = -t; hi = -t + laneWidth; }
  }
  double ownLaneCentre(bool reverse) const { return (reverse ? 1 : -1) * (travelHalfWidth() - 0.5 * laneWidth); }
};

/// The city's street grid: streets along x = i·pitch and y = j·pitch.
struct CityGrid {
  double pitch = 110;        ///< distance between parallel street centre lines
  double sidewalk = 3.5;     ///< sidewalk width beyond the curb
  double cornerRadius = 5;   ///< curb rounding at intersections
  double turnChance = 0.38;  ///< share of intersections where the route turns
};

/// A piece of constant curvature (a straight line when curvature is 0).
struct RoutePiece {
  double s0 = 0, length = 0;
  double x0 = 0, y0 = 0, heading0 = 0;  ///< start point, heading (rad, CCW from +x)
  double curvature = 0;                 ///< 1/m, positive = turning left
  // Cached for projections: cos/sin of heading0 and, for arcs, the centre.
  double cosH = 1, sinH = 0, centreX = 0, centreY = 0;
  double endRadialX = 0, endRadialY = 0;  ///< arcs: unit vector from the centre to the end point
};

struct RoutePose {
  double x = 0, y = 0, heading = 0, curvature = 0;
};

/// An intersection the city route passes (s along the route).
struct RouteIntersection {
  double sBegin = 0, sEnd = 0;  ///< where the turn arc (or the crossing) begins and ends
  int turn = 0;                 ///< +1 left, −1 right, 0 straight (in the route's direction)
  bool stop = false;            ///< the vehicle stops before entering
  double dwellSeconds = 0;
};

/// The centre line of the road a drive follows: tangent-continuous lines and
/// arcs (transition curves are approximated by short arcs of stepped
/// curvature), generated from the route seed. Generation is sequential, so a
/// longer route with the same seed begins with the shorter one.
class Route {
 public:
  static Route city(std::uint64_t seed, double minLength, const CityGrid& grid, const RoadProfile& road);
  static Route mountain(std::uint64_t seed, double minLength);
  /// A route from (length, curvature) pieces starting at the origin heading
  /// east (+x): for tests and hand-made scenes.
  static Route fromPieces(const std::vector<std::pair<double, double>>& lengthCurvature);

  double length() const { return m_length; }
  RoutePose at(double s) const;
  const std::vector<RoutePiece>& pieces() const { return m_pieces; }
  const std::vector<RouteIntersection>& intersections() const { return m_intersections; }

  /// Foot of the perpendicular from (x, y) on `piece`: s along the route and
  /// signed lateral offset d (left positive). False if the foot lies outside the piece.
  static bool projectOnPiece(const RoutePiece& piece, double x, double y, double& s, double& d);

 private:
  void append(double length, double curvature);
  void finalise();
  std::vector<RoutePiece> m_pieces;
  std::vector<RouteIntersection> m_intersections;
  double m_length = 0;
};

}  // namespace digihead
