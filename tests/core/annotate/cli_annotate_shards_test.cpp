// `annotate --range` shards: tiling ranges give exactly the files of one run,
// also when GNU parallel runs the shards (scripts/annotate_parallel.sh).
#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "drive/annotation_store.h"
#include "test_support.h"

namespace digihead {
namespace {

namespace fs = std::filesystem;

// 16×8, 40 frames; frame 10 (Center) has a safe lower half, frame 20 (a hard
// right-of-centre dot: Right6) an unsafe one, so masks differ by class.
void makeDrive(const fs::path& dir) {
  test::writeImageDrive(dir, 0, 40, {16, 8});
  cv::Mat safe(8, 16, CV_8UC1, cv::Scalar(2));
  safe(cv::Rect(0, 4, 16, 4)).setTo(1);
  cv::Mat unsafe(8, 16, CV_8UC1, cv::Scalar(1));
  unsafe(cv::Rect(0, 4, 16, 4)).setTo(2);
  test::writeHandFrames(dir, {{10, safe, {7.5, 3.5}}, {20, unsafe, {15.5, 3.5}}});
}

std::set<std::string> names(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.insert(e.path().filename().string());
  return out;
}

class AnnotateShards : public ::testing::Test {
 protected:
  void SetUp() override {
    makeDrive(dir / "d");
    const auto r = test::runCommand(cli + " build-grids " + drive() + " --classes annotations --grid-mode thesis --out " +
                                    grids());
    ASSERT_EQ(r.exitCode, 0) << r.err;
  }
  std::string drive() const { return (dir / "d").string(); }
  std::string grids() const { return (dir / "g.pgrids").string(); }
  test::CommandResult annotate(const std::string& out, const std::string& extra) const {
    return test::runCommand(cli + " annotate " + drive() + " --pgrids " + grids() + " --classes annotations --cell 2 --quiet " +
                            extra + " --out " + (dir / out).string());
  }
  void expectSameMasks(const std::string& a, const std::string& b) const {
    const std::set<std::string> na = names(dir / a / "regions"), nb = names(dir / b / "regions");
    ASSERT_EQ(na, nb);
    for (const std::string& n : na)
      EXPECT_EQ(test::readText(dir / a / "regions" / n), test::readText(dir / b / "regions" / n)) << n;
  }
  test::TempDir dir;
  const std::string cli = DIGIHEAD_CLI;
};

TEST_F(AnnotateShards, RangeWritesExactlyItsFrames) {
  const auto r = annotate("part", "--range 5:12");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto frames = AnnotationStore(dir / "part").maskFrames();
  EXPECT_EQ(frames, (std::vector<int>{5, 6, 7, 8, 9, 10, 11}));
  EXPECT_TRUE(fs::exists(dir / "part" / "annotate-5-12.json"));
  EXPECT_FALSE(fs::exists(dir / "part" / "annotate.json"));
  // Frame 20 (Right6) differs from the Center frames.
  ASSERT_EQ(annotate("whole", "").exitCode, 0);
  EXPECT_NE(test::readText(dir / "whole" / "regions" / "000020.png"), test::readText(dir / "whole" / "regions" / "000010.png"));
}

TEST_F(AnnotateShards, TilingShardsEqualOneRun) {
  ASSERT_EQ(annotate("whole", "").exitCode, 0);
  for (const char* range : {":13", "13:26", "26:"}) ASSERT_EQ(annotate("shards", std::string("--range ") + range).exitCode, 0);
  expectSameMasks("whole", "shards");
}

TEST_F(AnnotateShards, BadRangesAreClearErrors) {
  for (const char* bad : {"7", "9:3", "a:b", "100:200"}) {
    const auto r = annotate("bad", std::string("--range ") + bad);
    EXPECT_EQ(r.exitCode, 1) << bad;
    EXPECT_NE(r.err.find("--range"), std::string::npos) << bad << ": " << r.err;
  }
}

TEST_F(AnnotateShards, ACorruptFrameIsReportedAndSkippedOrFatalWithStrict) {
  test::writeText(dir / "d" / "frames" / "000015.png", "not a PNG");
  const std::string base = cli + " annotate " + drive() + " --pgrids " + grids() + " --classes klt --cell 2 --quiet --overlay ";
  auto r = test::runCommand(base + "--out " + (dir / "skip").string());
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("warning:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("000015.png"), std::string::npos) << r.err;
  // Every frame still gets its mask; the unreadable one gets no preview.
  EXPECT_EQ(AnnotationStore(dir / "skip").maskFrames().size(), 40u);
  EXPECT_FALSE(fs::exists(dir / "skip" / "overlay" / "000015.jpg"));
  EXPECT_TRUE(fs::exists(dir / "skip" / "overlay" / "000016.jpg"));
  const auto summary = nlohmann::json::parse(test::readText(dir / "skip" / "annotate.json"));
  ASSERT_EQ(summary["skipped_frames"].size(), 1u);
  EXPECT_EQ(summary["skipped_frames"][0]["frame"], 15);

  r = test::runCommand(base + "--strict --out " + (dir / "strict").string());
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("000015.png"), std::string::npos) << r.err;
}

TEST_F(AnnotateShards, AbsurdOptionsNameTheOption) {
  for (const auto& [option, word] : std::vector<std::pair<std::string, std::string>>{
           {"--threshold 1.5", "--threshold"}, {"--cell 0", "--cell"}, {"--cell 300", "--cell"}, {"--workers -1", "--workers"}}) {
    const auto r = test::runCommand(cli + " annotate " + drive() + " --pgrids " + grids() + " " + option + " --out " +
                                    (dir / "bad").string());
    EXPECT_EQ(r.exitCode, 1) << option;
    EXPECT_NE(r.err.find(word), std::string::npos) << option << ": " << r.err;
  }
  EXPECT_FALSE(fs::exists(dir / "bad" / "regions"));
}

TEST_F(AnnotateShards, GnuParallelShardsAreByteIdentical) {
  if (test::runCommand("command -v parallel").exitCode != 0)
    GTEST_SKIP() << "GNU parallel is not installed (scripts/setup.sh installs it)";
  ASSERT_EQ(annotate("whole", "").exitCode, 0);
  const std::string script = std::string(DIGIHEAD_SOURCE_DIR) + "/scripts/annotate_parallel.sh";
  const auto r = test::runCommand("DIGIHEAD_CLI=" + cli + " ANNOTATE_ARGS='--classes annotations --cell 2' bash " + script + " " +
                                  drive() + " " + grids() + " " + (dir / "par").string() + " 7 2");
  ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
  expectSameMasks("whole", "par");
}

}  // namespace
}  // namespace digihead
