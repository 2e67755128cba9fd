// The energy rule through the binary (docs/materials.md): a material that
// reflects more than it receives is rendered as written with one warning
// line giving the bound it reached; --strict-energy makes it bad input.
#include "app/binary_runner.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace radiant::test {
namespace {

const std::string kLecture = source_path("scenes/materials/blinn_phong_lecture.json").string();

TEST(EnergyRule, LectureBlinnPhongWarnsAndRendersByDefault) {
  ScratchDir dir;
  const std::string out = (dir / "lecture.exr").string();
  const RunResult r = run_radiant({"render", kLecture, "-o", out, "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"lecture.exr"}));
  const std::vector<std::string> lines = r.err_lines();
  ASSERT_EQ(lines.size(), 1u) << r.err;
  const std::string& w = lines[0];
  EXPECT_EQ(w.rfind("warning: ", 0), 0u) << w;
  EXPECT_NE(w.find("blinn_phong_lecture.json: materials.lecture.specular: blinn_phong/normalized reflects more than "
                   "it receives"),
            std::string::npos)
      << w;
  // The bound reached: the lobe's albedo at normal incidence for p 40,
  // (p+8)(2^(-p/2) + p) / ((p+2)(p+4)) = 1.0390.
  EXPECT_NE(w.find("reaches 1.03"), std::string::npos) << w;
  EXPECT_NE(w.find("--strict-energy"), std::string::npos) << w;
}

TEST(EnergyRule, StrictEnergyRefusesWithExitTwoAndWritesNothing) {
  ScratchDir dir;
  const std::string out = (dir / "lecture.exr").string();
  const RunResult r = run_radiant({"render", kLecture, "-o", out, "--strict-energy", "--quiet"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_TRUE(dir.entries().empty());
  const std::vector<std::string> lines = r.err_lines();
  ASSERT_EQ(lines.size(), 1u) << r.err;
  EXPECT_NE(lines[0].find("materials.lecture.specular"), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find("reaches 1.03"), std::string::npos) << lines[0];
  EXPECT_EQ(lines[0].find("warning"), std::string::npos) << lines[0];
}

}  // namespace
}  // namespace radiant::test
