#include "record/accel_line.h"

#include <charconv>
#include <cmath>
#include <vector>

namespace digihead {
namespace {

bool isSeparator(char c) { return c == ',' || c == ';' || c == '\t' || c == ' '; }

bool parseNumber(std::string_view s, double& v) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && p == s.data() + s.size() && std::isfinite(v);
}

}  // namespace

AccelLineKind parseAccelLine(std::string_view line, AccelLine& out) {
  while (!line.empty() && (line.back() == '\r' || line.back() == '\n' || line.back() == ' ' || line.back() == '\t'))
    line.remove_suffix(1);
  while (!line.empty() && (line.front() == ' ' || line.front() == '\t')) line.remove_prefix(1);
  if (line.empty() || line.front() == '#') return AccelLineKind::Ignored;

  bool timed = false;
  if (line.front() == '@') {
    timed = true;
    line.remove_prefix(1);
  }
  double values[4];
  int n = 0;
  std::size_t i = 0;
  while (i < line.size()) {
    // Runs of spaces count as one separator; any other separator ends a field.
    std::size_t j = i;
    while (j < line.size() && !isSeparator(line[j])) ++j;
    if (n == 4 || !parseNumber(line.substr(i, j - i), values[n])) return AccelLineKind::Malformed;
    ++n;
    if (j < line.size() && line[j] == ' ') {
      while (j < line.size() && line[j] == ' ') ++j;
      if (j < line.size() && isSeparator(line[j])) ++j;
      while (j < line.size() && line[j] == ' ') ++j;
      i = j;
    } else {
      i = j + 1;
      while (i < line.size() && line[i] == ' ') ++i;
      if (j < line.size() && i >= line.size()) return AccelLineKind::Malformed;  // trailing separator
    }
  }
  const int first = timed ? 1 : 0;
  const int readings = n - first;
  if (readings < 1 || readings > 2) return AccelLineKind::Malformed;
  out = AccelLine{};
  if (timed) out.deviceMs = values[0];
  out.lateral = values[first];
  if (readings == 2) out.vertical = values[first + 1];
  return AccelLineKind::Sample;
}

}  // namespace digihead
