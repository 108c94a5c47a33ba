#include "interrupt_guard.h"

#include <chrono>

namespace digihead::cli {
namespace {

volatile std::sig_atomic_t g_interrupted = 0;

extern "C" void onInterrupt(int) { g_interrupted = 1; }

}  // namespace

InterruptGuard::InterruptGuard(bool alsoTerm) : m_alsoTerm(alsoTerm) {
  g_interrupted = 0;
  struct sigaction sa {};
  sa.sa_handler = onInterrupt;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &m_oldInt);
  if (m_alsoTerm) sigaction(SIGTERM, &sa, &m_oldTerm);
}

InterruptGuard::~InterruptGuard() {
  sigaction(SIGINT, &m_oldInt, nullptr);
  if (m_alsoTerm) sigaction(SIGTERM, &m_oldTerm, nullptr);
}

bool InterruptGuard::interrupted() const { return g_interrupted != 0; }

InterruptStopper::InterruptStopper(bool alsoTerm) : m_guard(alsoTerm) {
  m_watcher = std::thread([this] {
    while (!m_finished) {
      if (m_guard.interrupted()) m_stop.request_stop();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  });
}

InterruptStopper::~InterruptStopper() {
  m_finished = true;
  m_watcher.join();
}

}  // namespace digihead::cli
