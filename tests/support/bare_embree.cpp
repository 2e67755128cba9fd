#include "support/bare_embree.h"

#include <embree3/rtcore.h>

namespace radiant::test {

std::vector<RayHit> bare_embree_hits(const char* device_config, bool robust, std::span<const Vec3> positions,
                                     std::span<const uint32_t> indices, const std::vector<Ray>& rays) {
  RTCDevice device = rtcNewDevice(device_config);
  if (!device) return {};
  RTCScene scene = rtcNewScene(device);
  rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_HIGH);
  rtcSetSceneFlags(scene, robust ? RTC_SCENE_FLAG_ROBUST : RTC_SCENE_FLAG_NONE);
  RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, positions.data(), 0, sizeof(Vec3),
                             positions.size());
  rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, indices.data(), 0,
                             3 * sizeof(uint32_t), indices.size() / 3);
  rtcCommitGeometry(geom);
  rtcAttachGeometry(scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(scene);
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  std::vector<RayHit> hits;
  hits.reserve(rays.size());
  for (const Ray& r : rays) {
    RTCRayHit rh{};
    rh.ray.org_x = r.o.x, rh.ray.org_y = r.o.y, rh.ray.org_z = r.o.z;
    rh.ray.dir_x = r.d.x, rh.ray.dir_y = r.d.y, rh.ray.dir_z = r.d.z;
    rh.ray.tnear = r.tnear;
    rh.ray.tfar = r.tfar;
    rh.ray.mask = ~0u;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene, &context, &rh);
    RayHit h;
    if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
      h.t = rh.ray.tfar;
      h.geom_id = rh.hit.geomID;
      h.prim_id = rh.hit.primID;
      h.uv = Vec2(rh.hit.u, rh.hit.v);
      h.ng = Vec3(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z);
    }
    hits.push_back(h);
  }
  rtcReleaseScene(scene);
  rtcReleaseDevice(device);
  return hits;
}

}  // namespace radiant::test
