#include "synth/route_index.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace digihead {

RouteIndex::RouteIndex(const Route& route, double reach, double cellSize) : m_route(&route), m_reach(reach), m_cell(cellSize) {
  double xmin = std::numeric_limits<double>::max(), ymin = xmin, xmax = -xmin, ymax = -xmin;
  for (double s = 0; s <= route.length(); s += 2) {
    const RoutePose p = route.at(s);
    xmin = std::min(xmin, p.x); xmax = std::max(xmax, p.x);
    ymin = std::min(ymin, p.y); ymax = std::max(ymax, p.y);
  }
  const double margin = reach + 2 * cellSize;
  m_x0 = xmin - margin;
  m_y0 = ymin - margin;
  m_nx = static_cast<int>(std::ceil((xmax - xmin + 2 * margin) / cellSize)) + 1;
  m_ny = static_cast<int>(std::ceil((ymax - ymin + 2 * margin) / cellSize)) + 1;
  std::vector<std::vector<std::uint32_t>> cells(static_cast<std::size_t>(m_nx) * m_ny);
  const auto& pieces = route.pieces();
  const int r = static_cast<int>(std::ceil((reach + 2) / cellSize));
  for (std::uint32_t i = 0; i < pieces.size(); ++i) {
    const RoutePiece& pc = pieces[i];
    const int steps = std::max(1, static_cast<int>(std::ceil(pc.length / 2)));
    for (int k = 0; k <= steps; ++k) {
      const RoutePose p = route.at(pc.s0 + pc.length * k / steps);
      const int cx = static_cast<int>((p.x - m_x0) / cellSize), cy = static_cast<int>((p.y - m_y0) / cellSize);
      for (int y = std::max(0, cy - r); y <= std::min(m_ny - 1, cy + r); ++y)
        for (int x = std::max(0, cx - r); x <= std::min(m_nx - 1, cx + r); ++x) {
          auto& list = cells[static_cast<std::size_t>(y) * m_nx + x];
          if (list.empty() || list.back() != i) list.push_back(i);
        }
    }
  }
  m_start.resize(cells.size() + 1);
  std::size_t total = 0;
  for (std::size_t c = 0; c < cells.size(); ++c) {
    m_start[c] = static_cast<std::uint32_t>(total);
    total += cells[c].size();
  }
  m_start[cells.size()] = static_cast<std::uint32_t>(total);
  m_items.reserve(total);
  for (const auto& c : cells) m_items.insert(m_items.end(), c.begin(), c.end());
}

bool RouteIndex::locate(double x, double y, double sMin, double sMax, double maxAbsD, RouteCoordinates& out) const {
  if (!m_route) return false;
  const int cx = static_cast<int>(std::floor((x - m_x0) / m_cell)), cy = static_cast<int>(std::floor((y - m_y0) / m_cell));
  if (cx < 0 || cy < 0 || cx >= m_nx || cy >= m_ny) return false;
  const std::size_t c = static_cast<std::size_t>(cy) * m_nx + cx;
  const auto& pieces = m_route->pieces();
  bool found = false;
  double best = maxAbsD;
  for (std::uint32_t k = m_start[c]; k < m_start[c + 1]; ++k) {
    const RoutePiece& p = pieces[m_items[k]];
    if (p.s0 > sMax || p.s0 + p.length < sMin) continue;
    double s, d;
    if (!Route::projectOnPiece(p, x, y, s, d)) continue;
    if (s < sMin || s > sMax || std::abs(d) > best) continue;
    best = std::abs(d);
    out.s = s;
    out.d = d;
    found = true;
  }
  return found;
}

}  // namespace digihead
