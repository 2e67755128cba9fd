// The stop policy of a render: when the tiles of a pass stop early, and why
// (an interrupt, the time limit, a checkpoint that is due). Tiles ask before
// every round, a few hundred pixel samples apart, so that one clock read
// serves a round.
#pragma once

#include <radiant/render.h>

#include <atomic>
#include <chrono>

namespace radiant {

// Why the tiles stopped early: the first reason seen wins.
enum class Pause { None = 0, Checkpoint, TimeLimit, Interrupt };

class StopPolicy {
 public:
  explicit StopPolicy(const RenderControl& control);

  // Seconds since the render started.
  double elapsed() const;
  // Before a pass: the clock stops a render only once every pixel has a
  // sample (`every_pixel_sampled`).
  void begin_pass(bool every_pixel_sampled);
  // Whether the tile asking should stop now; thread-safe.
  bool should_stop();
  // A tile drew samples in this pass (a checkpoint waits for one, so that
  // passes always progress).
  void progressed() { m_progressed.store(true, std::memory_order_relaxed); }
  Pause pause() const { return Pause(m_pause.load()); }
  // After a checkpoint was written: the next one is due checkpoint_seconds later.
  void checkpoint_written();

 private:
  const RenderControl& m_control;
  std::chrono::steady_clock::time_point m_start;
  double m_next_checkpoint;
  bool m_may_time_out = false;
  std::atomic<int> m_pause{int(Pause::None)};
  std::atomic<bool> m_progressed{false};
};

}  // namespace radiant
