#include <gtest/gtest.h>

#include "common/error.h"
#include "drive/output_guard.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace digihead {
namespace {

// The message of the InputError `f` throws, or "" if it throws none.
template <class F>
std::string refusal(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

class OutputGuard : public ::testing::Test {
 protected:
  void SetUp() override {
    test::writeImageDrive(drive, 0, 2, {8, 4});
    fs::create_directories(drive / "annotations" / "regions");
    fs::create_directories(drive / "truth" / "regions");
  }
  std::string refusalFor(const fs::path& out, const std::vector<fs::path>& drives) const {
    return refusal([&] { checkOutputOutsideDrives(out, drives); });
  }
  test::TempDir dir;
  const fs::path drive = dir / "d";
};

TEST_F(OutputGuard, RefusesTheAnnotationsFolderItselfNamingOutputAndDrive) {
  const std::string m = refusalFor(drive / "annotations", {drive});
  EXPECT_EQ(m, (drive / "annotations").string() + ": is inside the hand annotations of drive " + drive.string() + " (" +
                   fs::canonical(drive / "annotations").string() +
                   "): computed output never goes there; choose an output outside the drive's annotations/ and truth/");
}

TEST_F(OutputGuard, RefusesASubfolderOrFileInsideAnnotations) {
  EXPECT_NE(refusalFor(drive / "annotations" / "regions", {drive}), "");
  EXPECT_NE(refusalFor(drive / "annotations" / "movement.csv", {drive}), "");
  EXPECT_NE(refusalFor(drive / "annotations" / "new" / "deeper", {drive}), "");
  EXPECT_NE(refusalFor(drive / "annotations/", {drive}), "");
}

TEST_F(OutputGuard, RefusesTruth) {
  const std::string m = refusalFor(drive / "truth" / "regions", {drive});
  EXPECT_NE(m.find("is inside the ground truth of drive " + drive.string()), std::string::npos) << m;
}

TEST_F(OutputGuard, SeesThroughDotDotAndDot) {
  EXPECT_NE(refusalFor(drive / "frames" / ".." / "annotations", {drive}), "");
  EXPECT_NE(refusalFor(drive / "." / "annotations" / "regions" / "..", {drive}), "");
  EXPECT_NE(refusalFor(drive / "not-yet" / ".." / "truth" / "x", {drive}), "");
  // The drive named with `..` as well.
  EXPECT_NE(refusalFor(drive / "annotations", {drive / "frames" / ".."}), "");
}

TEST_F(OutputGuard, SeesThroughSymlinks) {
  fs::create_directory_symlink(drive / "annotations", dir / "link");
  EXPECT_NE(refusalFor(dir / "link" / "regions", {drive}), "");
  // A drive whose annotations/ is a link to a folder elsewhere (no drive.json beside it).
  const fs::path hand = dir / "hand-elsewhere";
  fs::create_directories(hand);
  const fs::path linked = dir / "linked";
  test::writeImageDrive(linked, 0, 2, {8, 4});
  fs::create_directory_symlink(hand, linked / "annotations");
  EXPECT_EQ(refusalFor(hand / "regions", {}), "");
  EXPECT_NE(refusalFor(hand / "regions", {linked}), "");
}

TEST_F(OutputGuard, RefusesTheAnnotationsOfEveryDriveGiven) {
  const fs::path second = dir / "second";
  test::writeImageDrive(second, 0, 2, {8, 4});
  const std::string m = refusalFor(second / "annotations", {drive, second});
  EXPECT_NE(m.find("of drive " + second.string() + " "), std::string::npos) << m;
}

TEST_F(OutputGuard, RefusesADriveItWasNotToldAbout) {
  // No drives given: the drive.json beside annotations/ is enough.
  EXPECT_NE(refusalFor(drive / "annotations" / "regions", {}), "");
  EXPECT_NE(refusalFor(drive / "truth", {}), "");
}

TEST_F(OutputGuard, RefusesAnAnnotationsFolderNotYetMade) {
  const fs::path bare = dir / "bare";
  test::writeImageDrive(bare, 0, 2, {8, 4});
  ASSERT_FALSE(fs::exists(bare / "annotations"));
  EXPECT_NE(refusalFor(bare / "annotations", {bare}), "");
}

TEST_F(OutputGuard, AllowsOutputsOutsideAnnotationsAndTruth) {
  EXPECT_EQ(refusalFor(dir / "out", {drive}), "");
  EXPECT_EQ(refusalFor(dir / "out" / "annotations", {drive}), "");  // no drive.json beside it
  EXPECT_EQ(refusalFor(drive, {drive}), "");
  EXPECT_EQ(refusalFor(drive / "auto", {drive}), "");
  EXPECT_EQ(refusalFor(drive / "annotations-auto", {drive}), "");
  EXPECT_EQ(refusalFor(drive / "annotations" / "..", {drive}), "");
  EXPECT_EQ(refusalFor(drive / "detections.csv", {drive}), "");
  EXPECT_EQ(refusalFor("relative-out", {drive}), "");
}

TEST_F(OutputGuard, SkipsAnEmptyDrivePath) {
  // Not the working folder's annotations/: an empty path is a drive option left unset.
  EXPECT_EQ(refusalFor("annotations", {""}), "");
}

TEST(NoFileToReplace, AllowsFilesThatDoNotExist) {
  test::TempDir dir;
  EXPECT_EQ(refusal([&] { checkNoFileToReplace({dir / "a.png", dir / "b" / "c.png"}, "--overwrite"); }), "");
  EXPECT_EQ(refusal([&] { checkNoFileToReplace({}, "--overwrite"); }), "");
}

TEST(NoFileToReplace, NamesTheFirstExistingFileTheCountAndTheOption) {
  test::TempDir dir;
  test::writeText(dir / "b.png", "x");
  test::writeText(dir / "c.png", "x");
  const std::string m = refusal([&] { checkNoFileToReplace({dir / "a.png", dir / "b.png", dir / "c.png"}, "--overwrite"); });
  EXPECT_EQ(m, (dir / "b.png").string() +
                   ": already exists (and 1 more of the files this command would write): a command replaces no file it did "
                   "not write in this run; give --overwrite to replace them, or choose another output folder");
  EXPECT_EQ(test::readText(dir / "b.png"), "x");
}

TEST(NoFileToReplace, ADanglingSymlinkCountsAsAFile) {
  test::TempDir dir;
  fs::create_symlink(dir / "nowhere", dir / "a.png");
  EXPECT_NE(refusal([&] { checkNoFileToReplace({dir / "a.png"}, "--overwrite"); }), "");
}

}  // namespace
}  // namespace digihead
