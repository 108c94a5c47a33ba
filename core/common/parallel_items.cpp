#include "common/parallel_items.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace digihead {

void forEachItemInParallel(std::size_t count, const JobControl& job, const std::function<void(std::size_t)>& work,
                           std::size_t grain) {
  std::atomic<std::size_t> done{0};
  std::atomic<bool> failed{false};
  std::mutex errorMutex;
  std::exception_ptr error;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, std::max<std::size_t>(grain, 1)),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t k = r.begin(); k < r.end(); ++k) {
                        if (failed.load(std::memory_order_relaxed) || job.stopRequested()) return;
                        try {
                          work(k);
                        } catch (...) {
                          std::lock_guard lock(errorMutex);
                          if (!error) error = std::current_exception();
                          failed = true;
                          return;
                        }
                        job.report(++done, count);
                      }
                    });
  if (error) std::rethrow_exception(error);
  if (job.stopRequested()) throw JobCancelled{};
}

}  // namespace digihead
