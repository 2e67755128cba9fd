// How radiant writes a file the user names (docs/command_line.md, "Output
// files"): every image, preview, statistics file, heatmap, CSV, JSON and
// chart goes through here.
// - A regular file or a new path is written under a temporary name in its
//   own directory and renamed over it when complete (keeping the old file's
//   permission bits). A read-only file is refused, never replaced.
// - A symbolic link is written through, as editors do: its target is the
//   file written (replaced as above, or created); the link stays.
// - A character device or a FIFO is written into directly, never replaced.
//   "-" (where allowed), /dev/stdout and /dev/stderr are the process's own
//   standard output and error.
// - Anything else (a directory, a block device, a socket) is refused.
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace radiant {

enum class OutputKind { Replace, Stream, Descriptor };

struct OutputFile {
  std::string path;              // as the user gave it, for messages
  std::filesystem::path target;  // the file written: symbolic links followed
  OutputKind kind = OutputKind::Replace;
  int fd = -1;                   // Descriptor: 1 (stdout) or 2 (stderr)
  bool exists = false;           // Replace: a regular file is there already
  unsigned mode = 0;             // its permission bits, given to the replacement
};

// Decides how `path` is written and checks, before any work is done, that it
// can be: a new file can be created in its directory (tried for real), an
// existing one is writable and not read-only. Throws InputError
// "flag: path: why", the reason from the OS where there is one.
OutputFile resolve_output(const std::string& path, const std::string& flag, bool allow_dash = false);

// Where the content is written before commit_output(): a temporary
// ".radiant-PID-NAME" beside the target, or (devices, FIFOs, descriptors) a
// fresh temporary file in the system's temporary directory.
std::filesystem::path temporary_for(const OutputFile& out);

// Puts a finished temporary in place: renamed over the target, or its bytes
// copied into the device, FIFO or descriptor (and the temporary removed).
// Throws RenderError "path: the OS's reason".
void commit_output(const OutputFile& out, const std::filesystem::path& tmp);

// Writes `text` to the output (through a temporary, as above). Throws
// RenderError "path: the OS's reason".
void write_text_output(const OutputFile& out, const std::string& text);

// Removes, in `dir`, the temporaries ".radiant-PID-*" (regular files only)
// whose process PID no longer runs: what a killed run left behind. Never
// the files of a live process.
void remove_stale_temporaries(const std::filesystem::path& dir);

// One file, whatever the spelling (relative, "./", "..", symbolic or hard
// links): device and inode of the file, or of the directory a path that does
// not exist yet would be created in, with its name.
struct FileIdentity {
  dev_t dev = 0;
  ino_t ino = 0;
  std::string name;  // empty for an existing file
  bool operator==(const FileIdentity&) const = default;
};
std::optional<FileIdentity> file_identity(const std::string& path);

// A file with what it is to the command ("-o", "--heatmap", "the scene").
struct NamedPath {
  std::string role;
  std::string path;
};

// Throws InputError "ROLE: PATH: is the same file as WHAT (PATH)" when an
// output is the same file as an input or as another output (outputs that
// are devices or descriptors excepted).
void check_outputs_differ(const std::vector<NamedPath>& outputs, const std::vector<NamedPath>& inputs);

// What a command does before its work: check_outputs_differ(), then
// resolve_output() for each output (its role as the flag; empty paths
// skipped, "-" allowed where `allow_dash`), then remove_stale_temporaries()
// in the directory of each file to be replaced. Returns the outputs in
// order (an empty path gives an OutputFile with an empty path).
std::vector<OutputFile> prepare_outputs(const std::vector<NamedPath>& outputs, const std::vector<NamedPath>& inputs,
                                        bool allow_dash = false);

}  // namespace radiant
