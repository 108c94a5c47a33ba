#include "record/sensor_log.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "common/enum_names.h"
#include "common/error.h"

namespace digihead {
namespace {

constexpr double kStandardGravity = 9.80665;  // m/s² per g

std::string trim(std::string s) {
  const auto notSpace = [](unsigned char c) { return !std::isspace(c); };
  s.erase(s.begin(), std::find_if(s.begin(), s.end(), notSpace));
  s.erase(std::find_if(s.rbegin(), s.rend(), notSpace).base(), s.end());
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') s = s.substr(1, s.size() - 2);
  return s;
}

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (char c : line) {
    if (c == '"') quoted = !quoted;
    if (c == sep && !quoted) {
      out.push_back(trim(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(trim(cur));
  return out;
}

std::optional<double> number(const std::string& s) {
  std::string_view v = s;
  if (!v.empty() && v.front() == '+') v.remove_prefix(1);
  if (v.empty()) return std::nullopt;
  double d = 0;
  const auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), d);
  if (ec != std::errc() || p != v.data() + v.size() || !std::isfinite(d)) return std::nullopt;
  return d;
}

/// A header name taken apart: lower-case alphanumeric tokens outside
/// brackets, and the text inside the last (…) or […] as its unit.
struct ColumnName {
  std::vector<std::string> tokens;
  std::string unit;
  std::string joined;  // tokens joined by '_'
};

ColumnName analyse(const std::string& raw) {
  ColumnName n;
  std::string outside, tok;
  int depth = 0;
  std::string inside;
  for (char ch : raw) {
    const char c = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    if (c == '(' || c == '[') {
      ++depth;
      inside.clear();
      outside += ' ';
    } else if (c == ')' || c == ']') {
      depth = std::max(0, depth - 1);
      n.unit = trim(inside);
    } else if (depth > 0) {
      inside += c;
    } else {
      outside += c;
    }
  }
  for (char c : outside) {
    if (std::isalnum(static_cast<unsigned char>(c))) tok += c;
    else if (!tok.empty()) {
      n.tokens.push_back(tok);
      tok.clear();
    }
  }
  if (!tok.empty()) n.tokens.push_back(tok);
  for (std::size_t i = 0; i < n.tokens.size(); ++i) n.joined += (i ? "_" : "") + n.tokens[i];
  return n;
}

std::optional<std::string> unitOfTime(const ColumnName& n) {
  auto norm = [](const std::string& u) -> std::optional<std::string> {
    if (u == "s" || u == "sec" || u == "secs" || u == "seconds") return "s";
    if (u == "ms" || u == "msec" || u == "millis" || u == "milliseconds") return "ms";
    if (u == "us" || u == "µs" || u == "usec" || u == "microseconds") return "us";
    if (u == "ns" || u == "nsec" || u == "nanos" || u == "nanoseconds") return "ns";
    return std::nullopt;
  };
  if (auto u = norm(n.unit)) return u;
  if (n.joined == "seconds_elapsed" || n.joined == "elapsed_seconds") return "s";
  if (!n.tokens.empty() && n.tokens.size() > 1)
    if (auto u = norm(n.tokens.back())) return u;
  return std::nullopt;
}

bool isTimeName(const ColumnName& n) {
  for (const auto& t : n.tokens)
    if (t == "time" || t == "t" || t == "elapsed" || t == "timestamp" || t.find("timestamp") != std::string::npos) return true;
  return false;
}

int axisOfName(const ColumnName& n) {
  if (n.tokens.empty()) return -1;
  const std::string& t = n.tokens.back();
  for (int a = 0; a < 3; ++a) {
    const char c = static_cast<char>('x' + a);
    const std::string s(1, c);
    if (t == s || t == "a" + s || t == "acc" + s || t == "accel" + s) return a;
    if (t.size() > 12 && t.compare(t.size() - 13, 13, "acceleration" + s) == 0) return a;
  }
  return -1;
}

double unitScale(const std::string& u) {
  if (u == "s") return 1.0;
  if (u == "ms") return 1e-3;
  if (u == "us") return 1e-6;
  return 1e-9;
}

std::string guessUnitFromSpacing(std::vector<double> dts) {
  // Typical loggers sample at 1 Hz … 1 kHz; the median spacing tells the unit.
  std::nth_element(dts.begin(), dts.begin() + static_cast<long>(dts.size() / 2), dts.end());
  const double m = dts[dts.size() / 2];
  if (m < 0.5) return "s";
  if (m < 500) return "ms";
  if (m < 5e5) return "us";
  return "ns";
}

}  // namespace

constexpr EnumName<SensorLogLayout> kLayoutNames[] = {{SensorLogLayout::Auto, "auto"},
                                                      {SensorLogLayout::TimeXyz, "time-xyz"},
                                                      {SensorLogLayout::Named, "named"},
                                                      {SensorLogLayout::SensorLogger, "sensor-logger"},
                                                      {SensorLogLayout::Phyphox, "phyphox"}};
constexpr EnumName<SensorTimeUnit> kTimeUnitNames[] = {{SensorTimeUnit::Auto, "auto"},
                                                       {SensorTimeUnit::Seconds, "s"},
                                                       {SensorTimeUnit::Milliseconds, "ms"},
                                                       {SensorTimeUnit::Microseconds, "us"},
                                                       {SensorTimeUnit::Nanoseconds, "ns"}};

SensorLogLayout parseSensorLogLayout(const std::string& name) {
  return enumFromName(kLayoutNames, name, "sensor-log layout", "auto, time-xyz, named, sensor-logger, phyphox");
}

SensorTimeUnit parseSensorTimeUnit(const std::string& name) {
  return enumFromName(kTimeUnitNames, name, "time unit", "auto, s, ms, us, ns");
}

SensorLog SensorLog::read(const std::filesystem::path& path, const SensorLogParams& params) {
  const std::string file = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(file, "", "cannot open the sensor log");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  if (text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);

  // Lines, numbered from 1; blank lines and '#' comments are skipped.
  std::vector<std::pair<int, std::string>> lines;
  {
    std::istringstream ls(text);
    std::string l;
    int no = 0;
    while (std::getline(ls, l)) {
      ++no;
      if (!l.empty() && l.back() == '\r') l.pop_back();
      if (trim(l).empty() || trim(l)[0] == '#') continue;
      lines.emplace_back(no, l);
    }
  }
  if (lines.empty()) throw InputError(file, "", "the sensor log is empty");
  const std::string& firstLine = lines.front().second;
  const char sep = firstLine.find(',') != std::string::npos   ? ','
                   : firstLine.find(';') != std::string::npos ? ';'
                   : firstLine.find('\t') != std::string::npos ? '\t'
                                                                : ' ';
  const std::vector<std::string> head = split(firstLine, sep);
  const bool hasHeader = std::any_of(head.begin(), head.end(), [](const std::string& f) { return !number(f); });

  SensorLog log;
  int timeCol = -1;
  std::array<int, 3> axisCol{-1, -1, -1};
  std::optional<std::string> timeUnit;
  bool inG = params.accelUnit == SensorAccelUnit::StandardGravity;

  SensorLogLayout layout = params.layout;
  if (layout != SensorLogLayout::TimeXyz) {
    std::vector<ColumnName> names;
    if (hasHeader)
      for (const auto& h : head) names.push_back(analyse(h));
    // Time column preference: elapsed seconds over a clock time (Sensor Logger
    // writes both: "time" in epoch ns and "seconds_elapsed").
    for (std::size_t c = 0; c < names.size() && timeCol < 0; ++c)
      if (names[c].joined == "seconds_elapsed") timeCol = static_cast<int>(c);
    for (std::size_t c = 0; c < names.size() && timeCol < 0; ++c)
      if (isTimeName(names[c])) timeCol = static_cast<int>(c);
    for (std::size_t c = 0; c < names.size(); ++c) {
      if (static_cast<int>(c) == timeCol) continue;
      const int a = axisOfName(names[c]);
      if (a >= 0 && axisCol[static_cast<std::size_t>(a)] < 0) {
        axisCol[static_cast<std::size_t>(a)] = static_cast<int>(c);
        if (params.accelUnit == SensorAccelUnit::Auto && names[c].unit == "g") inG = true;
      }
    }
    const bool found = timeCol >= 0 && axisCol[0] >= 0 && axisCol[1] >= 0 && axisCol[2] >= 0;
    if (timeCol >= 0) {
      timeUnit = unitOfTime(names[static_cast<std::size_t>(timeCol)]);
      // Sensor Logger's "time" column (when seconds_elapsed is absent) is epoch nanoseconds.
      if (!timeUnit && layout == SensorLogLayout::SensorLogger && names[static_cast<std::size_t>(timeCol)].joined == "time")
        timeUnit = "ns";
    }
    auto requireNamed = [&](const char* what) {
      if (found) return;
      std::string missing;
      if (timeCol < 0) missing += " time";
      for (int a = 0; a < 3; ++a)
        if (axisCol[static_cast<std::size_t>(a)] < 0) missing += std::string(" ") + static_cast<char>('x' + a);
      throw InputError(file, "line " + std::to_string(lines.front().first),
                       std::string(what) + ": the header has no column for" + missing + " (header: '" + firstLine + "')");
    };
    if (layout == SensorLogLayout::SensorLogger) {
      requireNamed("not a Sensor Logger accelerometer file");
      log.layout = "sensor-logger";
    } else if (layout == SensorLogLayout::Phyphox) {
      requireNamed("not a phyphox acceleration export");
      log.layout = "phyphox";
    } else if (layout == SensorLogLayout::Named) {
      requireNamed("named layout");
      log.layout = "named";
    } else if (found) {
      log.layout = "named";
    } else {
      layout = SensorLogLayout::TimeXyz;
      timeCol = -1;
      timeUnit.reset();
      inG = params.accelUnit == SensorAccelUnit::StandardGravity;
    }
  }
  if (layout == SensorLogLayout::TimeXyz) {
    log.layout = "time-xyz";
    timeCol = 0;
    axisCol = {1, 2, 3};
  }
  log.timeColumn = hasHeader ? head[static_cast<std::size_t>(timeCol)] : "column " + std::to_string(timeCol + 1);
  for (int a = 0; a < 3; ++a) {
    const int c = axisCol[static_cast<std::size_t>(a)];
    log.axisColumns[static_cast<std::size_t>(a)] =
        hasHeader && c < static_cast<int>(head.size()) ? head[static_cast<std::size_t>(c)] : "column " + std::to_string(c + 1);
  }
  const int needed = std::max({timeCol, axisCol[0], axisCol[1], axisCol[2]}) + 1;

  std::vector<double> rawTime;
  for (std::size_t i = hasHeader ? 1 : 0; i < lines.size(); ++i) {
    const auto& [no, l] = lines[i];
    const std::vector<std::string> f = split(l, sep);
    const std::string where = "line " + std::to_string(no);
    if (static_cast<int>(f.size()) < needed)
      throw InputError(file, where,
                       "has " + std::to_string(f.size()) + " fields, expected at least " + std::to_string(needed));
    auto value = [&](int c, const std::string& colName) {
      const auto v = number(f[static_cast<std::size_t>(c)]);
      if (!v) throw InputError(file, where + ", column '" + colName + "'", "not a finite number: '" + f[static_cast<std::size_t>(c)] + "'");
      return *v;
    };
    const double t = value(timeCol, log.timeColumn);
    if (!rawTime.empty() && t < rawTime.back())
      throw InputError(file, where + ", column '" + log.timeColumn + "'", "time goes backwards (the log must be in time order)");
    rawTime.push_back(t);
    for (int a = 0; a < 3; ++a)
      log.axis[static_cast<std::size_t>(a)].push_back(value(axisCol[static_cast<std::size_t>(a)], log.axisColumns[static_cast<std::size_t>(a)]));
    log.line.push_back(no);
  }
  if (rawTime.size() < 2) throw InputError(file, "", "the sensor log holds fewer than two samples");

  switch (params.timeUnit) {
    case SensorTimeUnit::Seconds: timeUnit = "s"; break;
    case SensorTimeUnit::Milliseconds: timeUnit = "ms"; break;
    case SensorTimeUnit::Microseconds: timeUnit = "us"; break;
    case SensorTimeUnit::Nanoseconds: timeUnit = "ns"; break;
    case SensorTimeUnit::Auto: break;
  }
  if (!timeUnit) {
    std::vector<double> dts;
    for (std::size_t i = 1; i < rawTime.size(); ++i)
      if (rawTime[i] > rawTime[i - 1]) dts.push_back(rawTime[i] - rawTime[i - 1]);
    if (dts.empty()) throw InputError(file, "column '" + log.timeColumn + "'", "every sample has the same time");
    timeUnit = guessUnitFromSpacing(std::move(dts));
  }
  log.timeUnit = *timeUnit;
  const double scale = unitScale(log.timeUnit);
  log.firstTimeRaw = rawTime.front();
  log.timeS.reserve(rawTime.size());
  for (double t : rawTime) log.timeS.push_back((t - rawTime.front()) * scale);
  log.inG = inG;
  if (inG)
    for (auto& ax : log.axis)
      for (double& v : ax) v *= kStandardGravity;
  return log;
}

}  // namespace digihead
