#pragma once

#include <cstddef>
#include <functional>

#include "common/progress.h"

namespace digihead {

/// Runs work(k) for every k in [0, count) on the calling thread's TBB arena
/// (all cores unless the caller limits it), in blocks of `grain` items, and
/// reports (items done, count) after each item.
///
/// Failure and cancellation, the same for every batch job: once an item
/// throws, or job.stop is requested, the items not yet started are skipped;
/// when every worker has returned (so none still touches the caller's data)
/// the first exception is rethrown, else JobCancelled is thrown if a stop was
/// requested. Items that finished keep their effects (their files are whole).
void forEachItemInParallel(std::size_t count, const JobControl& job, const std::function<void(std::size_t)>& work,
                           std::size_t grain = 1);

}  // namespace digihead
