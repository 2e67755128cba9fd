// The only file that includes Embree (STYLE.md).
#include <radiant/embree_scene.h>
#include <radiant/error.h>

#include <embree3/rtcore.h>

#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstring>
#include <mutex>
#include <string>
#include <type_traits>
#include <vector>

namespace radiant {

namespace {

// One thread's query counters, on its own cache line. Each TBB worker owns the
// slot of its arena index; threads outside an arena share the last one. Plain
// load + store (relaxed) keeps the count free of locked instructions; two
// threads sharing a slot could only lose counts, never race undefinedly.
struct alignas(64) CounterSlot {
  std::atomic<uint64_t> closest{0};
  std::atomic<uint64_t> occluded{0};
};
constexpr size_t kCounterSlots = 256;

// Embree chooses its kernels (SSE4.2, AVX, AVX2, AVX-512) by the CPU it runs
// on, and they round differently (the AVX2 and AVX-512 kernels fuse
// multiply-adds, and build different BVHs): a hit's t and (u, v), and so the
// pixels, would change in their last bits from one machine to the next with
// the same binary (measured on scenes/default.json: max difference 3.3e-5
// between the AVX2 and AVX-512 kernels). radiant therefore asks for the AVX2
// kernels, the same code on every x86-64 CPU that has AVX2 (the x86-64-v3
// level); no speed difference against AVX-512 was measured
// (docs/performance.md#embree-kernels). Only on a CPU without AVX2 does the
// device fall back to Embree's own choice, and the render says so.
constexpr const char* kPinnedKernels = "avx2";

void bump(std::atomic<uint64_t>& c, uint64_t n = 1) {
  c.store(c.load(std::memory_order_relaxed) + n, std::memory_order_relaxed);
}

}  // namespace

struct EmbreeScene::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  bool pinned = false;  // the kernels are kPinnedKernels, not Embree's own choice
  double build_seconds = 0.0;
  std::array<CounterSlot, kCounterSlots> counters;

  CounterSlot& slot() {
    const int index = tbb::this_task_arena::current_thread_index();
    return counters[index >= 0 ? size_t(index) % (kCounterSlots - 1) : kCounterSlots - 1];
  }
  // Errors are stored by the callback (never thrown through Embree) and
  // turned into exceptions at the next API boundary.
  std::mutex error_mutex;
  std::string first_error;

  void throw_if_error(const char* what) {
    std::lock_guard lock(error_mutex);
    if (!first_error.empty()) throw RenderError(std::string("Embree: ") + what + ": " + first_error);
  }
};

EmbreeScene::EmbreeScene() : m_impl(std::make_unique<Impl>()) {
  m_impl->device = rtcNewDevice((std::string("isa=") + kPinnedKernels).c_str());
  m_impl->pinned = m_impl->device != nullptr;
  if (!m_impl->pinned) m_impl->device = rtcNewDevice(nullptr);  // a CPU without AVX2
  if (!m_impl->device) {
    throw RenderError("Embree: cannot create a device (error " + std::to_string(int(rtcGetDeviceError(nullptr))) + ")");
  }
  const auto on_error = [](void* user, RTCError code, const char* message) {
    auto* impl = static_cast<Impl*>(user);
    std::lock_guard lock(impl->error_mutex);
    if (impl->first_error.empty()) {
      impl->first_error = message ? message : ("error code " + std::to_string(int(code)));
    }
  };
  rtcSetDeviceErrorFunction(m_impl->device, on_error, m_impl.get());
  m_impl->scene = rtcNewScene(m_impl->device);
  rtcSetSceneBuildQuality(m_impl->scene, RTC_BUILD_QUALITY_HIGH);
  rtcSetSceneFlags(m_impl->scene, RTC_SCENE_FLAG_ROBUST);
  m_impl->throw_if_error("creating the scene");
}

const char* EmbreeScene::kernels() const { return m_impl->pinned ? kPinnedKernels : "the CPU's own (no AVX2)"; }

bool EmbreeScene::kernels_pinned() const { return m_impl->pinned; }

EmbreeScene::~EmbreeScene() {
  if (m_impl->scene) rtcReleaseScene(m_impl->scene);
  if (m_impl->device) rtcReleaseDevice(m_impl->device);
}

unsigned EmbreeScene::add_triangles(std::span<const Vec3> positions, std::span<const uint32_t> indices,
                                    unsigned mask) {
  static_assert(sizeof(Vec3) == 3 * sizeof(float));
  RTCGeometry geom = rtcNewGeometry(m_impl->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  // Embree may read 16 bytes at the last vertex; callers pad positions by one
  // element (TriangleMesh does), which is why the count passed is size().
  rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, positions.data(), 0,
                             sizeof(Vec3), positions.size());
  rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, indices.data(), 0,
                             3 * sizeof(uint32_t), indices.size() / 3);
  rtcSetGeometryMask(geom, mask);
  rtcCommitGeometry(geom);
  const unsigned id = rtcAttachGeometry(m_impl->scene, geom);
  rtcReleaseGeometry(geom);
  m_impl->throw_if_error("adding a triangle mesh");
  return id;
}

unsigned EmbreeScene::add_sphere(Vec3 center, float radius, unsigned mask) {
  RTCGeometry geom = rtcNewGeometry(m_impl->device, RTC_GEOMETRY_TYPE_SPHERE_POINT);
  auto* v = static_cast<float*>(
      rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, 4 * sizeof(float), 1));
  if (v) {
    v[0] = center.x;
    v[1] = center.y;
    v[2] = center.z;
    v[3] = radius;
  }
  rtcSetGeometryMask(geom, mask);
  rtcCommitGeometry(geom);
  const unsigned id = rtcAttachGeometry(m_impl->scene, geom);
  rtcReleaseGeometry(geom);
  m_impl->throw_if_error("adding a sphere");
  return id;
}

void EmbreeScene::commit() {
  const auto start = std::chrono::steady_clock::now();
  rtcCommitScene(m_impl->scene);
  m_impl->build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  m_impl->throw_if_error("building the scene");
}

double EmbreeScene::build_seconds() const { return m_impl->build_seconds; }

RayCounts EmbreeScene::ray_counts() const {
  RayCounts sum;
  for (const CounterSlot& s : m_impl->counters) {
    sum.closest += s.closest.load(std::memory_order_relaxed);
    sum.occluded += s.occluded.load(std::memory_order_relaxed);
  }
  return sum;
}

static RTCRayHit to_embree(const Ray& ray) {
  RTCRayHit rh;
  rh.ray.org_x = ray.o.x;
  rh.ray.org_y = ray.o.y;
  rh.ray.org_z = ray.o.z;
  rh.ray.dir_x = ray.d.x;
  rh.ray.dir_y = ray.d.y;
  rh.ray.dir_z = ray.d.z;
  rh.ray.tnear = ray.tnear;
  rh.ray.tfar = ray.tfar;
  rh.ray.time = 0.0f;
  rh.ray.mask = ray.mask;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  return rh;
}

static RayHit from_embree(const RTCRayHit& rh) {
  RayHit hit;
  if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
    hit.t = rh.ray.tfar;
    hit.geom_id = rh.hit.geomID;
    hit.prim_id = rh.hit.primID;
    hit.uv = {rh.hit.u, rh.hit.v};
    hit.ng = {rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z};
  }
  return hit;
}

RayHit EmbreeScene::intersect(const Ray& ray) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh = to_embree(ray);
  rtcIntersect1(m_impl->scene, &context, &rh);
  bump(m_impl->slot().closest);
  return from_embree(rh);
}

const char* to_string(TraceMode mode) {
  switch (mode) {
    case TraceMode::Single: return "single";
    case TraceMode::Packet8: return "packet8";
    case TraceMode::Packet16: return "packet16";
    case TraceMode::Stream: return "stream";
  }
  return "?";
}

namespace {

// Packets of W rays in Embree's structure-of-arrays layout; lanes past the
// end of the batch are switched off in `valid` and repeat the first ray.
// The fields every lane shares are written as whole arrays (the compiler
// turns those loops into vector stores); a full packet has no per-lane
// test. Any-hit queries leave the hit fields alone (load_rays).
template <int W, typename RayW>
void load_rays(std::span<const Ray> rays, size_t first, RayW& p, int* valid) {
  const size_t n = std::min<size_t>(W, rays.size() - first);
  for (size_t k = 0; k < W; ++k) {
    const Ray& r = rays[first + (k < n ? k : 0)];
    p.org_x[k] = r.o.x;
    p.org_y[k] = r.o.y;
    p.org_z[k] = r.o.z;
    p.dir_x[k] = r.d.x;
    p.dir_y[k] = r.d.y;
    p.dir_z[k] = r.d.z;
    p.tnear[k] = r.tnear;
    p.tfar[k] = r.tfar;
    p.mask[k] = r.mask;
  }
  for (int k = 0; k < W; ++k) {
    valid[k] = size_t(k) < n ? -1 : 0;
    p.time[k] = 0.0f;
    p.id[k] = unsigned(k);
    p.flags[k] = 0;
  }
}

template <int W, typename RayHitW>
void load_packet(std::span<const Ray> rays, size_t first, RayHitW& p, int* valid) {
  load_rays<W>(rays, first, p.ray, valid);
  for (int k = 0; k < W; ++k) {
    p.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
    p.hit.primID[k] = RTC_INVALID_GEOMETRY_ID;
    p.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
  }
}

template <int W, typename RayHitW>
void store_packet(const RayHitW& p, size_t first, std::span<RayHit> hits) {
  for (int k = 0; k < W && first + k < hits.size(); ++k) {
    RayHit& h = hits[first + k];
    h = RayHit{};
    if (p.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID) continue;
    h.t = p.ray.tfar[k];
    h.geom_id = p.hit.geomID[k];
    h.prim_id = p.hit.primID[k];
    h.uv = {p.hit.u[k], p.hit.v[k]};
    h.ng = {p.hit.Ng_x[k], p.hit.Ng_y[k], p.hit.Ng_z[k]};
  }
}

// Packets of 8 or 16: the widths differ only in their Embree types and calls.
template <int W>
using RayHitPacket = std::conditional_t<W == 8, RTCRayHit8, RTCRayHit16>;
template <int W>
using RayPacket = std::conditional_t<W == 8, RTCRay8, RTCRay16>;

template <int W>
void intersect_packets(RTCScene scene, RTCIntersectContext* context, std::span<const Ray> rays,
                       std::span<RayHit> hits) {
  for (size_t i = 0; i < rays.size(); i += W) {
    alignas(4 * W) int valid[W];
    alignas(4 * W) RayHitPacket<W> p;
    load_packet<W>(rays, i, p, valid);
    if constexpr (W == 8) {
      rtcIntersect8(valid, scene, context, &p);
    } else {
      rtcIntersect16(valid, scene, context, &p);
    }
    store_packet<W>(p, i, hits);
  }
}

template <int W>
void occluded_packets(RTCScene scene, RTCIntersectContext* context, std::span<const Ray> rays,
                      std::span<uint8_t> blocked) {
  for (size_t i = 0; i < rays.size(); i += W) {
    alignas(4 * W) int valid[W];
    alignas(4 * W) RayPacket<W> p;
    load_rays<W>(rays, i, p, valid);
    if constexpr (W == 8) {
      rtcOccluded8(valid, scene, context, &p);
    } else {
      rtcOccluded16(valid, scene, context, &p);
    }
    for (size_t k = 0; k < W && i + k < rays.size(); ++k) blocked[i + k] = p.tfar[k] == -kInfinity;
  }
}

}  // namespace

void EmbreeScene::intersect(std::span<const Ray> rays, std::span<RayHit> hits, TraceMode mode,
                            bool coherent) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
  switch (mode) {
    case TraceMode::Single:
      for (size_t i = 0; i < rays.size(); ++i) {
        RTCRayHit rh = to_embree(rays[i]);
        rtcIntersect1(m_impl->scene, &context, &rh);
        hits[i] = from_embree(rh);
      }
      break;
    case TraceMode::Packet8: intersect_packets<8>(m_impl->scene, &context, rays, hits); break;
    case TraceMode::Packet16: intersect_packets<16>(m_impl->scene, &context, rays, hits); break;
    case TraceMode::Stream: {
      std::vector<RTCRayHit> batch(rays.size());
      for (size_t i = 0; i < rays.size(); ++i) batch[i] = to_embree(rays[i]);
      rtcIntersect1M(m_impl->scene, &context, batch.data(), unsigned(batch.size()), sizeof(RTCRayHit));
      for (size_t i = 0; i < rays.size(); ++i) hits[i] = from_embree(batch[i]);
      break;
    }
  }
  bump(m_impl->slot().closest, rays.size());
}

void EmbreeScene::intersect(std::span<const Ray> rays, std::span<HitLanes16> packets, bool coherent) const {
  static_assert(RTC_INVALID_GEOMETRY_ID == RayHit::kNoHit);
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
  constexpr size_t W = HitLanes16::kWidth;
  for (size_t i = 0, j = 0; i < rays.size(); i += W, ++j) {
    alignas(4 * W) int valid[W];
    alignas(4 * W) RTCRayHit16 p;
    load_packet<W>(rays, i, p, valid);
    rtcIntersect16(valid, m_impl->scene, &context, &p);
    // Whole arrays (memcpy: u and v of the lanes that missed were never
    // written).
    HitLanes16& out = packets[j];
    std::memcpy(out.t, p.ray.tfar, sizeof(out.t));
    std::memcpy(out.u, p.hit.u, sizeof(out.u));
    std::memcpy(out.v, p.hit.v, sizeof(out.v));
    std::memcpy(out.geom_id, p.hit.geomID, sizeof(out.geom_id));
    std::memcpy(out.prim_id, p.hit.primID, sizeof(out.prim_id));
  }
  bump(m_impl->slot().closest, rays.size());
}

void EmbreeScene::occluded(std::span<const Ray> rays, std::span<uint8_t> blocked, TraceMode mode) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
  switch (mode) {
    case TraceMode::Single:
      for (size_t i = 0; i < rays.size(); ++i) {
        RTCRayHit rh = to_embree(rays[i]);
        rtcOccluded1(m_impl->scene, &context, &rh.ray);
        blocked[i] = rh.ray.tfar == -kInfinity;
      }
      break;
    case TraceMode::Packet8: occluded_packets<8>(m_impl->scene, &context, rays, blocked); break;
    case TraceMode::Packet16: occluded_packets<16>(m_impl->scene, &context, rays, blocked); break;
    case TraceMode::Stream: {
      std::vector<RTCRay> batch(rays.size());
      for (size_t i = 0; i < rays.size(); ++i) batch[i] = to_embree(rays[i]).ray;
      rtcOccluded1M(m_impl->scene, &context, batch.data(), unsigned(batch.size()), sizeof(RTCRay));
      for (size_t i = 0; i < rays.size(); ++i) blocked[i] = batch[i].tfar == -kInfinity;
      break;
    }
  }
  bump(m_impl->slot().occluded, rays.size());
}

// RayLanes16 is RTCRay16 field for field, so a packet is traced as it is.
static_assert(sizeof(RayLanes16) == sizeof(RTCRay16) && alignof(RayLanes16) >= alignof(RTCRay16));
static_assert(offsetof(RayLanes16, org_x) == offsetof(RTCRay16, org_x) &&
              offsetof(RayLanes16, org_y) == offsetof(RTCRay16, org_y) &&
              offsetof(RayLanes16, org_z) == offsetof(RTCRay16, org_z) &&
              offsetof(RayLanes16, tnear) == offsetof(RTCRay16, tnear) &&
              offsetof(RayLanes16, dir_x) == offsetof(RTCRay16, dir_x) &&
              offsetof(RayLanes16, dir_y) == offsetof(RTCRay16, dir_y) &&
              offsetof(RayLanes16, dir_z) == offsetof(RTCRay16, dir_z) &&
              offsetof(RayLanes16, time) == offsetof(RTCRay16, time) &&
              offsetof(RayLanes16, tfar) == offsetof(RTCRay16, tfar) &&
              offsetof(RayLanes16, mask) == offsetof(RTCRay16, mask) &&
              offsetof(RayLanes16, id) == offsetof(RTCRay16, id) &&
              offsetof(RayLanes16, flags) == offsetof(RTCRay16, flags));

RayLanes16::RayLanes16() {
  for (size_t k = 0; k < kWidth; ++k) {
    set(k, Ray{});
    time[k] = 0.0f;
    id[k] = unsigned(k);
    flags[k] = 0;
  }
}

Ray RayLanes16::ray(size_t lane) const {
  Ray r;
  r.o = Vec3(org_x[lane], org_y[lane], org_z[lane]);
  r.d = Vec3(dir_x[lane], dir_y[lane], dir_z[lane]);
  r.tnear = tnear[lane];
  r.tfar = tfar[lane];
  r.mask = mask[lane];
  return r;
}

void EmbreeScene::occluded(std::span<RayLanes16> packets, size_t count, std::span<uint8_t> blocked) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
  constexpr size_t W = RayLanes16::kWidth;
  for (size_t i = 0, j = 0; i < count; i += W, ++j) {
    RayLanes16& p = packets[j];
    const size_t n = std::min(W, count - i);
    alignas(4 * W) int valid[W];
    for (size_t k = 0; k < W; ++k) valid[k] = k < n ? -1 : 0;
    // The unused lanes get a real ray, not just a cleared valid flag: the
    // pinned AVX2 device has no native 16-wide kernels (rtcOccluded16's
    // documentation) and traces the packet through its stream path, which
    // was seen to trace every lane (OccludedPacketsMatchRays still passed
    // with all lanes switched off); their answers are dropped.
    for (size_t k = n; k < W; ++k) p.set(k, p.ray(0));
    rtcOccluded16(valid, m_impl->scene, &context, reinterpret_cast<RTCRay16*>(&p));
    for (size_t k = 0; k < n; ++k) blocked[i + k] = p.tfar[k] == -kInfinity;
  }
  bump(m_impl->slot().occluded, count);
}

bool EmbreeScene::occluded(const Ray& ray) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh = to_embree(ray);
  rtcOccluded1(m_impl->scene, &context, &rh.ray);
  bump(m_impl->slot().occluded);
  return rh.ray.tfar == -kInfinity;
}

}  // namespace radiant
