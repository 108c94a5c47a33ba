#include "command_progress.h"

#include <atomic>
#include <iostream>
#include <memory>
#include <mutex>

#include <unistd.h>

#include <nlohmann/json.hpp>

namespace digihead::cli {

CommandProgress::CommandProgress(Style style) : m_style(style), m_tty(isatty(STDERR_FILENO) != 0) {}

JobControl CommandProgress::stage(const std::string& name) const {
  JobControl job;
  job.stop = m_interrupt.token();
  if (m_style == Style::Quiet || (m_style == Style::Bar && !m_tty)) return job;
  // Workers report concurrently: print each whole percent once, in order.
  auto last = std::make_shared<std::atomic<long long>>(-1);
  auto mutex = std::make_shared<std::mutex>();
  job.progress = [=, json = m_style == Style::JsonLines](std::size_t done, std::size_t total) {
    const long long pct = total ? static_cast<long long>(100 * done / total) : 100;
    if (pct == last->load() && done != total) return;
    std::lock_guard lock(*mutex);
    if (pct <= last->load() && done != total) return;
    *last = pct;
    if (json) {
      std::cout << nlohmann::json{{"stage", name}, {"done", done}, {"total", total}}.dump() << std::endl;
      return;
    }
    const int w = 30, filled = static_cast<int>(w * pct / 100);
    std::cerr << "\r" << name << " [" << std::string(static_cast<std::size_t>(filled), '#')
              << std::string(static_cast<std::size_t>(w - filled), '.') << "] " << done << "/" << total << std::flush;
    if (done == total) std::cerr << "\n";
  };
  return job;
}

}  // namespace digihead::cli
