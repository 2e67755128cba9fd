// The rays a tile round hands back to the tile renderer instead of tracing
// them one by one: shadow rays whose outcome needs nothing but an occlusion
// test, and direction (BSDF) rays whose closest hit decides what they add.
// The TileRenderer owns one of each for the whole render and traces a
// round's worth together; the estimators only append to them. Both keep
// their capacity across rounds, so after the first rounds nothing here
// allocates.
#pragma once

#include <radiant/embree_scene.h>
#include <radiant/math.h>

#include <cstdint>
#include <utility>
#include <vector>

namespace radiant {

// Shadow rays with the contribution each adds to its pixel sample when the
// segment is clear.
struct ShadowQueue {
  std::vector<Ray> rays;
  std::vector<Rgb> contributions;
  std::vector<uint32_t> samples;  // which sample of the round each belongs to
  uint32_t current = 0;           // the sample being shaded now
  // Adaptive control-variate samples (control_variates.h), per sample of the
  // round: `wide` (set by the tile renderer before shading) has bit k mod 32
  // set for each light k that takes the larger n; `partial` collects a bit per covered light whose two probe
  // draws disagreed in visibility. A probe ray that is queued goes to
  // `probes` (its index in `rays`, its bit), and the tile renderer flips the
  // sample's bit when the ray is not blocked. Empty outside adaptive renders.
  std::vector<uint32_t> wide;
  std::vector<uint32_t> partial;
  std::vector<std::pair<uint32_t, uint32_t>> probes;

  void add(const Ray& ray, Rgb contribution) {
    rays.push_back(ray);
    contributions.push_back(contribution);
    samples.push_back(current);
  }
  // Queues a shadow ray for the current sample; false, queueing nothing,
  // when it has no segment left to test (that counts as visible, as in
  // Scene::occluded()).
  bool defer(const Ray& ray, const Rgb& contribution) {
    if (!(ray.tfar > ray.tnear)) return false;
    add(ray, contribution);
    return true;
  }
  void clear() {
    rays.clear();
    contributions.clear();
    samples.clear();
    probes.clear();
  }
  bool wants_wide(int light) const { return current < wide.size() && (wide[current] >> (unsigned(light) % 32u)) & 1u; }
};

// Shadow rays written straight into Embree's packet layout (the delta
// lights'), with what each adds to its sample when clear: ray k < size() is
// lane k % 16 of packets[k / 16]. The arrays only grow (make_room), so that
// the packets' constant fields are written once and a round's writes need
// no capacity test.
struct ShadowPackets {
  std::vector<RayLanes16> packets;
  std::vector<Rgb> contributions;
  std::vector<uint32_t> samples;
  size_t count = 0;

  size_t size() const { return count; }
  void clear() { count = 0; }
  // Room for `more` rays past size().
  void make_room(size_t more) {
    const size_t need = count + more;
    if (contributions.size() >= need) return;
    contributions.resize(need);
    samples.resize(need);
    packets.resize((need + RayLanes16::kWidth - 1) / RayLanes16::kWidth);
  }
  // Appends a ray (after make_room).
  void add(const Ray& ray, const Rgb& contribution, uint32_t sample) {
    packets[count / RayLanes16::kWidth].set(count % RayLanes16::kWidth, ray);
    contributions[count] = contribution;
    samples[count] = sample;
    ++count;
  }
};

// Direction samples of the direction technique (uniform, cosine, bsdf, the
// direction half of mis): the ray and what the estimator needs once its
// closest hit is known (DirectIntegrator::add_direction). `fcos` is
// f cos / (pdf n), wi_world the direction in world space, pdf its density in
// solid angle.
struct DirectionQueue {
  struct Entry {
    Rgb fcos;
    Vec3 wi_world;
    float pdf;
    uint32_t sample;
    bool weighted;  // MIS-weighted against light sampling
  };
  std::vector<Ray> rays;
  std::vector<Entry> entries;
  // Per sample of the round: whether its estimate has a direction sum (the
  // direction technique ran, even if it queued nothing).
  std::vector<uint8_t> has_sum;
  uint32_t current = 0;

  void add(const Ray& ray, const Entry& entry) {
    rays.push_back(ray);
    entries.push_back(entry);
  }
  void clear(size_t samples) {
    rays.clear();
    entries.clear();
    has_sum.assign(samples, 0);
  }
};

// Both queues of a round.
struct RayQueues {
  ShadowQueue shadows;
  DirectionQueue directions;
  void begin_sample(uint32_t sample) { shadows.current = directions.current = sample; }
};

}  // namespace radiant
