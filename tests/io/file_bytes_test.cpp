// One read of an input file (io/file_bytes.h) for the digest, the OBJ checks
// and the parser: the bytes and lines are the file's, the in-memory digest is
// the file digest, and what the build records replaces a second read
// (docs/performance.md, "Start-up and load").
#include "app/binary_runner.h"
#include "io/file_bytes.h"
#include "io/scene_inputs.h"

#include <radiant/checkpoint.h>
#include <radiant/error.h>
#include <radiant/hash.h>
#include <radiant/scene_file.h>
#include <radiant/scene_loader.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace radiant::test {
namespace {

std::vector<std::string> lines_of(std::string_view text) {
  TextLines lines(text);
  std::vector<std::string> out;
  std::string_view line;
  while (lines.next(&line)) {
    out.emplace_back(line);
    EXPECT_EQ(lines.number(), out.size());
  }
  return out;
}

TEST(FileBytes, HoldsTheFileAndSplitsLinesAsTheObjChecksCountThem) {
  ScratchDir dir;
  const std::string text = "v 0 0 0\r\nv 1 0 0\n\nf 1 2 3\r\r";
  const auto path = dir.write("a.obj", text);
  const FileBytes bytes(path.string(), "test");
  EXPECT_EQ(bytes.view(), text);
  EXPECT_EQ(lines_of(bytes.view()), (std::vector<std::string>{"v 0 0 0", "v 1 0 0", "", "f 1 2 3"}));
  // A final newline ends the last line; it does not start an empty one.
  EXPECT_EQ(lines_of("a\nb\n"), (std::vector<std::string>{"a", "b"}));
  const FileBytes empty(dir.write("empty.obj", "").string(), "test");
  EXPECT_TRUE(empty.view().empty());
}

// The bytes are the process's own once read: another process truncating or
// rewriting the file afterwards changes nothing (a mapping of the file would
// turn the next access past the new end into SIGBUS, a crash).
TEST(FileBytes, KeepsItsBytesWhenTheFileIsTruncatedAfterwards) {
  ScratchDir dir;
  std::string text;
  for (int i = 0; text.size() < (size_t(6) << 20); ++i) text += "v " + std::to_string(i) + " 0.5 -1\n";
  const auto path = dir.write("big.obj", text);
  const FileBytes bytes(path.string(), "test");
  std::filesystem::resize_file(path, 0);
  dir.write("big.obj", "f 1 2 3\n");
  ASSERT_EQ(bytes.view().size(), text.size());
  EXPECT_TRUE(bytes.view() == text);
}

TEST(FileBytes, AMissingFileNamesWhereAndTheFile) {
  ScratchDir dir;
  const std::string path = (dir / "missing.obj").string();
  try {
    const FileBytes bytes(path, "scene.json: shapes[0].file");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("scene.json: shapes[0].file: " + path + ": cannot open", 0), 0u) << e.what();
  }
}

// The digest as checkpoints have always recorded it: the bytes eight at a
// time, little-endian, the tail zero-padded, then the length.
std::string reference_digest(std::string_view bytes) {
  uint64_t h = hash_values(0x5ce7e5u);
  for (size_t i = 0; i < bytes.size(); i += 8) {
    uint64_t word = 0;
    for (size_t b = i; b < std::min(bytes.size(), i + 8); ++b)
      word |= uint64_t(static_cast<unsigned char>(bytes[b])) << (8 * (b - i));
    h = hash_values(h, word);
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(hash_values(h, uint64_t(bytes.size()))));
  return hex;
}

TEST(FileBytes, TheDigestOfBytesInMemoryIsTheFileDigest) {
  ScratchDir dir;
  // Sizes around the word (8) and the file reader's block (16384).
  for (size_t size : {size_t(0), size_t(1), size_t(7), size_t(8), size_t(9), size_t(16383), size_t(16384),
                      size_t(16389), size_t(50001)}) {
    std::string text(size, '\0');
    for (size_t i = 0; i < size; ++i) text[i] = char((i * 131 + size) % 251);
    const auto path = dir.write("f" + std::to_string(size), text);
    EXPECT_EQ(bytes_digest(text), reference_digest(text)) << size << " bytes";
    EXPECT_EQ(file_digest(path.string()), reference_digest(text)) << size << " bytes";
  }
  EXPECT_NE(bytes_digest("abcdefgh"), bytes_digest("abcdefgi"));
}

TEST(FileBytes, TheBuildRecordsWhatTheInputChecksWouldReadAgain) {
  ScratchDir dir;
  dir.write("m.mtl", "newmtl red\nKd 0.5 0 0\n");
  dir.write("mesh.obj", "mtllib nowhere.mtl m.mtl\nmtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\nf 1 2 3\n");
  const auto scene_path = dir.write(
      "scene.json",
      R"({"camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "fov_y": 40, "resolution": [4, 4]},
          "shapes": [{"type": "mesh", "file": "mesh.obj"}],
          "lights": [{"type": "point", "position": [0, 0, 2], "intensity": 1}]})");
  const SceneDescription desc = parse_scene_file(scene_path.string());
  const Scene scene = build_scene(desc);
  ASSERT_EQ(scene.input_files.size(), 1u);
  EXPECT_EQ(scene.input_files[0].mtl_files, (std::vector<std::string>{(dir / "m.mtl").string()}));
  // The same list and digests as reading the files again.
  EXPECT_EQ(scene_input_files(desc, &scene.input_files), scene_input_files(desc));
  EXPECT_EQ(scene_files_digest(desc, &scene.input_files), scene_files_digest(desc));
  // ...and taken from the record: an edit after the build is the next run's
  // business (a resume compares the checkpoint with the bytes it renders).
  dir.write("mesh.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_NE(scene_files_digest(desc, &scene.input_files), scene_files_digest(desc));
  // The recorded MTL list stands too: the edited OBJ names none.
  EXPECT_EQ(scene_input_files(desc, &scene.input_files).size(), 2u);
  EXPECT_EQ(scene_input_files(desc).size(), 1u);
}

}  // namespace
}  // namespace radiant::test
