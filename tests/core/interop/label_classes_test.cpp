#include <gtest/gtest.h>

#include "common/error.h"
#include "interop/label_classes.h"
#include "interop/label_import.h"
#include "test_support.h"

namespace digihead {
namespace {

TEST(LabelClasses, CamvidHas32DistinctColours) {
  const auto& c = camvidClasses();
  ASSERT_EQ(c.size(), 32u);
  std::set<int> colours;
  for (const ColourClass& k : c) colours.insert(k.rgb[0] << 16 | k.rgb[1] << 8 | k.rgb[2]);
  EXPECT_EQ(colours.size(), 32u);
  EXPECT_EQ(c[17].name, "Road");
  EXPECT_EQ(c[17].rgb, cv::Vec3b(128, 64, 128));
}

TEST(LabelClasses, RoadSceneDefaults) {
  EXPECT_EQ(roadSceneDefault("Road"), kSafe);
  EXPECT_EQ(roadSceneDefault("LaneMkgsDriv"), kSafe);
  EXPECT_EQ(roadSceneDefault("lane_marking"), kSafe);
  EXPECT_EQ(roadSceneDefault("Void"), kUnannotated);
  EXPECT_EQ(roadSceneDefault("_background_"), kUnannotated);
  EXPECT_EQ(roadSceneDefault("ego vehicle"), kUnannotated);
  EXPECT_EQ(roadSceneDefault("Sidewalk"), kUnsafe);
  EXPECT_EQ(roadSceneDefault("LaneMkgsNonDriv"), kUnsafe);
  EXPECT_EQ(roadSceneDefault("car"), kUnsafe);
}

TEST(LabelMapping, ParsesNamesIdsAndFallback) {
  const LabelMapping m = LabelMapping::parse("# CamVid, sidewalk as safe\nSidewalk = safe\n7 = unsafe  # by id\n* = unannotated\n", "map.txt");
  EXPECT_EQ(m.lookup("sidewalk"), kSafe);
  EXPECT_EQ(m.lookup("", 7), kUnsafe);
  EXPECT_EQ(m.lookup("Tree"), kUnannotated);
  const LabelMapping none = LabelMapping::parse("Road = unsafe\n", "map.txt");
  EXPECT_EQ(none.lookup("Tree"), std::nullopt);
}

TEST(LabelMapping, ErrorsNameTheLine) {
  auto message = [](const std::string& text) {
    try {
      LabelMapping::parse(text, "map.txt");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("Road = safe\nSky safe\n"), "map.txt: line 2: is not 'class = safe|unsafe|unannotated'");
  EXPECT_EQ(message("Road = drivable\n"), "map.txt: line 1: 'drivable' is not safe, unsafe or unannotated");
  EXPECT_EQ(message("Road = safe\nroad = unsafe\n"), "map.txt: line 2: class 'road' is given twice");
}

TEST(CvatLabelmap, ReadsWhatItWritesAndNamesBadLines) {
  test::TempDir dir;
  test::writeText(dir / "labelmap.txt", cvatLabelmapText(digiheadCvatClasses()));
  const std::vector<ColourClass> c = readCvatLabelmap(dir / "labelmap.txt");
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[1].name, "safe");
  EXPECT_EQ(c[1].rgb, cv::Vec3b(0, 255, 0));
  test::writeText(dir / "bad.txt", "# label:color_rgb:parts:actions\nroad:128,64,128::\ncar:64,0,300::\n");
  try {
    readCvatLabelmap(dir / "bad.txt");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), (dir / "bad.txt").string() + ": line 3: colour '64,0,300' is not three integers 0-255");
  }
}

TEST(NaturalOrder, NumbersCompareAsNumbers) {
  std::vector<std::string> names = {"img10.png", "img2.png", "img1.png", "a.png", "img02b.png", "img2a.png"};
  std::sort(names.begin(), names.end(), naturalLess);
  EXPECT_EQ(names, (std::vector<std::string>{"a.png", "img1.png", "img2.png", "img2a.png", "img02b.png", "img10.png"}));
  EXPECT_EQ(labelStem("aachen_000000_000019_gtFine_labelIds.png"), "aachen_000000_000019");
  EXPECT_EQ(labelStem("0001TP_006690_L.png"), "0001TP_006690");
}

}  // namespace
}  // namespace digihead
