#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"
#include "drive/annotation_store.h"
#include "drive/drive.h"
#include "movement/movement_evaluation.h"
#include "test_support.h"

using namespace digihead;

namespace {

const auto est = digihead::test::shiftEstimate;

// Five gold frames at 640 px: Center, Left1, Right3, Right6, Center.
std::vector<GoldMovement> gold() { return {{1, 0}, {2, -19}, {3, 35}, {4, 100}, {5, 5}}; }

// Method A: exact, adjacent (Left2 for Left1), off by two classes (Right5 for
// Right3), a frame without an estimate, and a frame missing altogether.
std::vector<MovementEstimate> methodA() {
  MovementEstimate none;
  none.frame = 4;
  none.flags = kUniformTexture | kNoEstimate;
  return {est(3, 58), est(1, 3), est(2, -21), none};
}

}  // namespace

TEST(MovementEvaluation, ScoresAHandMadeGoldStandard) {
  const MovementClassifier c;
  const MovementScore s = scoreMovement(gold(), methodA(), 640, c);
  EXPECT_EQ(s.frames, 5);
  EXPECT_EQ(s.missesAdjacent, 3);  // frames 3, 4, 5
  EXPECT_EQ(s.missesExact, 4);     // frames 2, 3, 4, 5
  EXPECT_EQ(s.noEstimate, 2);
  EXPECT_DOUBLE_EQ(s.errorAdjacent, 0.6);
  EXPECT_DOUBLE_EQ(s.errorExact, 0.8);
  EXPECT_DOUBLE_EQ(s.maePx, 28.0 / 3);  // (3 + 2 + 23) / 3
  const auto at = [&](MovementClass g, int e) { return s.confusion[c.index(g)][e]; };
  EXPECT_EQ(at(0, c.index(0)), 1);
  EXPECT_EQ(at(0, 13), 1);  // last column: no estimate
  EXPECT_EQ(at(-1, c.index(-2)), 1);
  EXPECT_EQ(at(3, c.index(5)), 1);
  EXPECT_EQ(at(6, 13), 1);
}

TEST(MovementEvaluation, Figure29And31Statistics) {
  DriveMethodEstimates city{"town", "city", 640, gold(), {}};
  city.byMethod["a"] = methodA();  // 60 % adjacent error
  city.byMethod["b"] = {est(1, 0), est(2, -19), est(3, 35), est(4, 100), est(5, 5)};
  DriveMethodEstimates hills{"pass", "mountain", 640, gold(), {}};
  hills.byMethod["a"] = {est(1, 0), est(2, -19), est(3, 35), est(4, 100), est(5, 40)};  // 20 %
  // "b" has no estimates on this drive: every frame is a miss.
  const MovementEvaluation ev = evaluateMovement({city, hills}, {"a", "b"});
  ASSERT_EQ(ev.results.size(), 4u);
  EXPECT_EQ(ev.results[0].drive, "town");
  EXPECT_EQ(ev.results[1].method, "b");
  EXPECT_DOUBLE_EQ(ev.results[2].errorAdjacent, 0.2);
  EXPECT_DOUBLE_EQ(ev.results[3].errorAdjacent, 1.0);
  const auto& a = ev.overallAdjacent.at("a");
  EXPECT_DOUBLE_EQ(a.max, 0.6);
  EXPECT_DOUBLE_EQ(a.min, 0.2);
  EXPECT_DOUBLE_EQ(a.mean, 0.4);
  EXPECT_NEAR(a.stddev, std::sqrt(0.08), 1e-12);  // sample deviation of {0.6, 0.2}
  EXPECT_EQ(a.drives, 2);
  EXPECT_DOUBLE_EQ(ev.styleAdjacent.at("city").at("a").mean, 0.6);
  EXPECT_DOUBLE_EQ(ev.styleAdjacent.at("mountain").at("a").mean, 0.2);
  EXPECT_DOUBLE_EQ(ev.styleAdjacent.at("mountain").at("a").stddev, 0.0);
  EXPECT_DOUBLE_EQ(ev.overallMae.at("b").mean, 0.0);  // the drive without estimates has no MAE
  EXPECT_EQ(ev.overallMae.at("b").drives, 1);

  const nlohmann::json j = ev.toJson();
  ASSERT_EQ(j["results"].size(), 4u);
  EXPECT_EQ(j["results"][0]["drive"], "town");
  EXPECT_EQ(j["results"][0]["method"], "a");
  EXPECT_EQ(j["results"][0]["frames"], 5);
  EXPECT_DOUBLE_EQ(j["results"][0]["error_adjacent"].get<double>(), 0.6);
  EXPECT_DOUBLE_EQ(j["results"][0]["error_exact"].get<double>(), 0.8);
  EXPECT_TRUE(j["results"][3]["mae_px"].is_null());
  EXPECT_DOUBLE_EQ(j["summary"]["a"]["error_adjacent"]["mean"].get<double>(), 0.4);
  EXPECT_DOUBLE_EQ(j["by_style"]["city"]["a"]["error_adjacent"]["mean"].get<double>(), 0.6);
  const std::string text = ev.toText();
  EXPECT_NE(text.find("Standard Deviation"), std::string::npos);
  EXPECT_NE(text.find("60.00%"), std::string::npos);
  EXPECT_NE(text.find("mountain Mean"), std::string::npos);
}

TEST(MovementEvaluation, GoldFromDotsAndStyle) {
  MovementDots dots;
  dots.set({7, 300.5, 200, {}});
  const auto g = goldFromDots(dots, {640, 480});
  ASSERT_EQ(g.size(), 1u);
  EXPECT_DOUBLE_EQ(g[0].shiftX, -19.0);  // 19 px left of the centre 319.5: Left1
  EXPECT_EQ(driveStyle(nlohmann::json{{"style", "city"}}), "city");
  EXPECT_EQ(driveStyle(nlohmann::json{{"synth", {{"style", "mountain"}}}}), "mountain");
  EXPECT_EQ(driveStyle(nlohmann::json::parse(R"({"generator": {"options": {"style": "mountain"}}})")), "mountain");
  EXPECT_EQ(driveStyle(nlohmann::json::object()), "");
}

TEST(MovementEvaluation, GoldMovementSourcesReadTheirFolders) {
  for (const auto source : {GoldMovementSource::Hand, GoldMovementSource::Truth, GoldMovementSource::HandElseTruth})
    EXPECT_EQ(parseGoldMovementSource(goldMovementSourceName(source)), source);
  EXPECT_EQ(goldMovementSourceName(GoldMovementSource::HandElseTruth), "auto");
  EXPECT_THROW(parseGoldMovementSource("hand"), std::invalid_argument);

  // 64×48 frames: the centre is x = 31.5; the hand dot 11 px left, the truth's 9 px right.
  digihead::test::TempDir tmp;
  digihead::test::writeImageDrive(tmp / "d", 0, 3, cv::Size(64, 48));
  const Drive drive = Drive::open(tmp / "d");
  const cv::Size size(64, 48);
  MovementDots hand, truth;
  hand.set({2, 20.5, 24, {}});
  truth.set({2, 40.5, 24, {}});
  AnnotationStore(drive.truthDir()).writeMovement(truth);
  EXPECT_THROW(loadGoldMovement(drive, GoldMovementSource::Hand, size), InputError);
  EXPECT_DOUBLE_EQ(loadGoldMovement(drive, GoldMovementSource::HandElseTruth, size).at(0).shiftX, 9.0);
  AnnotationStore(drive.annotationsDir()).writeMovement(hand);
  EXPECT_DOUBLE_EQ(loadGoldMovement(drive, GoldMovementSource::Hand, size).at(0).shiftX, -11.0);
  EXPECT_DOUBLE_EQ(loadGoldMovement(drive, GoldMovementSource::Truth, size).at(0).shiftX, 9.0);
  EXPECT_DOUBLE_EQ(loadGoldMovement(drive, GoldMovementSource::HandElseTruth, size).at(0).shiftX, -11.0);
}

// Worked by hand: sorted by confidence A(0.1) E(0.2) B(0.5) C(0.5) D(0.9),
// ranks 1, 2, 3.5, 3.5, 5. Adjacency misses A and D: of the 6 (miss, right)
// pairs A is below all three right frames, D below none: 3/6. Exact misses
// A, B, D against C, E: A below both, B ties C (½) and is above E, D above
// both: 2.5/6. The least confident 5 % and 10 % of 5 frames are ⌈0.25⌉ = ⌈0.5⌉
// = 1 frame, A, with 10 of the 20 px of error.
TEST(ConfidenceRanking, AucAndErrorShareAsWorkedByHand) {
  const auto r = rankByConfidence({{2, 0.5, 1, false, true},
                                   {1, 0.1, 10, true, true},
                                   {3, 0.5, 0, false, false},
                                   {4, 0.9, 5, true, true},
                                   {5, 0.2, 4, false, false}});
  EXPECT_DOUBLE_EQ(r.aucAdjacent, 0.5);
  EXPECT_DOUBLE_EQ(r.aucExact, 2.5 / 6);
  EXPECT_DOUBLE_EQ(r.errorShareLeast5, 0.5);
  EXPECT_DOUBLE_EQ(r.errorShareLeast10, 0.5);

  // 20 frames, confidence rising with the frame: the least confident 5 % is
  // frame 1 (6 px of 19), the least confident 10 % frames 1 and 2 (10 of 19).
  std::vector<ConfidenceSample> twenty;
  for (int f = 1; f <= 20; ++f) twenty.push_back({f, f / 20.0, f == 1 ? 6.0 : f == 2 ? 4.0 : 0.5, f <= 2, f <= 2});
  const auto t = rankByConfidence(twenty);
  EXPECT_DOUBLE_EQ(t.errorShareLeast5, 6.0 / 19);
  EXPECT_DOUBLE_EQ(t.errorShareLeast10, 10.0 / 19);
  EXPECT_DOUBLE_EQ(t.aucAdjacent, 1.0);

  // Nothing to rank: no error, or no right frame.
  EXPECT_TRUE(std::isnan(rankByConfidence({{1, 0.5, 0, false, false}}).errorShareLeast10));
  EXPECT_TRUE(std::isnan(rankByConfidence({{1, 0.5, 3, true, true}}).aucAdjacent));
}

// scoreMovement fills the ranking from the estimates' confidence.
TEST(ConfidenceRanking, ScoreMovementRanksItsFrames) {
  const std::vector<GoldMovement> gold{{1, 0}, {2, 0}, {3, 0}};
  std::vector<MovementEstimate> est(3);
  for (int i = 0; i < 3; ++i) {
    est[static_cast<std::size_t>(i)].frame = i + 1;
    est[static_cast<std::size_t>(i)].shiftX = i == 0 ? 40.0 : 1.0;  // frame 1 far off
    est[static_cast<std::size_t>(i)].shiftY = 0;
    est[static_cast<std::size_t>(i)].confidence = i == 0 ? 0.1 : 0.8;
  }
  const MovementScore s = scoreMovement(gold, est, 640);
  EXPECT_DOUBLE_EQ(s.confidence.aucAdjacent, 1.0);
  EXPECT_DOUBLE_EQ(s.confidence.errorShareLeast5, 40.0 / 42);
  est[0].confidence = 0.9;  // now the wrong frame is the most confident
  EXPECT_DOUBLE_EQ(scoreMovement(gold, est, 640).confidence.aucAdjacent, 0.0);
}
