#include "io/output_file.h"

#include <radiant/error.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>

namespace radiant {

namespace fs = std::filesystem;

namespace {

std::string os_reason(int err) { return std::strerror(err); }

fs::path directory_of(const fs::path& p) { return p.parent_path().empty() ? fs::path(".") : p.parent_path(); }

// Follows symbolic links (at most 40, as the kernel does) to the file they
// name, which need not exist yet. Throws InputError for a loop.
fs::path follow_links(const fs::path& path, const std::string& where) {
  fs::path p = path;
  for (int hops = 0; hops < 40; ++hops) {
    struct stat st {};
    if (::lstat(p.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return p;
    std::error_code ec;
    const fs::path link = fs::read_symlink(p, ec);
    if (ec) throw InputError(where + "cannot read the symbolic link: " + ec.message());
    p = link.is_absolute() ? link : directory_of(p) / link;
  }
  throw InputError(where + "too many levels of symbolic links");
}

// Creates and removes a file in `dir`, the only sure way to know that the
// output can be created there.
void try_create_in(const fs::path& dir, const std::string& where) {
  const fs::path probe = dir / (".radiant-" + std::to_string(::getpid()) + "-probe");
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) {
    const int err = errno;
    throw InputError(where + "cannot create a file in " + dir.string() + ": " + os_reason(err));
  }
  ::close(fd);
  ::unlink(probe.c_str());
}

void check_regular(OutputFile& out, const struct stat& st, const std::string& where) {
  out.exists = true;
  out.mode = st.st_mode & 07777;
  // Root may write anything, so the permission bits decide, not access().
  if ((st.st_mode & (S_IWUSR | S_IWGRP | S_IWOTH)) == 0)
    throw InputError(where + "the file is read-only; radiant does not replace it");
  if (::access(out.target.c_str(), W_OK) != 0) {
    const int err = errno;
    throw InputError(where + "cannot write the file: " + os_reason(err));
  }
}

// Writes all of `data` to `fd`, retrying short writes. Returns errno or 0.
int write_all(int fd, const char* data, size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    data += n;
    size -= size_t(n);
  }
  return 0;
}

// Copies the file `tmp` into the open descriptor `fd`. Returns errno or 0.
int copy_into(const fs::path& tmp, int fd) {
  const int in = ::open(tmp.c_str(), O_RDONLY | O_CLOEXEC);
  if (in < 0) return errno;
  char buffer[1 << 16];
  int err = 0;
  for (;;) {
    const ssize_t n = ::read(in, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) err = errno;
    if (n <= 0) break;
    if ((err = write_all(fd, buffer, size_t(n))) != 0) break;
  }
  ::close(in);
  return err;
}

}  // namespace

OutputFile resolve_output(const std::string& path, const std::string& flag, bool allow_dash) {
  const std::string where = flag + ": " + path + ": ";
  if (path.empty()) throw InputError(flag + ": empty file name");
  OutputFile out;
  out.path = path;
  if ((allow_dash && path == "-") || path == "/dev/stdout" || path == "/dev/stderr") {
    out.kind = OutputKind::Descriptor;
    out.fd = path == "/dev/stderr" ? 2 : 1;
    out.target = path;
    return out;
  }
  out.target = follow_links(path, where);
  struct stat st {};
  if (::stat(out.target.c_str(), &st) != 0) {
    const int err = errno;
    if (err != ENOENT) throw InputError(where + os_reason(err));
    // A new file: its directory must exist and take it.
    const fs::path dir = directory_of(out.target);
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) throw InputError(where + "directory " + dir.string() + " does not exist");
    try_create_in(dir, where);
    return out;
  }
  if (S_ISDIR(st.st_mode)) throw InputError(where + "is a directory");
  if (S_ISREG(st.st_mode)) {
    check_regular(out, st, where);
    try_create_in(directory_of(out.target), where);
    return out;
  }
  if (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode)) {
    if (::access(out.target.c_str(), W_OK) != 0) {
      const int err = errno;
      throw InputError(where + "cannot write the " + (S_ISFIFO(st.st_mode) ? "FIFO: " : "device: ") + os_reason(err));
    }
    out.kind = OutputKind::Stream;
    return out;
  }
  throw InputError(where + (S_ISBLK(st.st_mode) ? "is a block device" : "is a socket or other special file") +
                   "; radiant writes regular files, character devices and FIFOs only");
}

fs::path temporary_for(const OutputFile& out) {
  const std::string prefix = ".radiant-" + std::to_string(::getpid()) + "-";
  const std::string name = out.kind == OutputKind::Descriptor ? "stdout" : out.target.filename().string();
  if (out.kind == OutputKind::Replace) return directory_of(out.target) / (prefix + name);
  // The extension stays last, so the temporary reads as the format it holds.
  const std::string suffix = "-" + name;
  std::string pattern = (fs::temp_directory_path() / (prefix + "XXXXXX")).string() + suffix;
  const int fd = ::mkstemps(pattern.data(), int(suffix.size()));
  if (fd < 0) {
    const int err = errno;
    throw RenderError(out.path + ": cannot create a temporary file in " + fs::temp_directory_path().string() + ": " +
                      os_reason(err));
  }
  ::close(fd);
  return pattern;
}

void commit_output(const OutputFile& out, const fs::path& tmp) {
  if (out.kind == OutputKind::Replace) {
    if (out.exists) ::chmod(tmp.c_str(), out.mode);
    if (::rename(tmp.c_str(), out.target.c_str()) != 0) {
      const int err = errno;
      ::unlink(tmp.c_str());
      throw RenderError(out.path + ": cannot move the finished file into place: " + os_reason(err));
    }
    return;
  }
  // A device or FIFO is opened as it is: never created, truncated or replaced.
  int fd = out.fd;
  std::fflush(nullptr);  // what went to stdout or stderr before comes first
  if (out.kind == OutputKind::Stream) fd = ::open(out.target.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
  int err = fd < 0 ? errno : copy_into(tmp, fd);
  if (out.kind == OutputKind::Stream && fd >= 0 && ::close(fd) != 0 && err == 0) err = errno;
  ::unlink(tmp.c_str());
  if (err != 0) throw RenderError(out.path + ": writing failed: " + os_reason(err));
}

void write_text_output(const OutputFile& out, const std::string& text) {
  const fs::path tmp = temporary_for(out);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  int err = fd < 0 ? errno : write_all(fd, text.data(), text.size());
  if (fd >= 0 && ::close(fd) != 0 && err == 0) err = errno;
  if (err != 0) {
    ::unlink(tmp.c_str());
    throw RenderError(out.path + ": writing failed: " + os_reason(err));
  }
  commit_output(out, tmp);
}

void remove_stale_temporaries(const fs::path& dir) {
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind(".radiant-", 0) != 0) continue;
    const size_t digits_end = name.find_first_not_of("0123456789", 9);
    if (digits_end == 9 || digits_end == std::string::npos || name[digits_end] != '-' || digits_end - 9 > 9) continue;
    const pid_t pid = pid_t(std::atol(name.substr(9, digits_end - 9).c_str()));
    // kill(pid, 0) fails with ESRCH only when no such process exists (EPERM:
    // it runs, as another user).
    if (pid <= 0 || ::kill(pid, 0) == 0 || errno != ESRCH) continue;
    struct stat st {};
    if (::lstat(it->path().c_str(), &st) == 0 && S_ISREG(st.st_mode)) ::unlink(it->path().c_str());
  }
}

std::optional<FileIdentity> file_identity(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) return FileIdentity{st.st_dev, st.st_ino, {}};
  // Not there yet: the directory it would be created in, and its name.
  const fs::path target = follow_links(path, path + ": ");
  if (::stat(directory_of(target).c_str(), &st) != 0) return std::nullopt;
  return FileIdentity{st.st_dev, st.st_ino, target.filename().string()};
}

void check_outputs_differ(const std::vector<NamedPath>& outputs, const std::vector<NamedPath>& inputs) {
  std::vector<std::pair<FileIdentity, const NamedPath*>> seen;
  for (const NamedPath& in : inputs)
    if (const auto id = file_identity(in.path)) seen.emplace_back(*id, &in);
  for (const NamedPath& out : outputs) {
    if (out.path.empty() || out.path == "-" || out.path == "/dev/stdout" || out.path == "/dev/stderr") continue;
    struct stat st {};
    if (::stat(out.path.c_str(), &st) == 0 && (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode))) continue;
    const auto id = file_identity(out.path);
    if (!id) continue;
    for (const auto& [other, named] : seen)
      if (other == *id)
        throw InputError(out.role + ": " + out.path + ": is the same file as " + named->role + " (" + named->path +
                         "); radiant does not write over it");
    seen.emplace_back(*id, &out);
  }
}

std::vector<OutputFile> prepare_outputs(const std::vector<NamedPath>& outputs, const std::vector<NamedPath>& inputs,
                                        bool allow_dash) {
  check_outputs_differ(outputs, inputs);
  std::vector<OutputFile> files;
  for (const NamedPath& out : outputs) {
    if (out.path.empty()) {
      files.emplace_back();
      continue;
    }
    files.push_back(resolve_output(out.path, out.role, allow_dash));
    if (files.back().kind == OutputKind::Replace) remove_stale_temporaries(directory_of(files.back().target));
  }
  return files;
}

}  // namespace radiant
