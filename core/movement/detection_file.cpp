#include "movement/detection_file.h"

#include <cmath>
#include <limits>

#include "common/error.h"
#include "drive/atomic_file.h"
#include "drive/csv_table.h"
#include "drive/number_format.h"

namespace digihead {

namespace {

constexpr const char* kHeader = "frame,shift_x,shift_y,class,points,inliers,confidence,flags,rotation_shift_x";

std::vector<DetectionRow> fromTable(const CsvTable& t) {
  const int cFrame = t.requireColumn("frame"), cX = t.requireColumn("shift_x"), cY = t.requireColumn("shift_y"),
            cClass = t.requireColumn("class"), cPoints = t.requireColumn("points"),
            cInliers = t.requireColumn("inliers"), cConf = t.requireColumn("confidence"),
            cFlags = t.requireColumn("flags");
  // Appended later: files written before it have no such column.
  const int cRotation = t.column("rotation_shift_x");
  std::vector<DetectionRow> rows;
  rows.reserve(t.rowCount());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t r = 0; r < t.rowCount(); ++r) {
    const std::string where = "line " + std::to_string(t.lineOf(r));
    DetectionRow row;
    MovementEstimate& e = row.estimate;
    e.frame = static_cast<int>(t.integer(r, cFrame));
    if (!rows.empty() && e.frame <= rows.back().estimate.frame)
      throw InputError(t.name(), where, "frames must be strictly ascending");
    const bool hasX = !t.cell(r, cX).empty(), hasY = !t.cell(r, cY).empty();
    if (hasX != hasY) throw InputError(t.name(), where, "shift_x and shift_y must both be given or both be empty");
    e.shiftX = hasX ? t.number(r, cX) : nan;
    e.shiftY = hasY ? t.number(r, cY) : nan;
    if (!t.cell(r, cClass).empty()) row.movementClass = static_cast<MovementClass>(t.integer(r, cClass));
    e.points = static_cast<int>(t.integer(r, cPoints));
    e.inliers = static_cast<int>(t.integer(r, cInliers));
    e.confidence = t.number(r, cConf);
    const long long flags = t.integer(r, cFlags);
    if (flags < 0) throw InputError(t.name(), where + ", column 'flags'", "flags must not be negative");
    e.flags = static_cast<unsigned>(flags);
    if (!hasX) e.flags |= kNoEstimate;
    if (cRotation >= 0 && !t.cell(r, cRotation).empty()) e.rotationShiftX = t.number(r, cRotation);
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace

std::string formatDetections(const std::vector<MovementEstimate>& estimates, int frameWidth,
                             const MovementClassifier& classifier) {
  std::string out = std::string(kHeader) + "\n";
  for (const auto& e : estimates) {
    out += std::to_string(e.frame) + ',';
    if (e.valid()) {
      out += formatNumber(e.shiftX) + ',' + formatNumber(std::isnan(e.shiftY) ? 0.0 : e.shiftY) + ',' +
             std::to_string(classifier.classify(e.shiftX, frameWidth)) + ',';
    } else {
      out += ",,,";
    }
    out += std::to_string(e.points) + ',' + std::to_string(e.inliers) + ',' + formatNumber(e.confidence) + ',' +
           std::to_string(e.valid() ? e.flags : (e.flags | kNoEstimate)) + ',' +
           (e.valid() && !std::isnan(e.rotationShiftX) ? formatNumber(e.rotationShiftX) : std::string()) + '\n';
  }
  return out;
}

void writeDetections(const std::filesystem::path& path, const std::vector<MovementEstimate>& estimates, int frameWidth,
                     const MovementClassifier& classifier) {
  writeFileAtomically(path, formatDetections(estimates, frameWidth, classifier));
}

std::vector<DetectionRow> readDetections(const std::filesystem::path& path) { return fromTable(CsvTable::read(path)); }

std::vector<DetectionRow> parseDetections(const std::string& text, const std::string& name) {
  return fromTable(CsvTable::parse(text, name));
}

}  // namespace digihead
