// A file's bytes, read once for everything that needs them. An OBJ used to be
// read four times on its way into a scene (the resume digest, the line
// checks, the MTL list, tinyobjloader); now it is read once into memory and
// all of them work on the same bytes (docs/performance.md, "Start-up and
// load").
#pragma once

#include <string>
#include <string_view>

namespace radiant {

class FileBytes {
 public:
  // Throws InputError "<where>: <path>: cannot open: <reason>" (or "read
  // error: ...", among them a file whose size changed while it was read).
  FileBytes(const std::string& path, const std::string& where);
  ~FileBytes();
  FileBytes(const FileBytes&) = delete;
  FileBytes& operator=(const FileBytes&) = delete;

  // Valid while this object lives.
  std::string_view view() const { return {m_data, m_size}; }

 private:
  void release() noexcept;

  // Linux, a regular file: one block of its size (allocate_large: huge
  // pages, a fault per 2 MiB), filled by pread. Elsewhere, and for an empty
  // file or one that is not regular: m_copy.
  const char* m_data = nullptr;
  size_t m_size = 0;
  char* m_block = nullptr;
  size_t m_block_size = 0;
  std::string m_copy;
};

// Splits text into lines as the OBJ checks count them: at '\n', without the
// line's trailing '\r's; a last line without '\n' counts, an empty tail
// does not.
class TextLines {
 public:
  explicit TextLines(std::string_view text) : m_rest(text) {}
  bool next(std::string_view* line);
  size_t number() const { return m_number; }  // of the line next() gave last, from 1

 private:
  std::string_view m_rest;
  size_t m_number = 0;
};

}  // namespace radiant
