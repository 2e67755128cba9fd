#include "io/file_bytes.h"

#include <radiant/error.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>

#if defined(__linux__)
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#endif

namespace radiant {

#if defined(__linux__)

FileBytes::FileBytes(const std::string& path, const std::string& where) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw InputError(where + ": " + path + ": cannot open: " + std::strerror(errno));
  const auto fail = [&](int err) {
    ::close(fd);
    throw InputError(where + ": " + path + ": read error: " + std::strerror(err));
  };
  struct stat st {};
  if (::fstat(fd, &st) != 0) fail(errno);
  if (S_ISREG(st.st_mode) && st.st_size > 0) {
    m_size = size_t(st.st_size);
    void* map = ::mmap(nullptr, m_size, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
    if (map == MAP_FAILED) fail(errno);
    m_map = map;
    m_data = static_cast<const char*>(map);
  } else {
    // Not a plain file (a pipe, a directory: EISDIR), or an empty one.
    char buffer[1 << 16];
    for (;;) {
      const ssize_t got = ::read(fd, buffer, sizeof buffer);
      if (got < 0 && errno == EINTR) continue;
      if (got < 0) fail(errno);
      if (got == 0) break;
      m_copy.append(buffer, size_t(got));
    }
    m_data = m_copy.data();
    m_size = m_copy.size();
  }
  ::close(fd);
}

FileBytes::~FileBytes() {
  if (m_map) ::munmap(m_map, m_size);
}

#else

FileBytes::FileBytes(const std::string& path, const std::string& where) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(where + ": " + path + ": cannot open: " + std::strerror(errno));
  m_copy.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(where + ": " + path + ": read error");
  m_data = m_copy.data();
  m_size = m_copy.size();
}

FileBytes::~FileBytes() = default;

#endif

bool TextLines::next(std::string_view* line) {
  if (m_rest.empty()) return false;
  const size_t newline = m_rest.find('\n');
  std::string_view l = m_rest.substr(0, newline);
  m_rest.remove_prefix(newline == std::string_view::npos ? m_rest.size() : newline + 1);
  while (!l.empty() && l.back() == '\r') l.remove_suffix(1);
  *line = l;
  ++m_number;
  return true;
}

}  // namespace radiant
