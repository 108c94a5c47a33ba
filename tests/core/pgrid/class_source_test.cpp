#include "pgrid/class_source.h"

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "common/error.h"
#include "drive/annotation_store.h"
#include "movement/calibrated_drive_movement.h"
#include "test_support.h"

namespace digihead {
namespace {

TEST(ClassSource, ParsesEachKindAndReadsBackTheSameName) {
  EXPECT_EQ(parseClassSource("annotations"), ClassSource(HandDots{}));
  EXPECT_EQ(parseClassSource("truth"), ClassSource(TruthDots{}));
  EXPECT_EQ(parseClassSource("klt"), ClassSource(VisualMethod{"klt"}));
  EXPECT_EQ(parseClassSource("thesis-cal"), ClassSource(VisualMethod{"thesis-cal"}));
  EXPECT_EQ(parseClassSource("runs/klt.csv"), ClassSource(DetectionFile{"runs/klt.csv"}));
  for (const std::string& name : classSourceNames()) EXPECT_EQ(classSourceName(parseClassSource(name)), name);
  EXPECT_EQ(classSourceName(DetectionFile{"runs/klt.csv"}), "runs/klt.csv");
}

TEST(ClassSource, OneListOfVisualMethodsDefaultFirst) {
  EXPECT_EQ(visualMethodNames(), (std::vector<std::string>{"klt", "klt-cal", "thesis", "thesis-cal", "klt-yaw"}));
  EXPECT_EQ(classSourceNames(),
            (std::vector<std::string>{"klt", "klt-cal", "thesis", "thesis-cal", "klt-yaw", "annotations", "truth"}));
}

TEST(ClassSource, AnUnknownWordIsAnErrorListingTheChoices) {
  try {
    parseClassSource("kl");
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "unknown class source 'kl' (known: klt, klt-cal, thesis, thesis-cal, klt-yaw, annotations, truth, or a detection "
              "CSV file)");
  }
}

// 20 frames of 16×8: hand dots on 3 and 9, no truth/ at all.
struct DotsDrive {
  test::TempDir dir;
  DotsDrive() {
    test::writeImageDrive(dir.path(), 0, 20, {16, 8}, false);
    MovementDots dots;
    dots.set({3, 9.5, 4, {}});   // centre x is 7.5: shift +2
    dots.set({9, 4.5, 4, {}});   // shift −3
    AnnotationStore(dir / "annotations").writeMovement(dots);
  }
};

TEST(ClassSource, DotsBecomeShiftsFromTheImageCentre) {
  DotsDrive d;
  const Drive drive = Drive::open(d.dir.path());
  EXPECT_EQ(drive.frameSize(), cv::Size(16, 8));
  const FrameShifts expected{{3, 2.0}, {9, -3.0}};
  EXPECT_EQ(loadShifts(drive, HandDots{}, {}), expected);
  EXPECT_EQ(handDotShifts(drive), expected);
}

TEST(ClassSource, ASourceTheDriveDoesNotHaveIsAnErrorNotAnEmptyResult) {
  DotsDrive d;
  const Drive drive = Drive::open(d.dir.path());
  try {
    loadShifts(drive, TruthDots{}, {});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), (d.dir / "truth" / "movement.csv").string());
    EXPECT_NE(std::string(e.what()).find("the drive has no truth movement dots"), std::string::npos) << e.what();
  }
  EXPECT_THROW(loadShifts(drive, DetectionFile{d.dir / "missing.csv"}, {}), InputError);
  // Hand dots are optional where they only come first (training frames).
  std::filesystem::remove(d.dir / "annotations" / "movement.csv");
  EXPECT_TRUE(handDotShifts(drive).empty());
  EXPECT_THROW(loadShifts(drive, HandDots{}, {}), InputError);
}

TEST(MaskSource, NamesAndFolders) {
  DotsDrive d;
  const Drive drive = Drive::open(d.dir.path());
  EXPECT_EQ(parseMaskSource("annotations"), MaskSource::Hand);
  EXPECT_EQ(parseMaskSource("truth"), MaskSource::Truth);
  EXPECT_THROW(parseMaskSource("klt"), std::invalid_argument);
  EXPECT_EQ(maskSourceName(MaskSource::Truth), "truth");
  EXPECT_EQ(maskFolder(drive, MaskSource::Hand), drive.annotationsDir());
  EXPECT_EQ(maskFolder(drive, MaskSource::Truth), drive.truthDir());
}

}  // namespace
}  // namespace digihead
