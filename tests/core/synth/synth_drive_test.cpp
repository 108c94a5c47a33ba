#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include <nlohmann/json.hpp>

#include "drive/accel_stream.h"
#include "drive/annotation_store.h"
#include "drive/drive.h"
#include "synth/synthetic_drive.h"
#include "test_support.h"

using namespace digihead;
namespace fs = std::filesystem;
using digihead::test::TempDir;

namespace {

SynthOptions tiny(SynthStyle style, int frames) {
  SynthOptions o;
  o.style = style;
  o.frames = frames;
  o.size = cv::Size(64, 48);
  o.seed = 4;
  o.routeSeed = 9;
  return o;
}

}  // namespace

TEST(SynthDeterminism, SameOptionsGiveByteIdenticalFilesWhateverTheThreadCount) {
  TempDir a, b;
  const SynthOptions o = tiny(SynthStyle::Mountain, 14);
  generateSyntheticDrive(o, a.path(), {}, SynthRun{1, true});
  generateSyntheticDrive(o, b.path(), {}, SynthRun{2, true});
  const auto fa = digihead::test::filesUnder(a.path()), fb = digihead::test::filesUnder(b.path());
  ASSERT_EQ(fa.size(), fb.size());
  EXPECT_GE(fa.size(), 14u * 2 + 5);
  for (const auto& [name, bytes] : fa) {
    ASSERT_TRUE(fb.count(name)) << name;
    EXPECT_TRUE(bytes == fb.at(name)) << name;
  }
  // A different seed changes the frames.
  TempDir c;
  SynthOptions o2 = o;
  o2.seed = 5;
  generateSyntheticDrive(o2, c.path(), {}, SynthRun{2, true});
  EXPECT_NE(digihead::test::readText(c / "frames/000003.jpg"), fa.at("frames/000003.jpg"));
}

TEST(SynthDrive, WritesTheProjectFormatWithTruthForEveryFrame) {
  TempDir d;
  const SynthOptions o = tiny(SynthStyle::City, 14);
  const SynthReport r = generateSyntheticDrive(o, d.path(), {}, SynthRun{2, true});
  EXPECT_EQ(r.frames, 14);
  const Drive drive = Drive::open(d.path());
  EXPECT_EQ(drive.movementLag(), 10);
  EXPECT_EQ(drive.extra()["generator"]["options"]["seed"], 4);
  EXPECT_EQ(drive.extra()["generator"]["options"]["route_seed"], 9);
  EXPECT_EQ(drive.extra()["intrinsics"]["cx"], 31.5);
  const AnnotationStore truth(drive.truthDir());
  EXPECT_EQ(truth.maskFrames().size(), 14u);
  for (int f : truth.maskFrames()) EXPECT_NO_THROW(truth.readMask(f, o.size));  // validates 0/1/2
  const MovementDots dots = truth.readMovement(o.size);
  EXPECT_EQ(dots.size(), 4u);  // frames 10 … 13
  EXPECT_NE(dots.find(10), nullptr);
  EXPECT_EQ(dots.find(9), nullptr);
  EXPECT_EQ(dots.extraColumns(), (std::vector<std::string>{"yaw_change_deg", "hit_kind", "hit_distance_m"}));
}

TEST(SynthDrive, AccelerometerNeedsGapFilling) {
  TempDir d;
  const SynthOptions o = tiny(SynthStyle::Mountain, 150);
  generateSyntheticDrive(o, d.path(), {}, SynthRun{2, true});
  const AccelStream a = AccelStream::read(d / "accel.csv");
  EXPECT_EQ(a.extraColumns(), std::vector<std::string>{"longitudinal"});
  const PerFrameAccel p = a.perFrame(0, 149);
  int none = 0, several = 0;
  for (int n : p.samplesOnFrame) {
    none += n == 0;
    several += n >= 2;
  }
  EXPECT_GT(none, 5);
  EXPECT_GT(several, 5);
  const int first = a.samples().front().frame;
  EXPECT_EQ(p.covered(), static_cast<std::size_t>(150 - first));
}

TEST(SynthDrive, HandAnnotationsFollowTheThesisSampling) {
  TempDir d;
  const SynthOptions o = tiny(SynthStyle::Mountain, 205);
  const SynthReport r = generateSyntheticDrive(o, d.path(), {}, SynthRun{2, true});
  const AnnotationStore hand(d / "annotations");
  const MovementDots dots = hand.readMovement(o.size);
  EXPECT_EQ(static_cast<int>(dots.size()), r.annotatedFrames);
  std::set<int> masks;
  for (int f : hand.maskFrames()) masks.insert(f);
  EXPECT_TRUE(masks.count(100));
  EXPECT_TRUE(masks.count(200));
  for (const auto& [f, dot] : dots.dots()) {
    EXPECT_GE(f, 10);
    EXPECT_EQ(f % 10, 0);
    EXPECT_TRUE(masks.count(f)) << f;
  }
  EXPECT_EQ(masks.size(), dots.size());
}

TEST(CliSynth, WritesADriveAndReportsSpeed) {
  TempDir d;
  const auto r = digihead::test::runCommand(std::string(DIGIHEAD_CLI) + " synth --style mountain --frames 12 --size 64x48 --seed 2 --json --quiet --out " +
                                            (d / "drive").string());
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["frames"], 12);
  EXPECT_GT(j["frames_per_second"].get<double>(), 0);
  const auto info = digihead::test::runCommand(std::string(DIGIHEAD_CLI) + " info --json " + (d / "drive").string());
  ASSERT_EQ(info.exitCode, 0) << info.err;
  const auto ij = nlohmann::json::parse(info.out);
  EXPECT_EQ(ij["frames"], 12);
  EXPECT_EQ(ij["width"], 64);
  const auto bad = digihead::test::runCommand(std::string(DIGIHEAD_CLI) + " synth --style city --size 64by48 --out " + (d / "x").string());
  EXPECT_EQ(bad.exitCode, 1);
  EXPECT_NE(bad.err.find("--size"), std::string::npos) << bad.err;
}
