#pragma once

#include <cstdint>
#include <vector>

#include "synth/route.h"

namespace digihead {

/// Where a ground point lies relative to the route.
struct RouteCoordinates {
  double s = 0;  ///< metres along the route
  double d = 0;  ///< metres left of the centre line (in the route's direction)
};

/// A uniform grid over the route listing, per cell, the route pieces that pass
/// within `reach` metres, so that the renderer can find a ground point's
/// (s, d) with a handful of closed-form projections instead of a search.
class RouteIndex {
 public:
  RouteIndex() = default;
  RouteIndex(const Route& route, double reach, double cellSize = 8);

  /// The nearest projection of world point (x, y) onto a piece overlapping
  /// [sMin, sMax], with |d| ≤ maxAbsD (≤ reach). False if there is none.
  bool locate(double x, double y, double sMin, double sMax, double maxAbsD, RouteCoordinates& out) const;

  double reach() const { return m_reach; }

 private:
  const Route* m_route = nullptr;
  double m_reach = 0, m_cell = 8;
  double m_x0 = 0, m_y0 = 0;
  int m_nx = 0, m_ny = 0;
  std::vector<std::uint32_t> m_start;  // CSR offsets, m_nx·m_ny + 1
  std::vector<std::uint32_t> m_items;  // piece indices
};

}  // namespace digihead
