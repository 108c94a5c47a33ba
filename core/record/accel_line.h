#pragma once

#include <optional>
#include <string_view>

namespace digihead {

/// One reading of the accelerometer line protocol (docs/formats.md, "Accelerometer
/// line protocol"): a text line per sample,
///
///   LATERAL[,VERTICAL]             stamped by the recorder when the line arrives
///   @DEVICE_MS,LATERAL[,VERTICAL]  the device's own clock in milliseconds as well
///
/// Fields are separated by commas, semicolons, tabs or spaces. Accelerations are
/// m/s², lateral positive towards the vehicle's right.
struct AccelLine {
  double lateral = 0;
  std::optional<double> vertical;
  std::optional<double> deviceMs;
};

/// What a line turned out to be.
enum class AccelLineKind {
  Sample,   ///< a reading (see the AccelLine)
  Ignored,  ///< blank, or a comment starting with '#'
  Malformed ///< anything else (garbage on a serial line, a partial first line)
};

/// Parses one line (without its line end; a trailing '\r' is tolerated).
/// Numbers must be finite; a line with more than the fields above is malformed.
AccelLineKind parseAccelLine(std::string_view line, AccelLine& out);

}  // namespace digihead
