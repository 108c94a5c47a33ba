#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"
#include "drive/accel_stream.h"
#include "test_support.h"

using namespace digihead;
using digihead::test::TempDir;
using digihead::test::writeText;

TEST(AccelStream, RoundTripWithExtraColumns) {
  TempDir tmp;
  AccelStream s;
  s.setExtraColumns({"time_ms", "vertical"});
  s.append({3, 0.125, {100, 9.81}});
  s.append({3, -0.1, {110.5, 9.8}});
  s.append({5, 1e-7, {166.25, 9.79}});
  s.write(tmp / "accel.csv");
  const AccelStream r = AccelStream::read(tmp / "accel.csv");
  ASSERT_EQ(r.samples().size(), 3u);
  EXPECT_EQ(r.extraColumns(), (std::vector<std::string>{"time_ms", "vertical"}));
  EXPECT_EQ(r.samples()[1].frame, 3);
  EXPECT_EQ(r.samples()[1].lateral, -0.1);  // exact: shortest round-trip formatting
  EXPECT_EQ(r.samples()[2].lateral, 1e-7);
  EXPECT_EQ(r.samples()[2].extras[0], 166.25);
}

TEST(AccelStream, GapFillingTakesLastSampleAtOrBeforeFrame) {
  TempDir tmp;
  // Frame 0 precedes the drive (which starts at 2); frame 4 has two samples; frames 3, 6, 7 have none.
  writeText(tmp / "accel.csv", "frame,lateral\n0,9\n2,1\n4,2\n4,3\n5,4\n8,5\n");
  const PerFrameAccel p = AccelStream::read(tmp / "accel.csv").perFrame(1, 9);
  const std::vector<double> expect{9, 1, 1, 3, 4, 4, 4, 5, 5};
  ASSERT_EQ(p.lateral.size(), expect.size());
  for (std::size_t i = 0; i < expect.size(); ++i) EXPECT_EQ(p.lateral[i], expect[i]) << "frame " << i + 1;
  EXPECT_EQ(p.samplesOnFrame, (std::vector<int>{0, 1, 0, 2, 1, 0, 0, 1, 0}));
  EXPECT_EQ(p.covered(), 9u);
  EXPECT_EQ(p.withOwnSample(), 4u);
}

TEST(AccelStream, FramesBeforeFirstSampleHaveNoValue) {
  TempDir tmp;
  writeText(tmp / "accel.csv", "frame,lateral\n3,0.5\n");
  const PerFrameAccel p = AccelStream::read(tmp / "accel.csv").perFrame(0, 4);
  EXPECT_TRUE(std::isnan(p.lateral[0]));
  EXPECT_TRUE(std::isnan(p.lateral[2]));
  EXPECT_EQ(p.lateral[3], 0.5);
  EXPECT_EQ(p.lateral[4], 0.5);
  EXPECT_EQ(p.covered(), 2u);
}

TEST(AccelStream, AcceptsCrlfAndBom) {
  TempDir tmp;
  writeText(tmp / "accel.csv", "\xEF\xBB\xBF" "frame,lateral\r\n0,1.5\r\n1,2\r\n");
  EXPECT_EQ(AccelStream::read(tmp / "accel.csv").samples()[1].lateral, 2.0);
}

TEST(AccelStream, ErrorsNameFileAndLine) {
  TempDir tmp;
  const auto path = (tmp / "accel.csv").string();
  auto errorOf = [&](const std::string& text) -> std::string {
    writeText(tmp / "accel.csv", text);
    try {
      AccelStream::read(tmp / "accel.csv");
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(errorOf("frame,lateral\n1,0.5\n2,x\n"), path + ": line 3, column 'lateral': not a finite number: 'x'");
  EXPECT_EQ(errorOf("frame,lateral\n1,0.5\n2,nan\n"), path + ": line 3, column 'lateral': not a finite number: 'nan'");
  EXPECT_EQ(errorOf("frame,lateral\n1,0.5\n2,-inf\n"), path + ": line 3, column 'lateral': not a finite number: '-inf'");
  EXPECT_EQ(errorOf("frame,lateral\n5,0.5\n4,0.1\n"),
            path + ": line 3: frame 4 comes after frame 5 (frame numbers must not decrease)");
  EXPECT_NE(errorOf("1,0.5\n2,0.25\n").find("line 1 (header): missing column 'frame'"), std::string::npos);
}
