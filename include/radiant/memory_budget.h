// Whether a render (or an image to be read) fits in memory, checked before
// the allocation is tried: an absurd resolution is bad input (exit status 2,
// one line naming the field), not a crash or an out-of-memory kill half-way
// (docs/bad_input.md).
#pragma once

#include <cstdint>
#include <string>

namespace radiant {

// What one pixel of a render holds, in bytes, for the progressive film:
// - its PixelState and PixelExtras (film.h): Welford's RGB mean and
//   squared deviations, the sample count and the pass target in one 64-byte
//   line; beside it the albedo, normal and depth sums (7 doubles) and the two
//   adaptive control-variate masks (64 bits each): 136 (a test checks it
//   against sizeof(PixelState) + sizeof(PixelExtras));
// - the output image, 4 bytes (float) per output channel (3 + AOV channels);
// - the same again for the interleaved buffer the image writer fills;
// - the checkpoint's state channels: each double as two 32-bit channels,
//   plus the count and the target, and the two masks as two 32-bit
//   channels each (written only where some pixel saw penumbra under
//   --cv-samples adaptive), 32 * 4 = 128;
// - with R > 1 replicates, R RGB sums in double in the film and again in
//   the checkpoint buffer (kBytesPerReplicate each).
inline constexpr uint64_t kAccumulatorBytesPerPixel = 136;
inline constexpr uint64_t kCheckpointBytesPerPixel = 32 * 4;
inline constexpr uint64_t kBytesPerOutputChannel = 4;  // float, in the image and again in the write buffer
// With R > 1 replicates, each pixel also keeps R RGB sums in double, in the
// film and again in the checkpoint buffer: 2 * 24 * R bytes.
inline constexpr uint64_t kBytesPerReplicate = 2 * 3 * 8;

// The bytes a width x height render with `aov_channels` extra output
// channels and `replicates` replicates needs (the figures above). Negative
// arguments count as 0; a product that does not fit in 64 bits gives
// UINT64_MAX.
uint64_t render_memory_bytes(int width, int height, int aov_channels, int replicates = 1);

// The memory this process may still allocate: /proc/meminfo's MemAvailable
// (falling back to sysconf's physical pages when it cannot be read), and no
// more than what a cgroup memory limit leaves.
uint64_t available_memory_bytes();

// Throws InputError "<where>: <W>x<H> pixels need <X> GiB, more than the <Y>
// GiB of memory available" when render_memory_bytes() exceeds
// available_memory_bytes(). `where` names the field:
// "scene.json:LINE:COLUMN: camera.resolution" or "--resolution".
void check_render_memory(int width, int height, int aov_channels, const std::string& where, int replicates = 1);

// Throws InputError "<where>: <what> needs <X> GiB, more than the <Y> GiB of
// memory available" when `bytes` exceeds available_memory_bytes() (an image
// whose header claims more pixels than the machine can hold).
void check_allocation(uint64_t bytes, const std::string& what, const std::string& where);

// check_allocation for an image file whose header claims width x height
// pixels of `channels` channels, read as floats and kept again as the
// Image's planes (2 floats per pixel and channel, the product saturating):
// "<path>: <W>x<H> pixels of <C> channels needs ...".
void check_image_allocation(uint64_t width, uint64_t height, uint64_t channels, const std::string& path);

}  // namespace radiant
