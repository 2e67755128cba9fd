#include "io/file_bytes.h"

#include <radiant/error.h>
#include <radiant/large_buffer.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <new>
#include <string>

#if defined(__linux__)
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#endif

namespace radiant {

#if defined(__linux__)

FileBytes::FileBytes(const std::string& path, const std::string& where) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw InputError(where + ": " + path + ": cannot open: " + std::strerror(errno));
  const auto fail = [&](const std::string& reason) {
    ::close(fd);
    release();
    throw InputError(where + ": " + path + ": read error: " + reason);
  };
  struct stat st {};
  if (::fstat(fd, &st) != 0) fail(std::strerror(errno));
  if (S_ISREG(st.st_mode) && st.st_size > 0) {
    // One read into one block of the file's size (huge pages when large).
    // Not a mapping: a file another process truncates while it is mapped
    // turns every later access past its new end into SIGBUS, a crash.
    const size_t size = size_t(st.st_size);
    try {
      m_block = static_cast<char*>(allocate_large(size));
    } catch (const std::bad_alloc&) {
      fail("not enough memory for its " + std::to_string(size) + " bytes");
    }
    m_block_size = size;
    size_t got = 0;
    while (got < size) {
      const ssize_t n = ::pread(fd, m_block + got, size - got, off_t(got));
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) fail(std::strerror(errno));
      if (n == 0) break;
      got += size_t(n);
    }
    // A file written while it is read gives bytes that are not the file.
    struct stat after {};
    if (::fstat(fd, &after) != 0) fail(std::strerror(errno));
    if (got != size || size_t(after.st_size) != size)
      fail("the file changed while it was read (" + std::to_string(size) + " bytes, then " +
           std::to_string(got == size ? size_t(after.st_size) : got) + ")");
    m_data = m_block;
    m_size = size;
  } else {
    // Not a plain file (a pipe, a directory: EISDIR), or an empty one.
    char buffer[1 << 16];
    for (;;) {
      const ssize_t n = ::read(fd, buffer, sizeof buffer);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) fail(std::strerror(errno));
      if (n == 0) break;
      m_copy.append(buffer, size_t(n));
    }
    m_data = m_copy.data();
    m_size = m_copy.size();
  }
  ::close(fd);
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

#endif

FileBytes::~FileBytes() { release(); }

void FileBytes::release() noexcept {
  if (m_block) free_large(m_block, m_block_size);
  m_block = nullptr;
  m_block_size = 0;
}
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
