// The progress bar of `radiant render` on stderr (SPEC.md: a long render
// shows its progress unless --quiet or stderr is not a terminal).
#pragma once

#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

namespace radiant {

// A one-line progress bar with samples/s and time left, on a terminal only.
class ProgressBar {
 public:
  explicit ProgressBar(bool enabled) : m_enabled(enabled && ::isatty(STDERR_FILENO)), m_start(clock::now()) {}
  // `fraction` done, `samples` drawn so far by this run.
  void update(double fraction, uint64_t samples) {
    if (!m_enabled) return;
    const double elapsed = std::chrono::duration<double>(clock::now() - m_start).count();
    // Only renders longer than half a second get a bar; redraw at most 10
    // times a second, and always at the end once it is shown.
    if (!m_drawn && elapsed < 0.5) return;
    if (m_drawn && fraction < 1.0 && elapsed - m_last_draw < 0.1) return;
    m_last_draw = elapsed;
    const int width = 30, filled = static_cast<int>(fraction * width);
    const double rate = elapsed > 0 ? double(samples) / elapsed : 0.0;
    const double left = fraction > 0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
    std::fprintf(stderr, "\r[%s%s] %5.1f%%  %.3g samples/s  %.0fs left ", std::string(filled, '#').c_str(),
                 std::string(width - filled, '.').c_str(), 100.0 * fraction, rate, left);
    m_drawn = true;
  }
  // Ends the bar's line, so that what follows starts on a line of its own.
  void finish() {
    if (m_drawn) std::fprintf(stderr, "\n");
    m_drawn = false;
  }
  ~ProgressBar() { finish(); }

 private:
  using clock = std::chrono::steady_clock;
  bool m_enabled;
  clock::time_point m_start;
  bool m_drawn = false;
  double m_last_draw = 0.0;
};

}  // namespace radiant
