// One triangle mesh in a bare Embree scene, outside radiant's EmbreeScene:
// what the tests of src/accel/ compare radiant's hits with (the one place
// besides src/accel/ that calls Embree).
#pragma once

#include <radiant/embree_scene.h>
#include <radiant/math.h>

#include <cstdint>
#include <span>
#include <vector>

namespace radiant::test {

// The closest hit of every ray (rtcIntersect1) against the mesh, built with
// build quality high as radiant's is, with RTC_SCENE_FLAG_ROBUST or without,
// on a device created with `device_config` (nullptr: Embree's defaults).
// Empty when Embree cannot create that device (e.g. an ISA the CPU lacks).
std::vector<RayHit> bare_embree_hits(const char* device_config, bool robust, std::span<const Vec3> positions,
                                     std::span<const uint32_t> indices, const std::vector<Ray>& rays);

}  // namespace radiant::test
