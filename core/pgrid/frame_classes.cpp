#include "pgrid/frame_classes.h"

#include <cmath>

#include "common/error.h"
#include "common/image_geometry.h"
#include "drive/csv_table.h"

namespace digihead {

FrameShifts shiftsFromDots(const MovementDots& dots, cv::Size frameSize) {
  FrameShifts out;
  const double cx = imageCentre(frameSize).x;
  for (const auto& [f, d] : dots.dots()) out[f] = d.x - cx;
  return out;
}

FrameShifts readDetectionShifts(const std::filesystem::path& csv, cv::Size frameSize) {
  const CsvTable t = CsvTable::read(csv);
  const int cf = t.requireColumn("frame");
  int cs = -1;
  bool isDot = false;
  for (const char* name : {"shift_x", "shiftX", "shift"})
    if (cs < 0) cs = t.column(name);
  if (cs < 0) {
    cs = t.column("dot_x");
    isDot = cs >= 0;
  }
  if (cs < 0) throw InputError(t.name(), "line 1", "no shift_x (or dot_x) column");
  const int cflags = t.column("flags");
  const double centre = imageCentre(frameSize).x;
  FrameShifts out;
  for (std::size_t r = 0; r < t.rowCount(); ++r) {
    const long long f = t.integer(r, cf);
    const std::string& cell = t.cell(r, cs);
    if (cell.empty() || cell == "nan" || cell == "NaN" || cell == "-nan") continue;
    if (cflags >= 0 && !t.cell(r, cflags).empty() && (t.integer(r, cflags) & 8)) continue;
    const double v = t.number(r, cs);
    out[static_cast<int>(f)] = isDot ? v - centre : v;
  }
  return out;
}

std::vector<ClassifiedFrame> classifyFrames(const std::vector<int>& frames, const FrameShifts& primary,
                                            const FrameShifts& fallback, const MovementClassifier& classifier,
                                            int frameWidth, std::size_t* missing) {
  std::vector<ClassifiedFrame> out;
  std::size_t miss = 0;
  for (int f : frames) {
    const double* shift = nullptr;
    if (auto it = primary.find(f); it != primary.end()) shift = &it->second;
    else if (auto jt = fallback.find(f); jt != fallback.end()) shift = &jt->second;
    if (!shift || !std::isfinite(*shift)) {
      ++miss;
      continue;
    }
    out.push_back({f, classifier.classify(*shift, frameWidth)});
  }
  if (missing) *missing = miss;
  return out;
}

}  // namespace digihead
