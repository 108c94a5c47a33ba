#include "accel/tids.h"

#include <stdexcept>
#include <string>

namespace digihead {

namespace {

// Knuth's error-free two-sum: s + e == a + b exactly.
void twoSum(double a, double b, double& s, double& e) {
  s = a + b;
  const double bb = s - a;
  e = (a - (s - bb)) + (b - bb);
}

}  // namespace

Tids::Tids(int blockSize) : m_n(blockSize) {
  if (blockSize < 1) throw std::invalid_argument("Tids: block size must be at least 1, got " + std::to_string(blockSize));
}

void Tids::append(double x) {
  const std::size_t a = m_entries.size();
  const bool startsBlock = a % static_cast<std::size_t>(m_n) == 0;
  m_entries.push_back(startsBlock ? x : m_entries.back() + x);
  if ((a + 1) % static_cast<std::size_t>(m_n) == 0) {
    // Block complete: extend the double-double prefix of block totals.
    double s = 0, e = 0;
    twoSum(m_prefixHi.back(), m_entries.back(), s, e);
    const double lo = m_prefixLo.back() + e;
    double hi2 = 0, lo2 = 0;
    twoSum(s, lo, hi2, lo2);
    m_prefixHi.push_back(hi2);
    m_prefixLo.push_back(lo2);
  }
}

void Tids::append(std::span<const double> xs) {
  reserve(m_entries.size() + xs.size());
  for (double x : xs) append(x);
}

void Tids::reserve(std::size_t n) {
  m_entries.reserve(n);
  m_prefixHi.reserve(n / static_cast<std::size_t>(m_n) + 1);
  m_prefixLo.reserve(n / static_cast<std::size_t>(m_n) + 1);
}

void Tids::clear() {
  m_entries.clear();
  m_prefixHi.assign(1, 0.0);
  m_prefixLo.assign(1, 0.0);
}

double Tids::sumChecked(std::int64_t j, std::int64_t a) const {
  if (j < 0 || a < j || a >= size())
    throw std::out_of_range("Tids::sum: window [" + std::to_string(j) + ", " + std::to_string(a) +
                            "] is not inside [0, " + std::to_string(size() - 1) + "]");
  return sum(j, a);
}

double Tids::sumAcrossBlocks(std::int64_t bj, std::int64_t ba, std::int64_t a, double before) const {
  // Whole blocks bj … ba−1 = P_ba − P_bj, formed in double-double before rounding.
  const auto ia = static_cast<std::size_t>(ba), ij = static_cast<std::size_t>(bj);
  double s = 0, e = 0;
  twoSum(m_prefixHi[ia], -m_prefixHi[ij], s, e);
  const double blocks = s + (e + (m_prefixLo[ia] - m_prefixLo[ij]));
  return m_entries[static_cast<std::size_t>(a)] + blocks - before;
}

}  // namespace digihead
