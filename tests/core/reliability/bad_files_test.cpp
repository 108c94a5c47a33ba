// Every loader given a broken file: an InputError naming the file and the
// place, never a crash. The valid oddities (CRLF, BOM, several accelerometer
// rows per frame) load.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include <opencv2/imgcodecs.hpp>

#include "accel/accel_model.h"
#include "common/error.h"
#include "drive/accel_stream.h"
#include "drive/annotation_store.h"
#include "drive/drive.h"
#include "pgrid/pgrid_set.h"
#include "test_support.h"

using namespace digihead;
using digihead::test::errorOf;
using digihead::test::readText;
using digihead::test::TempDir;
using digihead::test::writeText;
namespace fs = std::filesystem;

namespace {

// The start of `s`, as long as `expected` (for messages that end in a library's text).
std::string prefixOf(const std::string& s, const std::string& expected) { return s.substr(0, expected.size()); }

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

}  // namespace

TEST(BadFiles, DriveJsonNotJsonWrongVersionMissingAndWrongTypedKeys) {
  TempDir tmp;
  const std::string file = (tmp / "drive.json").string();
  const auto drive = [&](const std::string& text) {
    writeText(tmp / "drive.json", text);
    return errorOf([&] { Drive::open(tmp.path()); });
  };
  const std::string head = R"({"format":"digihead-drive","version":1,)";
  EXPECT_EQ(prefixOf(drive("{\n\"format\": \"digihead-drive\",\n\"version\": 1,,\n}"), file + ": line 3: not valid JSON"),
            file + ": line 3: not valid JSON");
  EXPECT_EQ(prefixOf(drive(""), file + ": line 1: not valid JSON"), file + ": line 1: not valid JSON");
  EXPECT_EQ(prefixOf(drive(std::string("\0\xff\xfe", 3)), file + ": line 1: not valid JSON"), file + ": line 1: not valid JSON");
  // Found by fuzz_accel_model: a number out of double's range made the parser throw out_of_range.
  EXPECT_EQ(prefixOf(drive(head + R"("fps":1e999,"frames":"f/%d.png"})"), file + ": not valid JSON: "),
            file + ": not valid JSON: ");
  EXPECT_EQ(drive(R"({"format":"digihead-drive","version":7,"frames":"f/%d.png"})"),
            file + ": key 'version': version 7 is not supported (this build reads version 1)");
  EXPECT_EQ(drive(R"({"format":"digihead-drive","version":"1","frames":"f/%d.png"})"),
            file + ": key 'version': must be an integer, found string");
  EXPECT_EQ(drive(R"({"format":"digihead-drive","version":1.5,"frames":"f/%d.png"})"),
            file + ": key 'version': must be an integer, found number");
  EXPECT_EQ(drive(R"({"version":1,"frames":"f/%d.png"})"), file + ": key 'format': missing");
  EXPECT_EQ(drive(head + R"("name":3,"frames":"f/%d.png"})"), file + ": key 'name': must be a string, found number");
  EXPECT_EQ(drive(head + R"("fps":-30,"frames":"f/%d.png"})"), file + ": key 'fps': must be in (0, 1000]");
  EXPECT_EQ(drive(head + R"("fps":null,"frames":"f/%d.png"})"), file + ": key 'fps': must be a number, found null");
  EXPECT_EQ(drive(head + R"("movement_lag":0,"frames":"f/%d.png"})"), file + ": key 'movement_lag': must be at least 1");
  EXPECT_EQ(drive(head + R"("movement_lag":2.5,"frames":"f/%d.png"})"),
            file + ": key 'movement_lag': must be an integer, found number");
  EXPECT_EQ(drive(head + R"("frames":["a"]})"), file + ": key 'frames': must be a string, found array");
  EXPECT_EQ(drive(head + R"("video":{},"first_frame":0})"), file + ": key 'video': must be a string, found object");
  EXPECT_EQ(drive(head + R"("video":"v.mkv","first_frame":"0"})"),
            file + ": key 'first_frame': must be an integer, found string");
  EXPECT_EQ(drive(head + R"("frames":"f/%d.png","video":"v.mkv"})"),
            file + ": keys 'frames'/'video': exactly one of them must be given");
  // A frame pattern that is valid JSON but not a usable pattern fails when the frames are opened.
  writeText(tmp / "drive.json", head + R"("frames":"frames/%99999999999d.png"})");
  fs::create_directories(tmp / "frames");
  EXPECT_EQ(errorOf([&] { Drive::open(tmp.path()).openFrames(); }),
            file + ": key 'frames': pattern 'frames/%99999999999d.png': padding width is too large");
  writeText(tmp / "drive.json", head + R"("frames":"frames/%s.png"})");
  EXPECT_EQ(errorOf([&] { Drive::open(tmp.path()).openFrames(); }),
            file + ": key 'frames': pattern 'frames/%s.png' must use %d or %0Nd");
}

TEST(BadFiles, AccelCsvBadCellsAndOrderAreErrorsButCrlfBomAndRepeatsLoad) {
  TempDir tmp;
  const std::string file = (tmp / "accel.csv").string();
  const auto accel = [&](const std::string& text) {
    writeText(tmp / "accel.csv", text);
    return errorOf([&] { AccelStream::read(tmp / "accel.csv"); });
  };
  EXPECT_EQ(accel("frame,lateral\n0,0.5\n1,abc\n"), file + ": line 3, column 'lateral': not a finite number: 'abc'");
  EXPECT_EQ(accel("frame,lateral\n0,0.5\n1,\n"), file + ": line 3, column 'lateral': not a finite number: ''");
  EXPECT_EQ(accel("frame,lateral\n0,0.5\n1,0.5x\n"), file + ": line 3, column 'lateral': not a finite number: '0.5x'");
  EXPECT_EQ(accel("frame,lateral\n0,NaN\n"), file + ": line 2, column 'lateral': not a finite number: 'NaN'");
  EXPECT_EQ(accel("frame,lateral\n0,inf\n"), file + ": line 2, column 'lateral': not a finite number: 'inf'");
  EXPECT_EQ(accel("frame,lateral\n0,1e999\n"), file + ": line 2, column 'lateral': not a finite number: '1e999'");
  EXPECT_EQ(accel("frame,lateral,z\n0,1,nan\n"), file + ": line 2, column 'z': not a finite number: 'nan'");
  EXPECT_EQ(accel("frame,lateral\n1.5,0\n"), file + ": line 2, column 'frame': not an integer: '1.5'");
  EXPECT_EQ(accel("frame,lateral\n-1,0\n"), file + ": line 2, column 'frame': frame number out of range");
  EXPECT_EQ(accel("frame,lateral\n99999999999,0\n"), file + ": line 2, column 'frame': frame number out of range");
  EXPECT_EQ(accel("frame,lateral\n99999999999999999999999,0\n"),
            file + ": line 2, column 'frame': not an integer: '99999999999999999999999'");
  EXPECT_EQ(accel("frame,lateral\n3,0\n3,1\n2,0\n"),
            file + ": line 4: frame 2 comes after frame 3 (frame numbers must not decrease)");
  EXPECT_EQ(accel("0,0.5\n1,0.25\n"), file + ": line 1 (header): missing column 'frame' (header is '0,0.5')");
  EXPECT_EQ(accel("frame,accel\n0,1\n"), file + ": line 1 (header): missing column 'lateral' (header is 'frame,accel')");
  EXPECT_EQ(accel(""), file + ": empty file: a header line is required");
  EXPECT_EQ(accel("frame,lateral\n0,1,2\n"), file + ": line 2: expected 2 cells, found 3");
  EXPECT_EQ(accel("frame,lateral\n\"0\",1\n"), file + ": line 2: quoted fields are not supported");
  EXPECT_EQ(errorOf([&] { AccelStream::read(tmp / "none.csv"); }), (tmp / "none.csv").string() + ": cannot open file");

  // Valid: BOM, CRLF, blank lines, spaces around cells, several rows per frame.
  writeText(tmp / "accel.csv", "\xEF\xBB\xBF" "frame, lateral\r\n0,0.5\r\n0, -0.25\r\n\r\n2,1e-3\r\n2,7\r\n\r\n");
  const AccelStream s = AccelStream::read(tmp / "accel.csv");
  ASSERT_EQ(s.samples().size(), 4u);
  EXPECT_EQ(s.samples()[1].lateral, -0.25);
  EXPECT_EQ(s.samples()[2].lateral, 0.001);
  const PerFrameAccel p = s.perFrame(0, 2);
  EXPECT_EQ(p.samplesOnFrame, (std::vector<int>{2, 0, 2}));
  EXPECT_EQ(p.lateral, (std::vector<double>{-0.25, -0.25, 7}));
}

TEST(BadFiles, MovementDotsOutsideTheFrameOrBadAreErrors) {
  TempDir tmp;
  const std::string file = (tmp / "movement.csv").string();
  const cv::Size size(64, 48);
  const auto dots = [&](const std::string& text) {
    writeText(tmp / "movement.csv", text);
    return errorOf([&] { MovementDots::read(tmp / "movement.csv", size); });
  };
  EXPECT_EQ(dots("frame,dot_x,dot_y\n3,-0.75,10\n"), file + ": line 2: dot (-0.75, 10) of frame 3 lies outside the 64x48 frame");
  EXPECT_EQ(dots("frame,dot_x,dot_y\n3,63.75,10\n"), file + ": line 2: dot (63.75, 10) of frame 3 lies outside the 64x48 frame");
  EXPECT_EQ(dots("frame,dot_x,dot_y\n3,10,-1\n"), file + ": line 2: dot (10, -1) of frame 3 lies outside the 64x48 frame");
  EXPECT_EQ(dots("frame,dot_x,dot_y\n3,10,900\n"), file + ": line 2: dot (10, 900) of frame 3 lies outside the 64x48 frame");
  EXPECT_EQ(dots("frame,dot_x,dot_y\n3,10,nan\n"), file + ": line 2, column 'dot_y': not a finite number: 'nan'");
  EXPECT_EQ(dots("frame,dot_x,dot_y\n3,1,1\n3,2,2\n"), file + ": line 3: frame 3 has a second dot");
  EXPECT_EQ(dots("frame,dot_x\n3,1\n"), file + ": line 1 (header): missing column 'dot_y' (header is 'frame,dot_x')");
  // The edges themselves (half a pixel beyond the outer pixel centres) are inside.
  writeText(tmp / "movement.csv", "frame,dot_x,dot_y\r\n1,-0.5,-0.5\r\n2,63.5,47.5\r\n");
  EXPECT_EQ(MovementDots::read(tmp / "movement.csv", size).size(), 2u);
}

TEST(BadFiles, MasksWithBadValuesSizeChannelsOrBytesAreErrors) {
  TempDir tmp;
  const std::string file = (tmp / "m.png").string();
  const cv::Size size(16, 12);
  const auto mask = [&](const cv::Mat& m) {
    cv::imwrite(file, m);
    return errorOf([&] { readRegionMask(file, size); });
  };
  cv::Mat v(size, CV_8UC1, cv::Scalar(1));
  v.at<unsigned char>(5, 7) = 3;
  EXPECT_EQ(mask(v), file + ": pixel (7, 5): value 3 is not 0 (unannotated), 1 (safe) or 2 (unsafe)");
  v.at<unsigned char>(5, 7) = 255;
  EXPECT_EQ(mask(v), file + ": pixel (7, 5): value 255 is not 0 (unannotated), 1 (safe) or 2 (unsafe)");
  EXPECT_EQ(mask(cv::Mat(12, 15, CV_8UC1, cv::Scalar(0))), file + ": mask is 15x12 but the frames are 16x12");
  EXPECT_EQ(mask(cv::Mat(size, CV_8UC3, cv::Scalar(1, 1, 1))),
            file + ": a region mask must be 8-bit single-channel, found 3 channel(s) of 8-bit");
  EXPECT_EQ(mask(cv::Mat(size, CV_8UC4, cv::Scalar(1, 1, 1, 1))),
            file + ": a region mask must be 8-bit single-channel, found 4 channel(s) of 8-bit");
  EXPECT_EQ(mask(cv::Mat(size, CV_16UC1, cv::Scalar(1))),
            file + ": a region mask must be 8-bit single-channel, found 1 channel(s) of 16-bit");
  cv::imwrite(file, cv::Mat(size, CV_8UC1, cv::Scalar(2)));
  const std::string whole = readText(file);
  writeText(file, whole.substr(0, whole.size() / 2));
  EXPECT_EQ(errorOf([&] { readRegionMask(file, size); }), file + ": cannot decode region mask (missing, corrupt or truncated PNG)");
  writeText(file, "");
  EXPECT_EQ(errorOf([&] { readRegionMask(file, size); }), file + ": cannot decode region mask (missing, corrupt or truncated PNG)");
  writeText(file, whole);
  EXPECT_EQ(readRegionMask(file, size).at<unsigned char>(0, 0), 2);
}

TEST(BadFiles, GridFilesTruncatedOfAnotherVersionOrSizeAreErrors) {
  TempDir tmp;
  PGridSet set;
  cv::Mat m(6, 8, CV_8UC1, cv::Scalar(1));
  m.row(0).setTo(2);
  set.add(0, m);
  set.add(2, m);
  set.save(tmp / "g.pgrids");
  const std::string good = readText(tmp / "g.pgrids");
  const std::string file = (tmp / "bad.pgrids").string();
  const auto grid = [&](const std::string& text) {
    writeText(tmp / "bad.pgrids", text);
    return errorOf([&] { PGridSet::load(tmp / "bad.pgrids"); });
  };
  // Truncated anywhere: header, payload length, payload.
  int truncations = 0;
  for (std::size_t len = 0; len < good.size(); len += 7, ++truncations) {
    const std::string e = grid(good.substr(0, len));
    EXPECT_EQ(e.substr(0, file.size() + 2), file + ": ") << "length " << len << ": " << e;
  }
  EXPECT_GT(truncations, 20);
  EXPECT_EQ(grid(good.substr(0, good.size() - 1)), file + ": grid 'Right2' unsafe counts: file ends inside the grid data");
  EXPECT_EQ(grid(good + "x"), file + ": end of file: unexpected data after the last grid");
  EXPECT_EQ(grid("digihead-drive\n{}\n"), file + ": line 1: not a grid file (expected 'digihead-pgrids')");
  EXPECT_EQ(grid(replaced(good, "\"version\":1", "\"version\":2")),
            file + ": header key 'version': version 2 is not supported (this build reads 1)");
  // Another image size in the header than in the stored planes.
  EXPECT_EQ(grid(replaced(good, "\"width\":8", "\"width\":9")),
            file + ": grid 'Center' safe counts: count plane has the wrong size or type");
  EXPECT_EQ(grid(replaced(good, "\"width\":8", "\"width\":0")), file + ": header key 'width': size must be positive");
  EXPECT_EQ(prefixOf(grid(replaced(good, "\"width\":8", "\"width\":\"8\"")), file + ": header: "), file + ": header: ");
  EXPECT_EQ(grid(replaced(good, "\"class\":\"Center\"", "\"class\":\"Up3\"")), file + ": grid 'Up3': unknown movement class");
  const PGridSet back = PGridSet::load(tmp / "g.pgrids");
  EXPECT_EQ(back.size(), cv::Size(8, 6));
}

namespace {
AccelModel smallModel(AccelLearner learner) {
  AccelTrainingOptions t;
  t.learner = learner;
  return AccelModel::train({test::randomAccelSamples(40, 3)}, t);
}
}  // namespace

TEST(BadFiles, ModelFilesTruncatedOfAnotherVersionOrFeatureSetAreErrors) {
  TempDir tmp;
  for (AccelLearner l : {AccelLearner::LeastSquares, AccelLearner::DecisionTree}) {
    smallModel(l).save(tmp / "model.json");
    const std::string good = readText(tmp / "model.json");
    const std::string file = (tmp / "bad.json").string();
    const auto model = [&](const std::string& text) {
      writeText(tmp / "bad.json", text);
      return errorOf([&] { AccelModel::load(tmp / "bad.json"); });
    };
    for (std::size_t len = 0; len + 1 < good.size(); len += good.size() / 23 + 1) {
      const std::string e = model(good.substr(0, len));
      EXPECT_EQ(e.substr(0, file.size() + 2), file + ": ") << "length " << len << ": " << e;
    }
    EXPECT_EQ(prefixOf(model(replaced(good, "\"version\": 1", "\"version\": 1e999")), file + ": not valid JSON: "),
              file + ": not valid JSON: ");
    EXPECT_EQ(model(replaced(good, "\"version\": 1", "\"version\": 2")),
              file + ": key 'version': version 2 is not supported (this build reads 1 … 1)");
    EXPECT_EQ(model(replaced(good, "\"digihead-accel-model\"", "\"digihead-pgrids\"")),
              file + ": key 'format': not an accelerometer model (expected \"digihead-accel-model\")");
    EXPECT_EQ(model(replaced(good, "\"names\": [", "\"names\": [\"extra\",")),
              file + ": key 'features.names': the model's feature list differs from this build's");
    EXPECT_EQ(prefixOf(model(replaced(good, "\"bands_per_side\": 6", "\"bands_per_side\": \"six\"")),
                   file + ": key 'learner/features/classes': "),
              file + ": key 'learner/features/classes': ");
    EXPECT_NO_THROW(AccelModel::load(tmp / "model.json"));
  }
}
