#include <gtest/gtest.h>

#include "panes/accel_pane.h"
#include "views/overlay_colors.h"
#include "widget_test_support.h"

using namespace digihead;

namespace {
AccelStream stream(int frames, double (*f)(int)) {
  AccelStream s;
  for (int i = 0; i < frames; ++i) s.append({i, f(i), {}});
  return s;
}
}  // namespace

TEST(AccelPane, SmoothsWithTheMeanOfItselfAndTheTenSamplesBefore) {
  AccelPane pane;
  pane.setStream(stream(30, [](int i) { return double(i); }));
  ASSERT_EQ(pane.sampleCount(), 30u);
  EXPECT_DOUBLE_EQ(pane.smoothed(0), 0);
  EXPECT_DOUBLE_EQ(pane.smoothed(4), 2);         // fewer than 11 so far: mean of what there is
  EXPECT_DOUBLE_EQ(pane.smoothed(20), 15);       // mean of 10 … 20
  EXPECT_DOUBLE_EQ(pane.smoothed(29), 24);
}

TEST(AccelPane, DrawsBaselineStreamAndCurrentFrame) {
  AccelPane pane;
  pane.resize(600, 220);
  pane.setStream(stream(400, [](int i) { return i >= 200 ? 2.0 : 0.0; }));
  pane.setCurrent(200);
  pane.setHalfWindow(100);
  pane.show();
  const QImage img = pane.grab().toImage();
  // The zero baseline is white where the stream is not (frames after 200 sit at +2).
  const int y0 = static_cast<int>(std::floor(pane.yOfValue(0)));
  const int xAfter = static_cast<int>(pane.xOfFrame(260));
  const int xBefore = static_cast<int>(pane.xOfFrame(150));
  auto brightness = [](QRgb c) { return qRed(c) + qGreen(c) + qBlue(c); };
  EXPECT_GT(brightness(img.pixel(xAfter, y0)), 500);
  // The stream at +2: green line well above the baseline.
  const int y2 = static_cast<int>(std::round(pane.yOfValue(2)));
  bool green = false;
  for (int dy = -2; dy <= 2; ++dy) {
    const QRgb c = img.pixel(xAfter, y2 + dy);
    green |= qGreen(c) > 200 && qRed(c) < 160;
  }
  EXPECT_TRUE(green);
  // Nothing at +2 before frame 200.
  const QRgb empty = img.pixel(xBefore, y2);
  EXPECT_LT(qGreen(empty), 120);
}

TEST(AccelPane, ClickRequestsTheFrameUnderTheCursor) {
  AccelPane pane;
  pane.resize(600, 200);
  pane.setStream(stream(500, [](int) { return 0.3; }));
  pane.setCurrent(250);
  pane.setHalfWindow(100);
  pane.show();
  int requested = -1;
  QObject::connect(&pane, &AccelPane::frameRequested, [&](int f) { requested = f; });
  QTest::mouseClick(&pane, Qt::LeftButton, {}, QPoint(static_cast<int>(std::round(pane.xOfFrame(300))), 100));
  EXPECT_EQ(requested, 300);
}

TEST(AccelPane, SaysWhyItIsEmptyWithoutAZeroLineThroughTheMessage) {
  AccelPane pane;
  pane.resize(600, 220);
  pane.show();
  // No drive open: nothing to say about accelerometer data yet.
  EXPECT_EQ(pane.message(), "No drive open.");
  auto whiteOnBaseline = [&] {
    const QImage img = pane.grab().toImage();
    const int y0 = static_cast<int>(std::floor(pane.yOfValue(0)));
    int white = 0;
    for (int x = 0; x < img.width(); ++x)
      for (int y = y0 - 1; y <= y0 + 1; ++y) white += img.pixel(x, y) == kBaselineColor.rgb();
    return white;
  };
  EXPECT_EQ(whiteOnBaseline(), 0);
  pane.setStream(AccelStream{});  // a drive without accel.csv
  EXPECT_EQ(pane.message(), "This drive has no accelerometer data (accel.csv).");
  EXPECT_EQ(whiteOnBaseline(), 0);
  pane.setStream(stream(30, [](int) { return 1.0; }));  // off the zero line, which it would hide
  EXPECT_TRUE(pane.message().isEmpty());
  EXPECT_GT(whiteOnBaseline(), 100);  // with data the zero line is back
  pane.clear("Loading accel.csv…");
  EXPECT_EQ(pane.message(), "Loading accel.csv…");
  EXPECT_EQ(whiteOnBaseline(), 0);
}

TEST(AccelPane, AShortStreamFillsThePlotAndNearAnEndTheWindowStaysOnTheStream) {
  AccelPane pane;
  pane.resize(600, 200);
  pane.show();
  const QRectF r = pane.plotRect();
  // 160 frames in a 300-frame window: the whole stream, edge to edge, at any frame.
  pane.setStream(stream(160, [](int) { return 0.3; }));
  for (int current : {0, 80, 159}) {
    pane.setCurrent(current);
    EXPECT_EQ(pane.shownFrames(), std::make_pair(0.0, 159.0)) << current;
    EXPECT_DOUBLE_EQ(pane.xOfFrame(0), r.left()) << current;
    EXPECT_DOUBLE_EQ(pane.xOfFrame(159), r.right()) << current;
  }
  // 1,000 frames, ±100: centred in the middle, kept on the stream near the ends.
  pane.setStream(stream(1000, [](int) { return 0.3; }));
  pane.setHalfWindow(100);
  pane.setCurrent(500);
  EXPECT_EQ(pane.shownFrames(), std::make_pair(400.0, 600.0));
  EXPECT_DOUBLE_EQ(pane.xOfFrame(500), r.center().x());
  pane.setCurrent(20);
  EXPECT_EQ(pane.shownFrames(), std::make_pair(0.0, 200.0));
  pane.setCurrent(990);
  EXPECT_EQ(pane.shownFrames(), std::make_pair(799.0, 999.0));
  // A click still asks for the frame under the cursor, off centre as it is.
  int requested = -1;
  QObject::connect(&pane, &AccelPane::frameRequested, [&](int f) { requested = f; });
  QTest::mouseClick(&pane, Qt::LeftButton, {}, QPoint(static_cast<int>(std::round(pane.xOfFrame(950))), 100));
  EXPECT_EQ(requested, 950);
  // A current frame beyond the stream stays in view.
  pane.setCurrent(1100);
  EXPECT_EQ(pane.shownFrames(), std::make_pair(900.0, 1100.0));
}
