#include "eval/results_table.h"

#include <cmath>

#include <gtest/gtest.h>

#include "drive/annotation_store.h"
#include "test_support.h"

namespace digihead {
namespace {

// An 8×4 drive with two hand-annotated Center frames. Lower half:
// frame 3 all safe; frame 6 left half safe, right half unsafe.
struct TwoFrameDrive {
  test::TempDir dir;
  FrameShifts shifts;
  explicit TwoFrameDrive(bool rightUnsafe = true)
      : shifts(shiftsFromDots(test::writeTwoFrameDrive(dir.path(), rightUnsafe), {8, 4})) {}
  SweepTrainDrive train() const { return {dir.path(), dir / "annotations", shifts, {}}; }
  SweepTestDrive test() const { return {dir.path(), dir / "annotations", dir / "annotations", shifts, {}}; }
};

ResultsTableOptions tinyOptions() {
  ResultsTableOptions o;
  o.sweep.cell = 1;
  o.sweep.repeats = 3;
  o.sweep.modes = {GridMode::Thesis};
  o.points = {{1.0, 0.9}, {1.0, 0.5}, {0.5, 0.9}};
  return o;
}

TEST(ResultsTable, SameDriveGetsThesisAndHonestRowsCrossDriveOneRow) {
  TwoFrameDrive a, b(false);
  const ResultsTable t = buildResultsTable({{"a", {a.train()}, {a.test()}}, {"a - b", {a.train()}, {b.test()}}}, tinyOptions());
  ASSERT_EQ(t.rows.size(), 3u);
  EXPECT_EQ(t.rows[0].protocol, "thesis");
  EXPECT_EQ(t.rows[1].protocol, "honest");
  EXPECT_EQ(t.rows[2].protocol, "cross");
  ASSERT_EQ(t.rows[0].cells.size(), 3u);
  // Thesis, r = 1: grid lower-left 1.0 (safe), lower-right 0.5; at T = 0.9 only the left half is
  // classified and right (4 of 8 gold pixels per row, both frames): 50% complete, 100% accurate.
  EXPECT_DOUBLE_EQ(t.rows[0].cells[0].completeness.mean, 0.5);
  EXPECT_DOUBLE_EQ(t.rows[0].cells[0].accuracy.mean, 1.0);
  // At T = 0.5 the 0.5 cells are safe: frame 6's unsafe right half is wrong: 75%.
  EXPECT_DOUBLE_EQ(t.rows[0].cells[1].completeness.mean, 1.0);
  EXPECT_DOUBLE_EQ(t.rows[0].cells[1].accuracy.mean, 0.75);
  // Honest at r = 1 leaves nothing out: n/a; at r = 0.5 one frame scores the other: 50%.
  EXPECT_EQ(t.rows[1].cells[0].accuracy.n, 0);
  EXPECT_DOUBLE_EQ(t.rows[1].cells[2].accuracy.mean, 0.5);
  // Cross: a's grid (left 1.0, right 0.5) on b (all safe) at T = 0.5: all classified, all right.
  EXPECT_DOUBLE_EQ(t.rows[2].cells[1].accuracy.mean, 1.0);
  EXPECT_DOUBLE_EQ(t.rows[2].cells[1].completeness.mean, 1.0);

  const std::string text = t.toText();
  EXPECT_NE(text.find("1 / .9"), std::string::npos) << text;
  EXPECT_NE(text.find("100.00% (50.00%)"), std::string::npos) << text;
  EXPECT_NE(text.find("n/a"), std::string::npos) << text;
  const nlohmann::json j = t.toJson();
  EXPECT_EQ(j["rows"].size(), 3u);
  EXPECT_EQ(j["rows"][2]["protocol"], "cross");
  EXPECT_TRUE(j["rows"][1]["cells"][0]["accuracy"].is_null());
  EXPECT_DOUBLE_EQ(j["rows"][0]["cells"][1]["accuracy"].get<double>(), 0.75);
}

TEST(ResultsTable, NoPointsIsAnError) {
  TwoFrameDrive a;
  ResultsTableOptions o = tinyOptions();
  o.points.clear();
  EXPECT_THROW(buildResultsTable({{"a", {a.train()}, {a.test()}}}, o), std::invalid_argument);
}

}  // namespace
}  // namespace digihead
