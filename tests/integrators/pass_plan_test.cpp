// The pass planner (integrators/pass_plan.h): a render that something can
// look at before it ends goes 1, 2, 4, ... samples a pass; one that nothing
// can look at (film_unobserved) goes to the cap in one pass.
#include "integrators/pass_plan.h"

#include <gtest/gtest.h>

#include <atomic>

namespace radiant::test {
namespace {

uint32_t first_target(const RenderControl& control, int spp) {
  Film film(4, 3, {});
  RenderOptions options;
  options.spp = spp;
  EXPECT_TRUE(plan_next_pass(film, options, control));
  const uint32_t target = film.pixel(0).pass_target;
  for (size_t i = 0; i < film.pixel_count(); ++i) EXPECT_EQ(film.pixel(i).pass_target, target) << i;
  return target;
}

TEST(PassPlan, AnUnobservedRenderTakesOnePassToTheCap) {
  const RenderControl plain;
  EXPECT_TRUE(film_unobserved(plain));
  EXPECT_EQ(first_target(plain, 8), 8u);
  EXPECT_EQ(first_target(plain, 300), 300u);
  RenderControl progress;  // a progress callback sees counts, not the film
  progress.progress = [](double, uint64_t) {};
  EXPECT_EQ(first_target(progress, 8), 8u);
}

TEST(PassPlan, AnythingThatCanLookAtTheFilmKeepsThePasses) {
  const std::atomic<bool> flag{false};
  RenderControl limit, checkpoint, interrupt;
  limit.time_limit_seconds = 5.0;
  checkpoint.checkpoint_seconds = 60.0;
  checkpoint.checkpoint = [](const Film&) {};
  interrupt.interrupt = &flag;
  for (const RenderControl* c : {&limit, &checkpoint, &interrupt}) {
    EXPECT_FALSE(film_unobserved(*c));
    EXPECT_EQ(first_target(*c, 8), 1u);
  }
  // Then 2, 4 and the cap, as before.
  Film film(2, 2, {});
  RenderOptions options;
  options.spp = 6;
  for (uint32_t level : {1u, 2u, 4u, 6u}) {
    ASSERT_TRUE(plan_next_pass(film, options, limit));
    EXPECT_EQ(film.pixel(3).pass_target, level);
    for (size_t i = 0; i < film.pixel_count(); ++i) film.pixel(i).radiance.n = film.pixel(i).pass_target;
  }
  EXPECT_FALSE(plan_next_pass(film, options, limit));
}

}  // namespace
}  // namespace radiant::test
