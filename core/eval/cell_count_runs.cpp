#include "eval/cell_count_runs.h"

#include <algorithm>
#include <limits>

namespace digihead {

CellCountRuns::CellCountRuns(const std::uint16_t* safe, const std::uint16_t* unsafe, std::size_t cells) {
  auto r = std::make_shared<Runs>();
  r->cells = cells;
  const bool narrow = std::all_of(safe, safe + cells, [](std::uint16_t v) { return v <= 255; }) &&
                      std::all_of(unsafe, unsafe + cells, [](std::uint16_t v) { return v <= 255; });
  std::uint16_t lastSafe = 0, lastUnsafe = 0;
  for (std::size_t i = 0; i < cells; ++i) {
    r->totalSafe += safe[i];
    r->totalUnsafe += unsafe[i];
    if (!r->lengths.empty() && lastSafe == safe[i] && lastUnsafe == unsafe[i] &&
        r->lengths.back() < std::numeric_limits<std::uint16_t>::max()) {
      ++r->lengths.back();
      continue;
    }
    r->lengths.push_back(1);
    lastSafe = safe[i];
    lastUnsafe = unsafe[i];
    if (narrow) {
      r->narrow.push_back(static_cast<std::uint8_t>(safe[i]));
      r->narrow.push_back(static_cast<std::uint8_t>(unsafe[i]));
    } else {
      r->wide.push_back(safe[i]);
      r->wide.push_back(unsafe[i]);
    }
  }
  r->lengths.shrink_to_fit();
  r->narrow.shrink_to_fit();
  r->wide.shrink_to_fit();
  m_runs = std::move(r);
}

std::size_t CellCountRuns::cells() const { return m_runs ? m_runs->cells : 0; }

std::size_t CellCountRuns::runs() const { return m_runs ? m_runs->lengths.size() : 0; }

void CellCountRuns::addTo(std::size_t begin, std::size_t end, std::uint64_t* safe, std::uint64_t* unsafe) const {
  if (!m_runs || begin >= end) return;
  const Runs& r = *m_runs;
  const bool narrow = !r.narrow.empty();
  std::size_t runStart = 0;
  for (std::size_t k = 0; k < r.lengths.size() && runStart < end; ++k) {
    const std::size_t runEnd = runStart + r.lengths[k];
    if (runEnd > begin) {
      const std::uint64_t s = narrow ? r.narrow[2 * k] : r.wide[2 * k];
      const std::uint64_t u = narrow ? r.narrow[2 * k + 1] : r.wide[2 * k + 1];
      if (s != 0 || u != 0)
        for (std::size_t i = std::max(runStart, begin); i < std::min(runEnd, end); ++i) {
          safe[i - begin] += s;
          unsafe[i - begin] += u;
        }
    }
    runStart = runEnd;
  }
}

std::uint64_t CellCountRuns::totalSafe() const { return m_runs ? m_runs->totalSafe : 0; }

std::uint64_t CellCountRuns::totalUnsafe() const { return m_runs ? m_runs->totalUnsafe : 0; }

std::size_t CellCountRuns::bytes() const {
  if (!m_runs) return 0;
  return sizeof(Runs) + m_runs->lengths.capacity() * sizeof(std::uint16_t) + m_runs->narrow.capacity() +
         m_runs->wide.capacity() * sizeof(std::uint16_t);
}

}  // namespace digihead
