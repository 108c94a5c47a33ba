#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace digihead {

/// CSV layouts of accelerometer logs (docs/formats.md, "Phone sensor logs").
enum class SensorLogLayout {
  Auto,          ///< Named if the header names a time column and x/y/z, else TimeXyz
  TimeXyz,       ///< the first four columns are time, x, y, z; a header line is optional
  Named,         ///< columns found by their header names (any of the apps below)
  SensorLogger,  ///< Sensor Logger (Android/iOS) Accelerometer.csv: time,seconds_elapsed,z,y,x
  Phyphox,       ///< phyphox export: "Time (s)","Acceleration x (m/s^2)",…
};

enum class SensorTimeUnit { Auto, Seconds, Milliseconds, Microseconds, Nanoseconds };
enum class SensorAccelUnit { Auto, MetresPerSecond2, StandardGravity };

struct SensorLogParams {
  SensorLogLayout layout = SensorLogLayout::Auto;
  /// Auto: from the column name ("seconds_elapsed", "(s)", "_ms", "(ns)", …),
  /// else from the median sample interval (see docs/formats.md).
  SensorTimeUnit timeUnit = SensorTimeUnit::Auto;
  /// Auto: g if the axis column names say "(g)", else m/s².
  SensorAccelUnit accelUnit = SensorAccelUnit::Auto;
};

/// A phone's (or any logger's) accelerometer log, in time order.
struct SensorLog {
  std::vector<double> timeS;           ///< seconds since the log's first sample (first = 0)
  std::array<std::vector<double>, 3> axis;  ///< x, y, z in m/s², the logger's own axes
  std::vector<int> line;               ///< 1-based line of each sample in the file
  double firstTimeRaw = 0;             ///< the first sample's time as written, in `timeUnit`
  std::string layout;                  ///< layout used ("named", "time-xyz", …)
  std::string timeColumn;              ///< header name of the time column (or "column 1")
  std::array<std::string, 3> axisColumns;
  std::string timeUnit;                ///< "s", "ms", "us" or "ns"
  bool inG = false;                    ///< values were in g and converted

  std::size_t size() const { return timeS.size(); }

  /// Reads `path`. Separators: comma, semicolon, tab (detected from the first
  /// line); fields may be quoted; a UTF-8 BOM and CRLF are accepted; columns
  /// other than time and x/y/z are ignored.
  /// @throws InputError naming the file and the line (and column) for a
  ///         missing column, a non-numeric or non-finite value, a short row,
  ///         a time that goes backwards, or fewer than two samples
  static SensorLog read(const std::filesystem::path& path, const SensorLogParams& params = {});
};

SensorLogLayout parseSensorLogLayout(const std::string& name);  ///< @throws std::invalid_argument
SensorTimeUnit parseSensorTimeUnit(const std::string& name);    ///< @throws std::invalid_argument

}  // namespace digihead
