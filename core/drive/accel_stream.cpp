#include "drive/accel_stream.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "common/error.h"
#include "drive/atomic_file.h"
#include "drive/csv_table.h"
#include "drive/number_format.h"

namespace digihead {

std::size_t PerFrameAccel::covered() const {
  std::size_t n = 0;
  for (double v : lateral) n += std::isnan(v) ? 0 : 1;
  return n;
}

std::size_t PerFrameAccel::withOwnSample() const {
  std::size_t n = 0;
  for (int c : samplesOnFrame) n += c > 0 ? 1 : 0;
  return n;
}

AccelStream AccelStream::read(const std::filesystem::path& path) {
  const CsvTable t = CsvTable::read(path);
  const int cFrame = t.requireColumn("frame");
  const int cLat = t.requireColumn("lateral");
  AccelStream s;
  std::vector<int> extraIdx;
  for (std::size_t c = 0; c < t.header().size(); ++c) {
    if (static_cast<int>(c) == cFrame || static_cast<int>(c) == cLat) continue;
    s.m_extraColumns.push_back(t.header()[c]);
    extraIdx.push_back(static_cast<int>(c));
  }
  s.m_samples.reserve(t.rowCount());
  for (std::size_t r = 0; r < t.rowCount(); ++r) {
    AccelSample a;
    const long long f = t.integer(r, cFrame);
    if (f < 0 || f > std::numeric_limits<int>::max())
      throw InputError(t.name(), "line " + std::to_string(t.lineOf(r)) + ", column 'frame'", "frame number out of range");
    a.frame = static_cast<int>(f);
    a.lateral = t.number(r, cLat);
    for (int c : extraIdx) a.extras.push_back(t.number(r, c));
    if (!s.m_samples.empty() && a.frame < s.m_samples.back().frame)
      throw InputError(t.name(), "line " + std::to_string(t.lineOf(r)),
                       "frame " + std::to_string(a.frame) + " comes after frame " + std::to_string(s.m_samples.back().frame) +
                           " (frame numbers must not decrease)");
    s.m_samples.push_back(std::move(a));
  }
  return s;
}

void AccelStream::write(const std::filesystem::path& path) const {
  std::string out = "frame,lateral";
  for (const auto& c : m_extraColumns) out += "," + c;
  out += "\n";
  out.reserve(m_samples.size() * 24);
  for (const auto& a : m_samples) {
    out += std::to_string(a.frame);
    out += ',';
    out += formatNumber(a.lateral);
    for (double e : a.extras) {
      out += ',';
      out += formatNumber(e);
    }
    out += '\n';
  }
  writeFileAtomically(path, out);
}

void AccelStream::append(AccelSample s) {
  if (!m_samples.empty() && s.frame < m_samples.back().frame)
    throw std::invalid_argument("AccelStream::append: frame numbers must not decrease");
  if (s.extras.size() != m_extraColumns.size()) throw std::invalid_argument("AccelStream::append: extras do not match columns");
  m_samples.push_back(std::move(s));
}

PerFrameAccel AccelStream::perFrame(int first, int last) const {
  PerFrameAccel p;
  p.firstFrame = first;
  const std::size_t n = last >= first ? static_cast<std::size_t>(last - first + 1) : 0;
  p.lateral.assign(n, std::numeric_limits<double>::quiet_NaN());
  p.samplesOnFrame.assign(n, 0);
  double current = std::numeric_limits<double>::quiet_NaN();
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const int frame = first + static_cast<int>(i);
    // Consume every sample recorded at or before this frame; the last one wins.
    while (k < m_samples.size() && m_samples[k].frame <= frame) {
      current = m_samples[k].lateral;
      if (m_samples[k].frame == frame) ++p.samplesOnFrame[i];
      ++k;
    }
    p.lateral[i] = current;
  }
  return p;
}

}  // namespace digihead
