#pragma once

#include <atomic>
#include <csignal>
#include <stop_token>
#include <thread>

namespace digihead::cli {

/// While alive, Ctrl-C (and SIGTERM if asked) only raise a flag that the
/// command polls, so a batch job can stop between files and leave every
/// finished output whole. The previous handlers come back on destruction,
/// also when the command throws. One guard at a time (commands run alone).
class InterruptGuard {
 public:
  explicit InterruptGuard(bool alsoTerm = false);
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

  bool interrupted() const;

 private:
  bool m_alsoTerm;
  struct sigaction m_oldInt {};
  struct sigaction m_oldTerm {};
};

/// An InterruptGuard that turns Ctrl-C into a stop request on token(), the
/// hook core jobs poll: a signal handler may only set a flag, so a small
/// thread watches it (every 20 ms) for the guard's lifetime.
class InterruptStopper {
 public:
  explicit InterruptStopper(bool alsoTerm = false);
  ~InterruptStopper();
  InterruptStopper(const InterruptStopper&) = delete;
  InterruptStopper& operator=(const InterruptStopper&) = delete;

  std::stop_token token() const { return m_stop.get_token(); }
  bool interrupted() const { return m_guard.interrupted(); }

 private:
  InterruptGuard m_guard;
  std::stop_source m_stop;
  std::atomic<bool> m_finished{false};
  std::thread m_watcher;
};

}  // namespace digihead::cli
