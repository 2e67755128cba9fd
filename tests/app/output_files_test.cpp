// A user's files are safe (docs/command_line.md, "Output files"), through the
// real binary: only regular files are replaced; links are written through;
// devices and FIFOs are written into; "-" is stdout; a read-only file is
// refused; no output may be an input or another output, however spelt; an
// output that cannot be created is found before rendering, and a failed
// write names the file and the OS's reason; the temporaries of killed runs
// are cleaned up, never those of a live process.
#include "app/binary_runner.h"
#include "app/scene_dir.h"

#include <radiant/image_io.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <fstream>
#include <sstream>

namespace radiant::test {
namespace {

namespace fs = std::filesystem;

// One OBJ mesh with its MTL and an environment map: every kind of file a
// scene reads.
constexpr const char* kScene = R"({
  "camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "fov_y": 30, "resolution": [6, 4]},
  "shapes": [{"type": "mesh", "file": "tri.obj"}],
  "lights": [{"type": "point", "position": [0, 1, 3], "intensity": 2},
             {"type": "environment", "file": "sky.hdr"}],
  "render": {"spp": 1}
})";

// Exit 2, one "radiant: error:" line holding every string of `must_name`.
void expect_refused(const RunResult& r, const std::vector<std::string>& must_name) {
  EXPECT_EQ(r.status, 2) << r.err;
  const auto lines = r.err_lines();
  ASSERT_EQ(lines.size(), 1u) << r.err;
  EXPECT_EQ(lines[0].rfind("radiant: error: ", 0), 0u) << lines[0];
  for (const std::string& s : must_name) EXPECT_NE(lines[0].find(s), std::string::npos) << lines[0] << "\nlacks: " << s;
}

TEST(OutputFiles, ACharacterDeviceIsWrittenIntoNotReplaced) {
  SceneDir s(kScene, 0.5f);
  const std::string null = s / "null";
  if (::mknod(null.c_str(), S_IFCHR | 0666, makedev(1, 3)) != 0)
    GTEST_SKIP() << "mknod is not permitted here: " << std::strerror(errno);
  const RunResult r = run_radiant(s.render({"-o", s / "a.exr", "--stats-json", null}));
  ASSERT_EQ(r.status, 0) << r.err;
  struct stat st {};
  ASSERT_EQ(::lstat(null.c_str(), &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode)) << "the device was replaced";
  EXPECT_EQ(st.st_rdev, makedev(1, 3));
}

TEST(OutputFiles, AFifoIsWrittenIntoNotReplaced) {
  SceneDir s(kScene, 0.5f);
  const std::string fifo = s / "stats.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0) << std::strerror(errno);
  // Held open for reading and writing, the FIFO never blocks radiant's
  // open(), and its buffer (64 KiB) holds the statistics until read here.
  const int fd = ::open(fifo.c_str(), O_RDWR | O_NONBLOCK);
  ASSERT_GE(fd, 0) << std::strerror(errno);
  const RunResult r = run_radiant(s.render({"-o", s / "a.exr", "--stats-json", fifo}));
  std::string received;
  char buffer[4096];
  for (ssize_t n; (n = ::read(fd, buffer, sizeof buffer)) > 0;) received.append(buffer, size_t(n));
  ::close(fd);
  ASSERT_EQ(r.status, 0) << r.err;
  struct stat st {};
  ASSERT_EQ(::lstat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode)) << "the FIFO was replaced";
  ASSERT_FALSE(received.empty()) << "nothing came through the FIFO";
  EXPECT_EQ(nlohmann::json::parse(received).at("spp"), 1) << received;
}

TEST(OutputFiles, StatsJsonDashAndDevStdoutAreStandardOutput) {
  for (const std::string path : {"-", "/dev/stdout"}) {
    SCOPED_TRACE(path);
    SceneDir s(kScene, 0.5f);
    const RunResult r = run_radiant(s.render({"-o", s / "a.exr", "--stats-json", path}), s.dir.path());
    ASSERT_EQ(r.status, 0) << r.err;
    // stdout holds the statistics alone; the summary line went to stderr.
    EXPECT_EQ(nlohmann::json::parse(r.out).at("width"), 6) << r.out;
    EXPECT_EQ(r.err.rfind("wrote ", 0), 0u) << r.err;
    EXPECT_FALSE(fs::exists(s.dir.path() / "-"));
  }
}

TEST(OutputFiles, ASymbolicLinkIsWrittenThroughAndStays) {
  SceneDir s(kScene, 0.5f);
  fs::create_directory(s.dir.path() / "real");
  const std::string target = s / "real/stats.json", image = s / "real/image.exr";
  std::ofstream(target) << "old";
  const fs::perms mode = fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read;  // 0640
  fs::permissions(target, mode);
  fs::create_symlink("real/stats.json", s.dir.path() / "stats.json");
  fs::create_symlink("real/image.exr", s.dir.path() / "image.exr");  // dangling: created through the link
  const RunResult r = run_radiant(s.render({"-o", s / "image.exr", "--stats-json", s / "stats.json"}));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(s.dir.path() / "stats.json"));
  EXPECT_TRUE(fs::is_symlink(s.dir.path() / "image.exr"));
  EXPECT_EQ(nlohmann::json::parse(read_file(target)).at("height"), 4);
  EXPECT_EQ(fs::status(target).permissions(), mode) << "the replaced file lost its permission bits";
  EXPECT_TRUE(fs::is_regular_file(image));
  EXPECT_EQ(s.dir.entries(), (std::vector<std::string>{"image.exr", "real", "s.json", "sky.hdr", "stats.json",
                                                        "tri.mtl", "tri.obj"}));
}

TEST(OutputFiles, AReadOnlyFileIsRefusedBeforeRendering) {
  SceneDir s(kScene, 0.5f);
  const std::string ro = s / "ro.json";
  std::ofstream(ro) << "keep me";
  fs::permissions(ro, fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
  expect_refused(run_radiant(s.render({"-o", s / "a.exr", "--stats-json", ro})), {"--stats-json: " + ro, "read-only"});
  EXPECT_EQ(read_file(ro), "keep me");
  EXPECT_FALSE(fs::exists(s / "a.exr")) << "refused only after rendering";
}

TEST(OutputFiles, AnOutputThatIsAnInputIsRefusedHoweverSpelt) {
  SceneDir s(kScene, 0.5f);
  const std::string before = read_file(s.scene);
  const std::string dir = s.dir.path().string();
  fs::create_hard_link(s.scene, s.dir.path() / "hard.json");
  fs::create_hard_link(s / "sky.hdr", s.dir.path() / "sky_link.png");
  const std::vector<std::pair<std::vector<std::string>, std::vector<std::string>>> cases = {
      {{"--stats-json", dir + "/./s.json"}, {"--stats-json", "is the same file as the scene"}},
      {{"--stats-json", dir + "/../" + s.dir.path().filename().string() + "/s.json"}, {"the scene"}},
      {{"--stats-json", s / "hard.json"}, {"hard.json", "the scene"}},
      {{"--stats-json", s / "tri.obj"}, {"tri.obj", "a file the scene reads"}},
      {{"--stats-json", s / "tri.mtl"}, {"tri.mtl", "a file the scene reads"}},
      {{"-o", s / "sky.hdr"}, {"-o: ", "sky.hdr", "a file the scene reads"}},
      {{"--preview", s / "sky_link.png"}, {"--preview", "sky.hdr"}},
      {{"--preview", dir + "/./a.exr.png", "--stats-json", s / "a.exr.png"}, {"--stats-json", "--preview"}},
  };
  for (const auto& [flags, names] : cases) {
    std::vector<std::string> args = s.render({"-o", s / "a.exr"});
    // A later -o wins.
    args.insert(args.end(), flags.begin(), flags.end());
    SCOPED_TRACE(flags[1]);
    expect_refused(run_radiant(args), names);
  }
  EXPECT_EQ(read_file(s.scene), before);
  EXPECT_FALSE(fs::exists(s / "a.exr"));
  EXPECT_FALSE(fs::exists(s / "a.exr.png"));
}

TEST(OutputFiles, ToolOutputsThatAreInputsAreRefused) {
  SceneDir s(kScene, 0.5f);
  ASSERT_EQ(run_radiant(s.render({"-o", s / "a.exr"})).status, 0);
  ASSERT_EQ(run_radiant(s.render({"-o", s / "b.exr", "--seed", "2"})).status, 0);
  fs::create_hard_link(s / "b.exr", s.dir.path() / "b_link.png");
  fs::create_hard_link(s.scene, s.dir.path() / "s_link.svg");
  const std::string a = read_file(s / "a.exr"), b = read_file(s / "b.exr");
  expect_refused(run_radiant({"compare", s / "a.exr", s / "b.exr", "--heatmap", s / "a.exr"}), {"--heatmap", "image A"});
  expect_refused(run_radiant({"compare", s / "a.exr", s / "b.exr", "--heatmap", s / "b_link.png"}),
                 {"--heatmap", "image B"});
  const std::vector<std::string> converge = {"converge", s.scene, "--reference", s / "a.exr", "--estimators", "mis",
                                             "--samplers", "sobol", "--spp", "1", "--quiet"};
  auto args = converge;
  args.insert(args.end(), {"--csv", s / "tri.obj"});
  expect_refused(run_radiant(args), {"--csv", "a file the scene reads"});
  args = converge;
  args.insert(args.end(), {"--json", s.dir.path().string() + "/./a.exr"});
  expect_refused(run_radiant(args), {"--json", "--reference"});
  args = converge;
  args.insert(args.end(), {"--csv", s / "c.csv", "--json", s / "c.csv"});
  expect_refused(run_radiant(args), {"--json", "--csv"});
  // lobe: the scene (the OBJ's material "grey") by a hard link named .svg.
  expect_refused(run_radiant({"lobe", "--scene", s.scene, "--material", "grey", "--theta", "30", "-o", s / "s_link.svg"}),
                 {"-o", "--scene"});
  EXPECT_EQ(read_file(s / "a.exr"), a);
  EXPECT_EQ(read_file(s / "b.exr"), b);
  EXPECT_FALSE(fs::exists(s / "c.csv"));
}

TEST(OutputFiles, AnOutputThatCannotBeCreatedIsFoundBeforeRendering) {
  // No file can be created in /proc, not even by root.
  SceneDir s(kScene, 0.5f);
  for (const std::string flag : {"-o", "--preview", "--stats-json"}) {
    SCOPED_TRACE(flag);
    const std::string path = flag == "--stats-json" ? "/proc/radiant-test.json" : "/proc/radiant-test.png";
    std::vector<std::string> args = s.render({"-o", s / "a.exr", "--spp", "1000000"});
    args.insert(args.end(), {flag, path});
    const RunResult r = run_radiant(args);
    expect_refused(r, {flag + ": " + path + ": cannot create a file in /proc: "});
    EXPECT_FALSE(fs::exists(s / "a.exr"));
  }
  // A read-only directory stops everyone but root.
  if (::geteuid() != 0) {
    fs::create_directory(s.dir.path() / "locked");
    fs::permissions(s.dir.path() / "locked", fs::perms::owner_read | fs::perms::owner_exec);
    const RunResult r = run_radiant(s.render({"-o", s / "locked/a.exr"}));
    expect_refused(r, {"-o: " + s / "locked/a.exr", "Permission denied"});
    fs::permissions(s.dir.path() / "locked", fs::perms::owner_all);
  }
}

TEST(OutputFiles, AFailedStatsWriteNamesTheFileAndTheReason) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  SceneDir s(kScene, 0.5f);
  fs::create_symlink("/dev/full", s.dir.path() / "full.json");
  const RunResult r = run_radiant(s.render({"-o", s / "a.exr", "--stats-json", s / "full.json"}));
  EXPECT_EQ(r.status, 1) << r.err;
  ASSERT_EQ(r.err_lines().size(), 1u) << r.err;
  EXPECT_EQ(r.err_lines()[0], "radiant: render failed: " + s / "full.json" + ": writing failed: No space left on device");
  EXPECT_TRUE(fs::is_symlink(s.dir.path() / "full.json"));
}

TEST(OutputFiles, AFailedImageWriteNamesTheFileAndTheOsReason) {
  // A file size limit of 16 KiB (inherited by radiant, with SIGXFSZ ignored)
  // makes the EXR's write fail with EFBIG, as a full disk fails with ENOSPC.
  SceneDir s(kScene, 0.5f);
  rlimit old{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old), 0);
  rlimit small = old;
  small.rlim_cur = 16 * 1024;
  void (*old_handler)(int) = ::signal(SIGXFSZ, SIG_IGN);
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  const RunResult r = run_radiant(s.render({"-o", s / "big.exr", "--resolution", "128", "128", "--aov", "stderr,normal"}));
  ::setrlimit(RLIMIT_FSIZE, &old);
  ::signal(SIGXFSZ, old_handler);
  EXPECT_EQ(r.status, 1) << r.err;
  ASSERT_EQ(r.err_lines().size(), 1u) << r.err;
  EXPECT_EQ(r.err_lines()[0].rfind("radiant: render failed: " + s / "big.exr" + ": writing failed: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("(File too large)"), std::string::npos) << r.err;
  EXPECT_EQ(s.dir.entries(), (std::vector<std::string>{"s.json", "sky.hdr", "tri.mtl", "tri.obj"}));
}

// The PID of a process that has exited and been reaped.
pid_t dead_pid() {
  const pid_t pid = ::fork();
  if (pid == 0) _exit(0);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return pid;
}

TEST(OutputFiles, StaleTemporariesOfDeadProcessesAreRemovedNotLiveOnes) {
  SceneDir s(kScene, 0.5f);
  fs::create_directory(s.dir.path() / "elsewhere");
  const std::string dead = ".radiant-" + std::to_string(dead_pid()) + "-a.exr";
  const std::string live = ".radiant-" + std::to_string(::getpid()) + "-a.exr";  // this test runs
  for (const std::string& name : {dead, live, std::string(".radiant-x-a.exr")}) s.dir.write(name, "partial");
  s.dir.write("elsewhere/" + dead, "partial");
  ASSERT_EQ(run_radiant(s.render({"-o", s / "a.exr"})).status, 0);
  EXPECT_FALSE(fs::exists(s / dead));
  EXPECT_TRUE(fs::exists(s / live));
  EXPECT_TRUE(fs::exists(s / ".radiant-x-a.exr"));
  EXPECT_TRUE(fs::exists(s / ("elsewhere/" + dead))) << "a directory the run does not write to";
}

}  // namespace
}  // namespace radiant::test
