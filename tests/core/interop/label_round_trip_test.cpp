// DigiHead masks → each format → importLabels → the same mask files, byte
// for byte (labelme: within its polygon tolerance); and bad input refused
// with the file named and nothing written.
#include <map>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "common/error.h"
#include "drive/annotation_store.h"
#include "drive/frame_file_name.h"
#include "interop/coco_rle.h"
#include "interop/label_classes.h"
#include "interop/label_export.h"
#include "interop/label_import.h"
#include "interop/palette_png.h"
#include "interop_test_masks.h"
#include "test_support.h"

namespace digihead {
namespace {

namespace fs = std::filesystem;

const cv::Size kSize(64, 48);
const std::vector<int> kMasked = {0, 3, 4, 9, 11};

class LabelInterop : public ::testing::Test {
 protected:
  void SetUp() override {
    test::writeImageDrive(drive, 0, 12, kSize);
    const AnnotationStore store(drive / "annotations");
    for (int f : kMasked) store.writeMask(f, test::interopTestMask(kSize, f));
  }
  LabelExportResult exportAs(LabelFormat f, const fs::path& out, double tolerance = 1.0) const {
    LabelExportParams p;
    p.drive = drive;
    p.format = f;
    p.out = out;
    p.tolerance = tolerance;
    p.batch = 2;  // several batches even on a small drive
    return exportLabels(p);
  }
  LabelImportResult importInto(LabelFormat f, const fs::path& from, const fs::path& out) const {
    LabelImportParams p;
    p.format = f;
    p.from = from;
    p.out = out;
    p.batch = 3;
    return importLabels(p);
  }
  test::TempDir tmp;
  fs::path drive = tmp / "drive";
};

TEST_F(LabelInterop, ExactRoundTripsThroughEveryMaskFormat) {
  for (LabelFormat f : {LabelFormat::Coco, LabelFormat::Cvat, LabelFormat::Voc, LabelFormat::Cityscapes}) {
    SCOPED_TRACE(labelFormatName(f));
    const fs::path out = tmp / ("export-" + labelFormatName(f));
    const fs::path back = tmp / ("import-" + labelFormatName(f));
    EXPECT_EQ(exportAs(f, out).frames, kMasked.size());
    const LabelImportResult r = importInto(f, f == LabelFormat::Coco ? out / "instances.json" : out, back);
    EXPECT_EQ(r.masks, kMasked.size());
    EXPECT_EQ(test::filesUnder(back / "regions"), test::filesUnder(drive / "annotations" / "regions"));
    std::string names = "source,frame\n";
    for (int frame : kMasked) {
      const std::string stem = frameFileName(frame, "").substr(0, 6);
      names += (f == LabelFormat::Cityscapes ? stem + "_gtFine_labelIds.png" : stem + ".png") + "," + std::to_string(frame) + "\n";
    }
    EXPECT_EQ(test::readText(back / "label_names.csv"), names);
  }
}

TEST_F(LabelInterop, LabelmeRoundTripWithinTolerance) {
  // At 64×48 one-pixel specks weigh 0.03 % each; the goal (≤ 0.5 %) is for
  // frames of camera size, so this drive is 320×240.
  const fs::path big = tmp / "big";
  test::writeImageDrive(big, 0, 4, {320, 240});
  for (int f : {1, 3}) AnnotationStore(big / "annotations").writeMask(f, test::interopTestMask({320, 240}, f));
  LabelExportParams ep;
  ep.drive = big;
  ep.format = LabelFormat::Labelme;
  ep.out = tmp / "labelme-big";
  ep.tolerance = 1.0;
  exportLabels(ep);
  importInto(LabelFormat::Labelme, ep.out, tmp / "back-big");
  for (int f : {1, 3}) {
    const cv::Mat a = AnnotationStore(big / "annotations").readMask(f);
    const cv::Mat b = AnnotationStore(tmp / "back-big").readMask(f);
    EXPECT_LE(cv::countNonZero(a != b), static_cast<int>(0.005 * static_cast<double>(a.total()))) << f;
  }
  const fs::path out = tmp / "labelme";
  exportAs(LabelFormat::Labelme, out, 1.0);
  const nlohmann::json j = nlohmann::json::parse(test::readText(out / "000003.json"));
  EXPECT_EQ(j["imagePath"], "../drive/frames/000003.png");
  EXPECT_EQ(j["imageWidth"], 64);
  EXPECT_EQ(j["imageHeight"], 48);
  EXPECT_EQ(j["shapes"][0]["label"], "safe");
  EXPECT_EQ(j["shapes"][0]["shape_type"], "polygon");
}

TEST_F(LabelInterop, CocoHoldsAreaBoxAndScore) {
  // An auto-annotation folder: regions/ and confidence/ as annotate writes them.
  const fs::path autoDir = tmp / "auto";
  cv::Mat m(kSize, CV_8UC1, cv::Scalar(0));
  m(cv::Rect(10, 20, 5, 3)).setTo(1);  // x 10…14, y 20…22: 15 px
  m(cv::Rect(0, 0, 2, 2)).setTo(2);
  AnnotationStore(autoDir).writeMask(5, m);
  cv::Mat confidence(kSize, CV_8UC1, cv::Scalar(51));  // 0.2
  confidence(cv::Rect(10, 20, 5, 3)).setTo(204);        // 0.8 over the safe pixels
  fs::create_directories(autoDir / "confidence");
  cv::imwrite((autoDir / "confidence" / "000005.png").string(), confidence);
  LabelExportParams p;
  p.drive = drive;
  p.autoDir = autoDir;
  p.source = LabelSource::Auto;
  p.format = LabelFormat::Coco;
  p.out = tmp / "coco";
  exportLabels(p);
  const nlohmann::json j = nlohmann::json::parse(test::readText(tmp / "coco" / "instances.json"));
  ASSERT_EQ(j["images"].size(), 1u);
  EXPECT_EQ(j["images"][0]["file_name"], "000005.png");
  EXPECT_EQ(j["images"][0]["id"], 6);
  ASSERT_EQ(j["annotations"].size(), 2u);
  const nlohmann::json& safe = j["annotations"][0];
  EXPECT_EQ(safe["category_id"], 1);
  EXPECT_EQ(safe["image_id"], 6);
  EXPECT_EQ(safe["area"], 15);
  EXPECT_EQ(safe["bbox"], nlohmann::json::parse("[10, 20, 5, 3]"));
  EXPECT_DOUBLE_EQ(safe["score"].get<double>(), 0.8);
  EXPECT_EQ(safe["segmentation"]["size"], nlohmann::json::parse("[48, 64]"));
  const nlohmann::json& unsafe = j["annotations"][1];
  EXPECT_EQ(unsafe["area"], 4);
  EXPECT_EQ(unsafe["bbox"], nlohmann::json::parse("[0, 0, 2, 2]"));
  // Its counts: column 0 rows 0-1 set, column 1 rows 0-1 set: runs [0, 2, 46, 2, rest].
  EXPECT_EQ(cocoRleFromString(unsafe["segmentation"]["counts"].get<std::string>()),
            (std::vector<std::uint32_t>{0, 2, 46, 2, 64 * 48 - 50}));
  EXPECT_DOUBLE_EQ(unsafe["score"].get<double>(), 0.2);
}

TEST_F(LabelInterop, ExportsAreWrittenAsDocumented) {
  exportAs(LabelFormat::Cvat, tmp / "cvat");
  EXPECT_EQ(test::readText(tmp / "cvat" / "labelmap.txt"),
            "# label:color_rgb:parts:actions\nbackground:0,0,0::\nsafe:0,255,0::\nunsafe:255,0,0::\n");
  EXPECT_EQ(test::readText(tmp / "cvat" / "ImageSets" / "Segmentation" / "default.txt"), "000000\n000003\n000004\n000009\n000011\n");
  const cv::Mat cvat = cv::imread((tmp / "cvat" / "SegmentationClass" / "000003.png").string(), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(cvat.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0, 0));          // unannotated: background
  EXPECT_EQ(cvat.at<cv::Vec3b>(47, 0), cv::Vec3b(0, 255, 0));       // safe (BGR)
  exportAs(LabelFormat::Voc, tmp / "voc");
  const PalettePng voc = readPalettePng(tmp / "voc" / "SegmentationClass" / "000003.png");
  EXPECT_EQ(voc.indices.at<unsigned char>(0, 0), 255);
  EXPECT_EQ(voc.indices.at<unsigned char>(47, 0), 1);
  exportAs(LabelFormat::Cityscapes, tmp / "cs");
  const cv::Mat ids = cv::imread((tmp / "cs" / "000003_gtFine_labelIds.png").string(), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(ids.at<unsigned char>(0, 0), 0);
  EXPECT_EQ(ids.at<unsigned char>(47, 0), 7);
  EXPECT_EQ(ids.at<unsigned char>(1, 1 + 3), 4);
}

TEST_F(LabelInterop, ExportRefusesToReplaceAndToWriteIntoADrive) {
  exportAs(LabelFormat::Cityscapes, tmp / "cs");
  EXPECT_THROW(exportAs(LabelFormat::Cityscapes, tmp / "cs"), InputError);
  EXPECT_THROW(exportAs(LabelFormat::Cityscapes, drive / "annotations" / "cs"), InputError);
  EXPECT_FALSE(fs::exists(drive / "annotations" / "cs"));
}

// CamVid labels in any order with non-numeric names: natural order gives the
// drive's frames in order; the mapping is written beside the masks.
TEST_F(LabelInterop, CamvidIntoADriveWithDefaultsAndNames) {
  const fs::path camvid = tmp / "camvid";
  fs::create_directories(camvid);
  cv::Mat label(kSize, CV_8UC3, cv::Scalar(128, 128, 128));          // Sky (BGR = RGB here)
  label(cv::Rect(0, 30, 64, 18)).setTo(cv::Scalar(128, 64, 128));     // Road: RGB 128,64,128 → BGR 128,64,128
  label(cv::Rect(30, 40, 4, 8)).setTo(cv::Scalar(192, 0, 128));       // LaneMkgsDriv: RGB 128,0,192
  label(cv::Rect(0, 0, 10, 5)).setTo(cv::Scalar(0, 0, 0));            // Void
  for (const char* name : {"seq_f10_L.png", "seq_f2_L.png"}) cv::imwrite((camvid / name).string(), label);
  LabelImportParams p;
  p.format = LabelFormat::Camvid;
  p.from = camvid;
  p.drive = drive;
  // In natural order the two files take the drive's frames 0 and 1, and frame
  // 0 has a hand mask: refused, nothing written.
  const auto before = test::filesUnder(drive / "annotations");
  EXPECT_THROW(importLabels(p), InputError);
  EXPECT_EQ(test::filesUnder(drive / "annotations"), before);
  test::writeText(tmp / "names.csv", "source,frame\nseq_f2_L.png,1\nseq_f10_L.png,2\n");
  p.names = tmp / "names.csv";
  const LabelImportResult r = importLabels(p);
  EXPECT_EQ(r.masks, 2u);
  EXPECT_EQ(test::readText(drive / "annotations" / "label_names.csv"), "source,frame\nseq_f2_L.png,1\nseq_f10_L.png,2\n");
  const cv::Mat m = AnnotationStore(drive / "annotations").readMask(1);
  EXPECT_EQ(m.at<unsigned char>(0, 0), kUnannotated);
  EXPECT_EQ(m.at<unsigned char>(10, 20), kUnsafe);
  EXPECT_EQ(m.at<unsigned char>(35, 5), kSafe);
  EXPECT_EQ(m.at<unsigned char>(42, 31), kSafe);
  EXPECT_EQ(r.pixels[kUnannotated], 2u * 50);
  // Masks that exist now are never replaced unless asked.
  EXPECT_THROW(importLabels(p), InputError);
  p.overwrite = true;
  test::writeText(tmp / "map.txt", "Road = unsafe\n");
  p.mapping = tmp / "map.txt";
  importLabels(p);
  EXPECT_EQ(AnnotationStore(drive / "annotations").readMask(1).at<unsigned char>(35, 5), kUnsafe);
  EXPECT_EQ(AnnotationStore(drive / "annotations").readMask(0).at<unsigned char>(47, 0), kSafe);  // the hand mask of frame 0 is kept
}

using test::errorOf;

TEST_F(LabelInterop, BadInputNamesTheFileAndWritesNothing) {
  const fs::path cs = tmp / "cs";
  fs::create_directories(cs);
  cv::Mat ids(kSize, CV_8UC1, cv::Scalar(7));
  cv::imwrite((cs / "000001_gtFine_labelIds.png").string(), ids);
  ids.at<unsigned char>(5, 9) = 200;
  cv::imwrite((cs / "000002_gtFine_labelIds.png").string(), ids);
  LabelImportParams p;
  p.format = LabelFormat::Cityscapes;
  p.from = cs;
  p.drive = drive;
  const auto before = test::filesUnder(drive);
  EXPECT_EQ(errorOf([&] { importLabels(p); }),
            (cs / "000002_gtFine_labelIds.png").string() + ": pixel (9, 5): label id 200 has no class: add it to the mapping file");
  EXPECT_EQ(test::filesUnder(drive), before);

  fs::remove(cs / "000002_gtFine_labelIds.png");
  cv::imwrite((cs / "000005_gtFine_labelIds.png").string(), cv::Mat(10, 10, CV_8UC1, cv::Scalar(7)));
  EXPECT_EQ(errorOf([&] { importLabels(p); }),
            (cs / "000005_gtFine_labelIds.png").string() + ": 10×10 does not match the drive's frames (64×48)");
  fs::remove(cs / "000005_gtFine_labelIds.png");
  cv::imwrite((cs / "000040_gtFine_labelIds.png").string(), cv::Mat(kSize, CV_8UC1, cv::Scalar(7)));
  EXPECT_EQ(errorOf([&] { importLabels(p); }),
            (cs / "000040_gtFine_labelIds.png").string() + ": '000040_gtFine_labelIds.png' is frame 40, which the drive " +
                drive.string() + " does not have (missing image)");
  EXPECT_EQ(test::filesUnder(drive), before);

  // CVAT: a colour the labelmap does not list.
  const fs::path cvat = tmp / "cvat";
  fs::create_directories(cvat / "SegmentationClass");
  test::writeText(cvat / "labelmap.txt", cvatLabelmapText(digiheadCvatClasses()));
  cv::Mat colours(kSize, CV_8UC3, cv::Scalar(0, 255, 0));
  colours.at<cv::Vec3b>(4, 6) = cv::Vec3b(1, 2, 3);
  cv::imwrite((cvat / "SegmentationClass" / "000001.png").string(), colours);
  p.format = LabelFormat::Cvat;
  p.from = cvat;
  EXPECT_EQ(errorOf([&] { importLabels(p); }), (cvat / "SegmentationClass" / "000001.png").string() +
                                                   ": pixel (6, 4): colour 3,2,1 (R,G,B) is not a class of labelmap.txt");
  // Malformed JSON names the byte.
  test::writeText(tmp / "bad.json", "{\"images\": [");
  p.format = LabelFormat::Coco;
  p.from = tmp / "bad.json";
  EXPECT_EQ(errorOf([&] { importLabels(p); }).rfind((tmp / "bad.json").string() + ": byte 13: is not valid JSON", 0), 0u);
  EXPECT_EQ(test::filesUnder(drive), before);
}

}  // namespace
}  // namespace digihead
