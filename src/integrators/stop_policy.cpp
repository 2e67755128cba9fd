#include "integrators/stop_policy.h"

namespace radiant {

StopPolicy::StopPolicy(const RenderControl& control)
    : m_control(control),
      m_start(std::chrono::steady_clock::now()),
      m_next_checkpoint(control.checkpoint_seconds > 0.0 ? control.checkpoint_seconds : -1.0) {}

double StopPolicy::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count();
}

void StopPolicy::begin_pass(bool every_pixel_sampled) {
  m_pause.store(int(Pause::None));
  m_progressed.store(false);
  m_may_time_out = m_control.time_limit_seconds > 0.0 && every_pixel_sampled;
}

bool StopPolicy::should_stop() {
  if (m_pause.load(std::memory_order_relaxed) != int(Pause::None)) return true;
  Pause why = Pause::None;
  if (m_control.interrupt && m_control.interrupt->load(std::memory_order_relaxed)) {
    why = Pause::Interrupt;
  } else if (m_may_time_out || m_next_checkpoint > 0.0) {
    const double t = elapsed();
    if (m_may_time_out && t >= m_control.time_limit_seconds)
      why = Pause::TimeLimit;
    else if (m_next_checkpoint > 0.0 && t >= m_next_checkpoint && m_progressed.load(std::memory_order_relaxed))
      why = Pause::Checkpoint;
  }
  if (why == Pause::None) return false;
  int expected = int(Pause::None);
  m_pause.compare_exchange_strong(expected, int(why));
  return true;
}

void StopPolicy::checkpoint_written() { m_next_checkpoint = elapsed() + m_control.checkpoint_seconds; }

}  // namespace radiant
