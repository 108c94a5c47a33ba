#include "progress_line.h"

#include <atomic>
#include <iostream>
#include <memory>
#include <mutex>
#include <unistd.h>

namespace digihead::cli {

ProgressFn progressLine(const std::string& stage, bool quiet) {
  if (quiet || !isatty(STDERR_FILENO)) return {};
  auto last = std::make_shared<std::atomic<long long>>(-1);
  auto mutex = std::make_shared<std::mutex>();
  return [=](std::size_t done, std::size_t total) {
    const long long pct = total ? static_cast<long long>(100 * done / total) : 100;
    if (pct == last->load() && done != total) return;
    std::lock_guard lock(*mutex);
    if (pct <= last->load() && done != total) return;
    *last = pct;
    const int w = 30, filled = static_cast<int>(w * pct / 100);
    std::cerr << "\r" << stage << " [" << std::string(static_cast<std::size_t>(filled), '#')
              << std::string(static_cast<std::size_t>(w - filled), '.') << "] " << done << "/" << total << std::flush;
    if (done == total) std::cerr << "\n";
  };
}

}  // namespace digihead::cli
