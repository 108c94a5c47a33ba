#pragma once

#include <map>
#include <optional>
#include <set>
#include <vector>

#include "movement/movement_classifier.h"

namespace digihead {

/// The thesis's gold-standard sampling (5.3.2, reading note 15): every
/// `every`-th frame is annotated, and every `everyTurning`-th frame while the
/// vehicle turns — a frame whose detected movement class is not Center. The
/// same schedule serves movement dots and region masks. Frame numbers count
/// from the drive's first frame (first, first + 10, …).
struct AnnotationSchedule {
  int every = 100;
  int everyTurning = 10;

  /// The frames due, ascending: those of `present` on the schedule.
  /// @param detected detected class per frame (frames without one count as not turning)
  std::vector<int> dueFrames(const std::vector<int>& present, int firstFrame,
                             const std::map<int, MovementClass>& detected) const;
  /// Due frames not yet in `annotated`.
  static std::vector<int> remaining(const std::vector<int>& due, const std::set<int>& annotated);
  /// The next of `remaining` after `current`, else the first one (wrapping); none if all are done.
  static std::optional<int> next(const std::vector<int>& remaining, int current);
};

}  // namespace digihead
