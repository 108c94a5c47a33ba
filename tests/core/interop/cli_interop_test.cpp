// digihead-cli export and import-labels end to end: exact round trips, the
// refusals (outputs in a drive's annotations/, masks that exist), and
// import --images.
#include <map>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "drive/annotation_store.h"
#include "interop_test_masks.h"
#include "test_support.h"

namespace digihead {
namespace {

namespace fs = std::filesystem;

class CliInterop : public ::testing::Test {
 protected:
  void SetUp() override {
    test::writeImageDrive(drive, 0, 8, {48, 32});
    for (int f : {1, 2, 6}) AnnotationStore(drive / "annotations").writeMask(f, test::interopTestMask({48, 32}, f));
  }
  test::CommandResult run(const std::string& args) const { return test::runCommand(cli + " " + args); }
  test::TempDir tmp;
  fs::path drive = tmp / "drive";
  const std::string cli = DIGIHEAD_CLI;
};

TEST_F(CliInterop, ExportThenImportGivesTheSameBytes) {
  for (const std::string format : {"coco", "cvat", "voc", "cityscapes"}) {
    const fs::path out = tmp / ("x-" + format), back = tmp / ("y-" + format);
    test::CommandResult r = run("export " + drive.string() + " --format " + format + " --quiet --out " + out.string());
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(r.out, "exported 3 masks as " + format + " into " + out.string() + r.out.substr(r.out.find(" (")));
    const std::string from = format == "coco" ? (out / "instances.json").string() : out.string();
    r = run("import-labels --format " + format + " --from " + from + " --quiet --out " + back.string());
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(test::filesUnder(back / "regions"), test::filesUnder(drive / "annotations" / "regions")) << format;
  }
}

TEST_F(CliInterop, RefusalsLeaveEverythingAsItWas) {
  const auto before = test::filesUnder(drive);
  test::CommandResult r = run("export " + drive.string() + " --format coco --quiet --out " + (drive / "annotations" / "coco").string());
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_EQ(r.err.rfind("error: " + (drive / "annotations" / "coco").string() + ": is inside the hand annotations of drive", 0), 0u)
      << r.err;
  // Importing a drive's own masks back over them: refused unless --overwrite.
  ASSERT_EQ(run("export " + drive.string() + " --format voc --quiet --out " + (tmp / "voc").string()).exitCode, 0);
  r = run("import-labels " + drive.string() + " --format voc --quiet --from " + (tmp / "voc").string());
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_EQ(r.err, "error: " + (drive / "annotations" / "regions" / "000001.png").string() +
                       ": already exists (and 2 more of the files this command would write): a command replaces no file it did "
                       "not write in this run; give --overwrite to replace them, or choose another output folder\n");
  EXPECT_EQ(test::filesUnder(drive), before);
  r = run("import-labels " + drive.string() + " --format voc --quiet --overwrite --from " + (tmp / "voc").string());
  EXPECT_EQ(r.exitCode, 0) << r.err;
  std::map<std::string, std::string> regionsBefore;
  for (const auto& [name, bytes] : before)
    if (name.rfind("annotations/regions/", 0) == 0) regionsBefore[name.substr(20)] = bytes;
  EXPECT_EQ(test::filesUnder(drive / "annotations" / "regions"), regionsBefore);
}

// --source auto without --auto takes the workbench's Annotate Drive output, DRIVE/auto.
TEST_F(CliInterop, AutoMasksDefaultToTheDrivesAutoFolder) {
  test::CommandResult r = run("export " + drive.string() + " --format cvat --source auto --quiet --out " + (tmp / "none").string());
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("needs --auto DIR (the drive has no auto/ from Annotate Drive)"), std::string::npos) << r.err;
  for (int f : {0, 3}) AnnotationStore(drive / "auto").writeMask(f, test::interopTestMask({48, 32}, f));
  r = run("export " + drive.string() + " --format cvat --source auto --quiet --out " + (tmp / "auto").string());
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(r.out.substr(0, r.out.find(" (")), "exported 2 masks as cvat into " + (tmp / "auto").string());
}

TEST_F(CliInterop, ImportImagesMakesADrive) {
  fs::create_directories(tmp / "pics");
  for (const char* n : {"b10.jpg", "b9.jpg"}) cv::imwrite((tmp / "pics" / n).string(), test::numberedFrame(1, {16, 8}));
  const test::CommandResult r = run("import --images " + (tmp / "pics").string() + " --out " + (tmp / "made").string());
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(test::readText(tmp / "made" / "frame_names.csv"), "source,frame\nb9.jpg,0\nb10.jpg,1\n");
  EXPECT_TRUE(fs::exists(tmp / "made" / "frames" / "000001.jpg"));
}

}  // namespace
}  // namespace digihead
