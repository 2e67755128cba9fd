// The HTML report (bench/charts/report.py) opened in headless Chromium: every image
// loads and the comparison slider moves. Slow (it renders a small report and
// starts a browser), so it runs under the CTest label "slow"; it skips when
// chromium or /usr/bin/python3 is not installed.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <unistd.h>

namespace radiant {
namespace {

namespace fs = std::filesystem;

std::string find_chromium() {
  for (const char* p : {"/usr/bin/chromium", "/usr/bin/chromium-browser", "/usr/bin/google-chrome"})
    if (fs::exists(p)) return p;
  return "";
}

TEST(ReportSlow, OpensInHeadlessChromium) {
  const std::string chromium = find_chromium();
  if (chromium.empty()) GTEST_SKIP() << "chromium is not installed (apt-get install -y chromium)";
  if (!fs::exists("/usr/bin/python3")) GTEST_SKIP() << "/usr/bin/python3 is not installed";
  const fs::path dir = fs::temp_directory_path() / ("radiant_report_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);

  // A small report.
  const std::string make = "RADIANT=" + std::string(RADIANT_BINARY) + " /usr/bin/python3 " +
                           std::string(RADIANT_SOURCE_DIR) + "/bench/charts/report.py --quick " + dir.string() + " > " +
                           (dir / "report.log").string() + " 2>&1";
  ASSERT_EQ(std::system(make.c_str()), 0) << "report.py failed, see " << (dir / "report.log");
  ASSERT_TRUE(fs::exists(dir / "report.html"));

  // Open it with #selftest: the page checks its images and moves the slider.
  const std::string open = chromium +
                           " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run"
                           " --disable-background-networking --disable-component-update --disable-sync"
                           " --user-data-dir=" + (dir / "profile").string() +
                           " --virtual-time-budget=10000 --dump-dom 'file://" + (dir / "report.html").string() +
                           "#selftest' > " + (dir / "dom.html").string() + " 2> " + (dir / "chromium.log").string();
  ASSERT_EQ(std::system(open.c_str()), 0) << "chromium failed, see " << (dir / "chromium.log");
  std::ifstream f(dir / "dom.html");
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string dom = ss.str();
  std::smatch m;
  ASSERT_TRUE(std::regex_search(dom, m, std::regex("<pre id=\"selftest\">images (\\d+)/(\\d+) ([a-z-]+) ([a-z-]+)")))
      << "no self-test result in the page";
  EXPECT_EQ(m[1], m[2]) << "images loaded";
  EXPECT_GT(std::stoi(m[2]), 5);
  EXPECT_EQ(m[3], "images-ok");
  EXPECT_EQ(m[4], "slider-ok");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace radiant
