// SIGINT and SIGTERM for `radiant render`: a flag the render polls, so that
// an interrupted render writes its checkpoint (docs/long_renders.md).
#pragma once

#include <pthread.h>
#include <signal.h>

#include <atomic>
#include <ctime>
#include <thread>

namespace radiant {

// SIGINT and SIGTERM, turned into a flag the render polls. The signals are
// blocked in every thread (the render's threads inherit the mask of the
// thread that starts them) and received by one watching thread, so no
// signal handler and no global state are involved.
class SignalWatcher {
 public:
  SignalWatcher() {
    sigemptyset(&m_set);
    sigaddset(&m_set, SIGINT);
    sigaddset(&m_set, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &m_set, &m_old);
    // A shell starts background jobs with SIGINT ignored, and an ignored
    // signal is discarded even while blocked: take the default action back
    // (harmless while the signals are blocked), restored afterwards.
    for (int i = 0; i < 2; ++i) {
      struct sigaction dfl {};
      dfl.sa_handler = SIG_DFL;
      sigaction(kSignals[i], &dfl, &m_old_action[i]);
    }
    m_thread = std::thread([this] {
      const timespec tick{0, 50'000'000};
      while (!m_done.load()) {
        const int sig = sigtimedwait(&m_set, nullptr, &tick);
        if (sig > 0 && m_signal.load() == 0) {
          m_signal.store(sig);
          m_interrupt.store(true);
        }
      }
    });
  }
  ~SignalWatcher() {
    m_done.store(true);
    m_thread.join();
    // Signals that arrived after the first are dropped, not delivered late.
    const timespec now{0, 0};
    while (sigtimedwait(&m_set, nullptr, &now) > 0) {
    }
    for (int i = 0; i < 2; ++i) sigaction(kSignals[i], &m_old_action[i], nullptr);
    pthread_sigmask(SIG_SETMASK, &m_old, nullptr);
  }
  const std::atomic<bool>& interrupt() const { return m_interrupt; }
  int signal() const { return m_signal.load(); }

 private:
  static constexpr int kSignals[2] = {SIGINT, SIGTERM};
  sigset_t m_set{}, m_old{};
  struct sigaction m_old_action[2] {};
  std::atomic<bool> m_interrupt{false}, m_done{false};
  std::atomic<int> m_signal{0};
  std::thread m_thread;
};

}  // namespace radiant
