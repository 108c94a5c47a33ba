#include "interrupt_guard.h"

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

}  // namespace digihead::cli
