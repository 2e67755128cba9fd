#include <radiant/error.h>
#include <radiant/memory_budget.h>

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>

namespace radiant {

namespace {

constexpr uint64_t kSaturated = std::numeric_limits<uint64_t>::max();

// a * b, or UINT64_MAX when it does not fit.
uint64_t mul(uint64_t a, uint64_t b) {
  uint64_t r = 0;
  return __builtin_mul_overflow(a, b, &r) ? kSaturated : r;
}
uint64_t add(uint64_t a, uint64_t b) {
  uint64_t r = 0;
  return __builtin_add_overflow(a, b, &r) ? kSaturated : r;
}

uint64_t non_negative(int v) { return v > 0 ? static_cast<uint64_t>(v) : 0u; }

// "MemAvailable:   22781300 kB" from /proc/meminfo, in bytes; 0 if absent.
uint64_t meminfo_available() {
  std::ifstream in("/proc/meminfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("MemAvailable:", 0) != 0) continue;
    std::istringstream fields(line.substr(13));
    uint64_t kib = 0;
    std::string unit;
    if (!(fields >> kib)) return 0;
    fields >> unit;
    return unit == "kB" ? mul(kib, 1024u) : kib;
  }
  return 0;
}

// The first number in a one-line file ("max" or unreadable: 0, no limit).
uint64_t read_limit(const char* path) {
  std::ifstream in(path);
  uint64_t v = 0;
  if (!(in >> v)) return 0;
  return v;
}

// What a cgroup memory limit leaves (v2, then v1); UINT64_MAX without one.
uint64_t cgroup_headroom() {
  const struct {
    const char *limit, *usage;
  } files[] = {{"/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory.current"},
               {"/sys/fs/cgroup/memory/memory.limit_in_bytes", "/sys/fs/cgroup/memory/memory.usage_in_bytes"}};
  for (const auto& f : files) {
    const uint64_t limit = read_limit(f.limit);
    // cgroup v1 reports "no limit" as a huge page-rounded number.
    if (limit == 0 || limit >= (uint64_t(1) << 62)) continue;
    const uint64_t usage = read_limit(f.usage);
    return limit > usage ? limit - usage : 0;
  }
  return kSaturated;
}

// Bytes as GiB with three significant digits ("266", "21.7", "0.25").
std::string gib(uint64_t bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", double(bytes) / double(uint64_t(1) << 30));
  return buf;
}

}  // namespace

uint64_t render_memory_bytes(int width, int height, int aov_channels, int replicates) {
  const uint64_t channels = add(3u, non_negative(aov_channels));
  const uint64_t image_bytes = mul(2u * kBytesPerOutputChannel, channels);  // the image and the write buffer
  const uint64_t replicate_bytes = replicates > 1 ? mul(kBytesPerReplicate, uint64_t(replicates)) : 0u;
  const uint64_t per_pixel =
      add(add(add(kAccumulatorBytesPerPixel, kCheckpointBytesPerPixel), image_bytes), replicate_bytes);
  return mul(mul(non_negative(width), non_negative(height)), per_pixel);
}

uint64_t available_memory_bytes() {
  uint64_t available = meminfo_available();
  if (available == 0) {
    const long pages = ::sysconf(_SC_PHYS_PAGES), page_size = ::sysconf(_SC_PAGESIZE);
    if (pages > 0 && page_size > 0) available = mul(uint64_t(pages), uint64_t(page_size));
  }
  if (available == 0) return kSaturated;  // nothing known: do not refuse
  return std::min(available, cgroup_headroom());
}

void check_render_memory(int width, int height, int aov_channels, const std::string& where, int replicates) {
  const uint64_t need = render_memory_bytes(width, height, aov_channels, replicates);
  const uint64_t available = available_memory_bytes();
  if (need <= available) return;
  throw InputError(where + ": " + std::to_string(width) + "x" + std::to_string(height) + " pixels need " + gib(need) +
                   " GiB, more than the " + gib(available) + " GiB of memory available");
}

void check_allocation(uint64_t bytes, const std::string& what, const std::string& where) {
  const uint64_t available = available_memory_bytes();
  if (bytes <= available) return;
  throw InputError(where + ": " + what + " needs " + gib(bytes) + " GiB, more than the " + gib(available) +
                   " GiB of memory available");
}

void check_image_allocation(uint64_t width, uint64_t height, uint64_t channels, const std::string& path) {
  uint64_t bytes = 0;
  if (__builtin_mul_overflow(width, height, &bytes)) bytes = ~uint64_t(0);
  for (const uint64_t factor : {channels, uint64_t(2 * sizeof(float))})
    if (__builtin_mul_overflow(bytes, factor, &bytes)) bytes = ~uint64_t(0);
  check_allocation(bytes,
                   std::to_string(width) + "x" + std::to_string(height) + " pixels of " + std::to_string(channels) +
                       " channels",
                   path);
}

}  // namespace radiant
