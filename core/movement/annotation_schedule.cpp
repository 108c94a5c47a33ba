#include "movement/annotation_schedule.h"

#include <algorithm>

namespace digihead {

std::vector<int> AnnotationSchedule::dueFrames(const std::vector<int>& present, int firstFrame,
                                               const std::map<int, MovementClass>& detected) const {
  std::vector<int> due;
  for (int f : present) {
    const int k = f - firstFrame;
    if (every > 0 && k % every == 0) {
      due.push_back(f);
      continue;
    }
    if (everyTurning > 0 && k % everyTurning == 0) {
      const auto it = detected.find(f);
      if (it != detected.end() && it->second != 0) due.push_back(f);
    }
  }
  return due;
}

std::vector<int> AnnotationSchedule::remaining(const std::vector<int>& due, const std::set<int>& annotated) {
  std::vector<int> out;
  for (int f : due)
    if (!annotated.count(f)) out.push_back(f);
  return out;
}

std::optional<int> AnnotationSchedule::next(const std::vector<int>& remaining, int current) {
  if (remaining.empty()) return std::nullopt;
  const auto it = std::upper_bound(remaining.begin(), remaining.end(), current);
  return it != remaining.end() ? *it : remaining.front();
}

}  // namespace digihead
