#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "drive/annotation_store.h"
#include "pgrid/pgrid_set.h"
#include "test_support.h"

namespace digihead {
namespace {

// A 16×8 drive of 30 frames with three hand-annotated Center frames.
void makeDrive(const std::filesystem::path& dir) {
  test::writeImageDrive(dir, 0, 30, {16, 8});
  const AnnotationStore store(dir / "annotations");
  cv::Mat m(8, 16, CV_8UC1, cv::Scalar(2));
  m(cv::Rect(0, 4, 16, 4)).setTo(1);
  MovementDots dots;
  for (int f : {10, 20, 29}) {
    store.writeMask(f, m);
    dots.set({f, 7.5, 3.5, {}});
  }
  store.writeMovement(dots);
}

TEST(CliPgrid, BuildGridsAnnotateSweep) {
  test::TempDir dir;
  makeDrive(dir / "d");
  const std::string cli = DIGIHEAD_CLI;
  const std::string d = (dir / "d").string();
  // A class source the drive does not have is an error, not an empty result.
  auto r = test::runCommand(cli + " build-grids " + d + " --classes truth --out " + (dir / "g.pgrids").string());
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("truth/movement.csv: the drive has no truth movement dots to class its frames by"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "g.pgrids"));
  r = test::runCommand(cli + " build-grids " + d + " --classes annotations --grid-mode thesis --out " + (dir / "g.pgrids").string() +
                       " --json");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["frames"], 3);
  EXPECT_EQ(PGridSet::load(dir / "g.pgrids").grid(0).annotations(), 3u);
  r = test::runCommand(cli + " annotate " + d + " --pgrids " + (dir / "g.pgrids").string() + " --classes annotations --cell 2 --out " +
                       (dir / "out").string() + " --json --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const AnnotationStore out(dir / "out");
  EXPECT_EQ(out.maskFrames().size(), 30u);
  EXPECT_EQ(out.readMask(0, {16, 8}).at<unsigned char>(7, 0), 1);
  r = test::runCommand(cli + " sweep --train " + d + " --test " + d +
                       " --test-classes annotations --train-classes annotations --thresholds 0.5,0.9 --subsample 0.5,1 --repeats 2 --cell 2 --json");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_FALSE(j["points"].empty());
  bool sawHonestNa = false;
  for (const auto& p : j["points"]) {
    if (p["protocol"] == "thesis" && p["mode"] == "thesis") {
      EXPECT_DOUBLE_EQ(p["accuracy"].get<double>(), 1.0);
    }
    if (p["protocol"] == "honest" && p["subsample"] == 1.0) sawHonestNa = p["accuracy"].is_null();
  }
  EXPECT_TRUE(sawHonestNa);
  // A bad threshold is a clear error.
  r = test::runCommand(cli + " annotate " + d + " --pgrids " + (dir / "g.pgrids").string() + " --classes annotations --threshold 1.2 --out " +
                       (dir / "o2").string());
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("threshold"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace digihead
