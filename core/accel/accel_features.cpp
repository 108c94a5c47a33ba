#include "accel/accel_features.h"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

namespace digihead {

namespace {

// Reads "(back B, length L)" or "back B, length L" at s[pos...]; advances pos.
bool readWindow(const std::string& s, std::size_t& pos, bool parenthesised, AccelWindow& w) {
  int consumed = 0;
  const char* fmt = parenthesised ? "(back %d, length %d)%n" : "back %d, length %d%n";
  if (std::sscanf(s.c_str() + pos, fmt, &w.back, &w.length, &consumed) != 2 || consumed == 0) return false;
  pos += static_cast<std::size_t>(consumed);
  return true;
}

void skipSpaces(const std::string& s, std::size_t& pos) {
  while (pos < s.size() && s[pos] == ' ') ++pos;
}

bool readDivisor(const std::string& s, std::size_t& pos, double& d) {
  skipSpaces(s, pos);
  if (pos >= s.size() || s[pos] != '/') return false;
  ++pos;
  int consumed = 0;
  int v = 0;
  if (std::sscanf(s.c_str() + pos, "%d%n", &v, &consumed) != 1 || v == 0) return false;
  pos += static_cast<std::size_t>(consumed);
  d = v;
  return true;
}

}  // namespace

const std::vector<std::string>& AccelFeatures::thesisFeatureNames() {
  static const std::vector<std::string> kNames = {
    "back 45, length 45",
    "back 10, length 5",
    "back 15, length 5",
    "(back 5, length 5) squared",
    "(back 10, length 5) squared",
    "(back 15, length 5) squared",
    "(back 5, length 5) cubed",
    "(back 10, length 5) cubed",
    "(back 15, length 5) cubed",
    "back 20, length 20",
    "back 25, length 25",
    "back 30, length 30",
    "back 15, length 13",
    "back 20, length 10",
    "back 30, length 15",
    "(back 45, length 45) /5",
    "(back 10, length 5) /10",
    "back 48, length 48",
    "back 43, length 43",
    "back 17, length 17",
    "back 12, length 12",
    "back 12, length 7",
    "back 15, length 10",
    "back 46, length 46",
    "back 48, length 44",
    "(back 20, length 20)/20 - (back 10, length 10)/10",
    "(back 30, length 30)/30 - (back 20, length 20)/20",
    "(back 30, length 30)/30 - (back 10, length 10)/10",
    "(back 35, length 15)/15 - (back 25, length 5)/5",
    "(back 15, length 15)/15 - (back 10, length 10)/10",
    "(back 25, length 25)/25 - (back 20, length 20)/20",
    "(back 25, length 25)/25 - (back 15, length 15)/15",
    "(back 25, length 25)/25 - (back 10, length 10)/10",
    "(back 45, length 25)/25 - (back 25, length 5)/5",
    "(back 15, length 10)/10 - (back 10, length 5)/5",
    "(back 20, length 15)/15 - (back 15, length 10)/10",
    "(back 20, length 10)/10 - (back 15, length 5)/5",
    "back 20, length 5",
    "back 18, length 5",
    "back 15, length 15",
    "back 18, length 18",
    "back 14, length 14",
    "(back 15, length 15) squared",
    "back 42, length 42",
    "back 44, length 44",
    "back 25, length 10",
    "back 22, length 22",
    "(back 8, length 8) squared",
    "(back 12, length 12) squared",
    "(back 20, length 10) squared",
    "(back 4, length 4) squared",
    "(back 10, length 8) squared",
    "(back 15, length 10) squared",
    "(back 20, length 5) squared",
    "back 30, length 25",
    "back 50, length 50",
    "back 40, length 40",
    "back 10, length 10",
    "(back 30, length 25) squared",
    "(back 20, length 20) squared",
    "(back 30, length 30) squared",
    "(back 30, length 20)/20 - (back 25, length 15)/15",
    "(back 30, length 15)/15 - (back 25, length 10)/10",
    "(back 30, length 20)/20 - (back 20, length 10)/10",
    "(back 50, length 50)/50 - (back 25, length 25)/25",
    "(back 50, length 50)/50 - (back 25, length 20)/20",
    "(back 50, length 25)/25 - (back 25, length 25)/25",
    "(back 40, length 20)/20 - (back 20, length 20)/20",
    "(back 50, length 10)/10 - (back 40, length 40)/40",
    "(back 50, length 30)/30 - (back 30, length 30)/30",
    "(back 50, length 40)/40 - (back 40, length 40)/40",
    "(back 50, length 20)/20 - (back 20, length 20)/20",
    "(back 40, length 30)/30 - (back 30, length 30)/30",
    "(back 30, length 20)/20 - (back 20, length 20)/20",
  };
  return kNames;
}

const std::vector<std::string>& AccelFeatures::wideFeatureNames() {
  static const std::vector<std::string> kNames = {
    "back 100, length 50",
    "back 200, length 200",
    "back 100, length 100",
    "back 150, length 50",
    "(back 200, length 100)/100 - (back 100, length 100)/100",
    "(back 100, length 100)/100 - (back 50, length 50)/50",
  };
  return kNames;
}

AccelFeatureDef AccelFeatureDef::parse(const std::string& text) {
  AccelFeatureDef d;
  d.name = text;
  std::size_t pos = 0;
  const auto fail = [&](const std::string& why) {
    return std::invalid_argument("accelerometer feature '" + text + "': " + why);
  };
  if (readWindow(text, pos, false, d.a)) {
    d.kind = Kind::Sum;
  } else if (readWindow(text, pos, true, d.a)) {
    skipSpaces(text, pos);
    const std::string rest = text.substr(pos);
    if (rest == "squared") {
      d.kind = Kind::Squared;
      pos = text.size();
    } else if (rest == "cubed") {
      d.kind = Kind::Cubed;
      pos = text.size();
    } else if (readDivisor(text, pos, d.divA)) {
      skipSpaces(text, pos);
      if (pos == text.size()) {
        d.kind = Kind::Divided;
      } else {
        if (text[pos] != '-') throw fail("expected '-' after the first mean");
        ++pos;
        skipSpaces(text, pos);
        if (!readWindow(text, pos, true, d.b) || !readDivisor(text, pos, d.divB)) throw fail("bad second mean");
        d.kind = Kind::DifferenceOfMeans;
      }
    } else {
      throw fail("expected 'squared', 'cubed' or '/N' after the window");
    }
  } else {
    throw fail("expected 'back B, length L'");
  }
  if (pos != text.size()) throw fail("unexpected text after the feature");
  for (const AccelWindow* w : {&d.a, &d.b}) {
    if (w == &d.b && d.kind != Kind::DifferenceOfMeans) continue;
    if (w->length < 1 || w->length > w->back) throw fail("a window needs 1 <= length <= back");
  }
  return d;
}

double AccelFeatureDef::combine(double sumA, double sumB) const {
  switch (kind) {
    case Kind::Sum: return sumA;
    case Kind::Squared: return sumA * sumA;
    case Kind::Cubed: return sumA * sumA * sumA;
    case Kind::Divided: return sumA / divA;
    case Kind::DifferenceOfMeans: return sumA / divA - sumB / divB;
  }
  return sumA;
}

AccelFeatures::AccelFeatures(Options o) : m_o(o) {
  std::vector<std::string> texts = thesisFeatureNames();
  if (o.wide) texts.insert(texts.end(), wideFeatureNames().begin(), wideFeatureNames().end());
  const auto windowIndex = [this](AccelWindow w) {
    const auto it = std::find(m_windows.begin(), m_windows.end(), w);
    if (it != m_windows.end()) return static_cast<int>(it - m_windows.begin());
    m_windows.push_back(w);
    return static_cast<int>(m_windows.size() - 1);
  };
  for (const std::string& t : texts) {
    AccelFeatureDef d = AccelFeatureDef::parse(t);
    m_windowA.push_back(windowIndex(d.a));
    m_windowB.push_back(d.kind == AccelFeatureDef::Kind::DifferenceOfMeans ? windowIndex(d.b) : m_windowA.back());
    m_maxBack = std::max(m_maxBack, d.reach());
    m_defs.push_back(std::move(d));
  }
  if (m_windows.size() > kMaxWindows) throw std::invalid_argument("AccelFeatures: too many distinct windows");
}

std::vector<std::string> AccelFeatures::names() const {
  std::vector<std::string> n;
  n.reserve(m_defs.size());
  for (const auto& d : m_defs) n.push_back(d.name);
  return n;
}

void AccelFeatures::compute(const Tids& tids, std::int64_t t, std::span<double> out) const {
  // Distinct windows first (Figure 19 reuses many), then the combinations.
  double sums[kMaxWindows];
  for (std::size_t w = 0; w < m_windows.size(); ++w) {
    const std::int64_t j = t - m_windows[w].back + 1;
    sums[w] = tids.sum(j, j + m_windows[w].length - 1);
  }
  for (std::size_t f = 0; f < m_defs.size(); ++f)
    out[f] = m_defs[f].combine(sums[m_windowA[f]], sums[m_windowB[f]]);
}

}  // namespace digihead
