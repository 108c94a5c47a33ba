#pragma once

#include <csignal>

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

}  // namespace digihead::cli
