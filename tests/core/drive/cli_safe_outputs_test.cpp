// Every digihead-cli command that writes refuses an output inside the
// annotations/ or truth/ of a drive it reads (or that the output lies in),
// and annotate replaces no file of an earlier run unless --overwrite.
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "drive/annotation_store.h"
#include "test_support.h"

namespace digihead {
namespace {

namespace fs = std::filesystem;

// 16×8, 30 frames; hand masks and dots on frames 10, 20 and 29, and a truth/
// laid out the same way.
void makeDrive(const fs::path& dir) {
  test::writeImageDrive(dir, 0, 30, {16, 8});
  cv::Mat m(8, 16, CV_8UC1, cv::Scalar(2));
  m(cv::Rect(0, 4, 16, 4)).setTo(1);
  MovementDots dots;
  for (int f : {10, 20, 29}) dots.set({f, 7.5, 3.5, {}});
  for (const char* folder : {"annotations", "truth"}) {
    const AnnotationStore store(dir / folder);
    for (int f : {10, 20, 29}) store.writeMask(f, m);
    store.writeMovement(dots);
  }
}

class SafeOutputs : public ::testing::Test {
 protected:
  void SetUp() override {
    makeDrive(drive);
    before = test::filesUnder(drive);
  }
  test::CommandResult run(const std::string& args) const { return test::runCommand(cli + " " + args); }
  // Runs `args`, expects the refusal that names `out` and `driveName`, and a drive left as it was.
  void expectRefused(const std::string& args, const fs::path& out, const std::string& what, const fs::path& driveName) {
    const test::CommandResult r = run(args);
    EXPECT_EQ(r.exitCode, 1) << args << "\n" << r.out << r.err;
    const std::string message = "error: " + out.string() + ": is inside the " + what + " of drive " + driveName.string() + " (";
    EXPECT_EQ(r.err.rfind(message, 0), 0u) << args << "\n" << r.err;
    EXPECT_EQ(test::filesUnder(drive), before) << args;
  }
  std::string annotate(const fs::path& out, const std::string& extra = "") const {
    return "annotate " + d() + " --train " + d() + " --classes annotations --train-classes annotations --cell 2 --quiet " +
           extra + " --out " + out.string();
  }
  std::string d() const { return drive.string(); }

  test::TempDir dir;
  // Canonical: a refusal names a drive found around the output by its resolved path.
  const fs::path drive = fs::canonical(dir.path()) / "d";
  std::map<std::string, std::string> before;
  const std::string cli = DIGIHEAD_CLI;
};

TEST_F(SafeOutputs, AnnotateRefusesTheDrivesAnnotationsFolder) {
  expectRefused(annotate(drive / "annotations"), drive / "annotations", "hand annotations", drive);
}

TEST_F(SafeOutputs, AnnotateRefusesASubfolderOfAnnotations) {
  expectRefused(annotate(drive / "annotations" / "regions"), drive / "annotations" / "regions", "hand annotations", drive);
}

TEST_F(SafeOutputs, AnnotateRefusesADotDotPathIntoAnnotations) {
  const fs::path out = drive / "frames" / ".." / "annotations";
  expectRefused(annotate(out), out, "hand annotations", drive);
}

TEST_F(SafeOutputs, AnnotateRefusesTruth) {
  expectRefused(annotate(drive / "truth"), drive / "truth", "ground truth", drive);
}

TEST_F(SafeOutputs, AnnotateRefusesTheAnnotationsOfASecondTrainingDrive) {
  const fs::path second = dir / "second";
  makeDrive(second);
  const auto secondBefore = test::filesUnder(second);
  const std::string args = "annotate " + d() + " --train " + d() + " --train " + second.string() +
                           " --classes annotations --train-classes annotations --cell 2 --quiet --out " +
                           (second / "annotations").string();
  expectRefused(args, second / "annotations", "hand annotations", second);
  EXPECT_EQ(test::filesUnder(second), secondBefore);
}

TEST_F(SafeOutputs, AnnotateRefusesAnnotationsLinkedFromATrainingDrive) {
  // The second drive's annotations/ is a link to a folder with no drive.json
  // beside it: only knowing which drives annotate reads catches it.
  const fs::path second = dir / "second", hand = dir / "hand";
  test::writeImageDrive(second, 0, 30, {16, 8});
  fs::create_directories(hand);
  fs::create_directory_symlink(hand, second / "annotations");
  const std::string args = "annotate " + d() + " --train " + d() + " --train " + second.string() +
                           " --classes annotations --train-classes annotations --cell 2 --quiet --out " +
                           (hand / "regions").string();
  expectRefused(args, hand / "regions", "hand annotations", second);
  EXPECT_FALSE(fs::exists(hand / "regions"));
}

TEST_F(SafeOutputs, AnnotateWritesANormalOutputFolder) {
  const test::CommandResult r = run(annotate(dir / "out"));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(AnnotationStore(dir / "out").maskFrames().size(), 30u);
  EXPECT_TRUE(fs::exists(dir / "out" / "annotate.json"));
  EXPECT_EQ(test::filesUnder(drive), before);
}

TEST_F(SafeOutputs, AnnotateReplacesAnEarlierRunOnlyWithOverwrite) {
  ASSERT_EQ(run(annotate(dir / "out")).exitCode, 0);
  // A mask painted by hand into the output folder since.
  const fs::path painted = dir / "out" / "regions" / "000005.png";
  test::writeText(painted, "painted");
  const test::CommandResult again = run(annotate(dir / "out"));
  EXPECT_EQ(again.exitCode, 1);
  EXPECT_EQ(again.err, "error: " + (dir / "out" / "regions" / "000000.png").string() +
                           ": already exists (and 30 more of the files this command would write): a command replaces no "
                           "file it did not write in this run; give --overwrite to replace them, or choose another output "
                           "folder\n");
  EXPECT_EQ(test::readText(painted), "painted");
  const test::CommandResult forced = run(annotate(dir / "out", "--overwrite"));
  ASSERT_EQ(forced.exitCode, 0) << forced.err;
  EXPECT_NE(test::readText(painted), "painted");
}

TEST_F(SafeOutputs, TrainAppearanceAnnotatesIntoAFolderOnlyWithoutAnEarlierRunOrWithOverwrite) {
  auto train = [&](const std::string& extra) {
    return "train-appearance --train " + d() + " --classes annotations --trees 2 --block 2 --out " +
           (dir / "m.model").string() + " --annotate-drive " + d() + " --annotate-out " + (dir / "out").string() + " " + extra;
  };
  ASSERT_EQ(run(train("--confidence")).exitCode, 0);
  EXPECT_EQ(AnnotationStore(dir / "out").maskFrames().size(), 30u);
  // A mask painted by hand into the output folder since: refused before any training, the mask kept.
  const fs::path painted = dir / "out" / "regions" / "000005.png";
  test::writeText(painted, "painted");
  fs::remove(dir / "m.model");
  const test::CommandResult again = run(train("--confidence"));
  EXPECT_EQ(again.exitCode, 1);
  EXPECT_EQ(again.err, "error: " + (dir / "out" / "regions" / "000000.png").string() +
                           ": already exists (and 59 more of the files this command would write): a command replaces no "
                           "file it did not write in this run; give --overwrite to replace them, or choose another output "
                           "folder\n");
  EXPECT_EQ(test::readText(painted), "painted");
  EXPECT_FALSE(fs::exists(dir / "m.model"));
  const test::CommandResult forced = run(train("--confidence --overwrite"));
  ASSERT_EQ(forced.exitCode, 0) << forced.err;
  EXPECT_NE(test::readText(painted), "painted");
  EXPECT_EQ(test::filesUnder(drive), before);
}

TEST_F(SafeOutputs, AnnotateRefusesToReplaceASingleExistingConfidenceFile) {
  test::writeText(dir / "out" / "confidence" / "000007.png", "mine");
  const test::CommandResult r = run(annotate(dir / "out", "--confidence"));
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_EQ(r.err.rfind("error: " + (dir / "out" / "confidence" / "000007.png").string() + ": already exists: ", 0), 0u) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out" / "regions"));
}

TEST_F(SafeOutputs, EveryWritingCommandRefusesAnOutputInsideAnnotationsOrTruth) {
  const fs::path ann = drive / "annotations", truth = drive / "truth";
  const std::string g = (dir / "g.pgrids").string();
  const std::vector<std::tuple<std::string, fs::path, std::string>> cases{
      {"detect " + d() + " --method klt --out " + (ann / "movement.csv").string(), ann / "movement.csv", "hand annotations"},
      {"build-grids " + d() + " --classes annotations --out " + (truth / "g.pgrids").string(), truth / "g.pgrids", "ground truth"},
      {"build-grids " + d() + " --classes annotations --out " + g + " --render " + (ann / "regions").string(), ann / "regions",
       "hand annotations"},
      {"train-accel " + d() + " --out " + (ann / "m.json").string(), ann / "m.json", "hand annotations"},
      {"calibrate-movement " + d() + " --method klt --out " + (truth / "c.json").string(), truth / "c.json", "ground truth"},
      {"train-appearance --train " + d() + " --out " + (ann / "m.json").string(), ann / "m.json", "hand annotations"},
      {"sweep --train " + d() + " --test " + d() + " --csv " + (truth / "s.csv").string(), truth / "s.csv", "ground truth"},
      {"sweep --train " + d() + " --test " + d() + " --plot " + (ann / "s.png").string(), ann / "s.png", "hand annotations"},
      {"compare-grids " + g + " " + g + " --out " + (ann / "regions" / "000010.png").string(), ann / "regions" / "000010.png",
       "hand annotations"},
      {"synth --frames 20 --size 16x8 --quiet --out " + (truth / "new").string(), truth / "new", "ground truth"},
      {"import --video " + (dir / "v.avi").string() + " --out " + (ann / "new").string(), ann / "new", "hand annotations"},
      {"record --camera " + (dir / "v.avi").string() + " --out " + (ann / "new").string(), ann / "new", "hand annotations"},
      {"bench --drive " + d() + " --tmp " + (truth / "scratch").string(), truth / "scratch", "ground truth"},
  };
  for (const auto& [args, out, what] : cases) expectRefused(args, out, what, drive);
}

}  // namespace
}  // namespace digihead
